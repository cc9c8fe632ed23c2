# dlc_proto: the C++ classes generated from dlc.proto (package dlc.v1), header "dlc.pb.h".
find_package(Protobuf REQUIRED)
add_library(dlc_proto STATIC dlc.proto)
protobuf_generate(TARGET dlc_proto LANGUAGES cpp)
target_include_directories(dlc_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dlc_proto PUBLIC protobuf::libprotobuf)
target_compile_options(dlc_proto PRIVATE -Wno-unused-parameter)
set_target_properties(dlc_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# dlc_trajectory_codec: TRAJECTORY_ENCODING_COMPACT_V1 (README.md, "Compact trajectory"), shared by
# the server (encoding) and the robot client (decoding). Needs only the generated classes.
add_library(dlc_trajectory_codec STATIC src/compact_trajectory.cpp)
target_include_directories(dlc_trajectory_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dlc_trajectory_codec PUBLIC dlc_proto)
set_target_properties(dlc_trajectory_codec PROPERTIES POSITION_INDEPENDENT_CODE ON)
