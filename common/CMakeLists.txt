# The planner core: no networking, no knowledge of the server's files.
file(GLOB DLC_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dlc_common STATIC ${DLC_COMMON_SOURCES})
target_include_directories(dlc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dlc_common PRIVATE dlc_cli)
target_link_libraries(dlc_common PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                                        Threads::Threads)
target_compile_definitions(dlc_common PUBLIC DLC_DEFAULT_DATA_DIR="${DLC_DATA_DIR}")
