# dlc::types: the vocabulary every part shares (constants, leg and joint names, the landing mode,
# the obstacle file's rectangles), header-only and Eigen-free so that the robot computer's build
# uses the same definitions as the planner, the server and the simulator.
add_library(dlc_types INTERFACE)
add_library(dlc::types ALIAS dlc_types)
set_target_properties(dlc_types PROPERTIES EXPORT_NAME types)
target_include_directories(dlc_types INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(dlc_types INTERFACE cxx_std_17)
target_link_libraries(dlc_types INTERFACE nlohmann_json::nlohmann_json)  # the obstacle file
