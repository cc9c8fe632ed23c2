# dlc_proto: the C++ classes generated from dlc.proto (package dlc.v1), header "dlc.pb.h".
add_library(dlc_proto STATIC dlc.proto)
add_library(dlc::proto ALIAS dlc_proto)
set_target_properties(dlc_proto PROPERTIES EXPORT_NAME proto)
protobuf_generate(TARGET dlc_proto LANGUAGES cpp)
target_include_directories(dlc_proto PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_proto PUBLIC protobuf::libprotobuf)
target_compile_options(dlc_proto PRIVATE -Wno-unused-parameter)
set_target_properties(dlc_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# dlc_trajectory_codec: TRAJECTORY_ENCODING_COMPACT_V1 (proto/README.md, "Compact trajectory"), shared by
# the server (encoding) and the robot client (decoding). Needs only the generated classes.
add_library(dlc_trajectory_codec STATIC src/compact_trajectory.cpp)
add_library(dlc::trajectory_codec ALIAS dlc_trajectory_codec)
set_target_properties(dlc_trajectory_codec PROPERTIES EXPORT_NAME trajectory_codec)
target_include_directories(dlc_trajectory_codec
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_trajectory_codec PUBLIC dlc_proto)
set_target_properties(dlc_trajectory_codec PROPERTIES POSITION_INDEPENDENT_CODE ON)
