# The UDP plan server: dlc_server_core (everything but main, also used by the tests) and dlc_server.
add_library(dlc_server_core STATIC
  src/server_config.cpp src/metrics.cpp src/response_cache.cpp src/solver_pool.cpp
  src/request_mapping.cpp src/plan_encoding.cpp src/planner_solver.cpp src/datagram_sender.cpp
  src/plan_server.cpp)
add_library(dlc::server ALIAS dlc_server_core)
set_target_properties(dlc_server_core PROPERTIES EXPORT_NAME server)
target_include_directories(dlc_server_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_server_core PUBLIC dlc_common dlc_protocol dlc_proto dlc_trajectory_codec Boost::headers
                                             Threads::Threads yaml-cpp)

add_executable(dlc_server src/main.cpp)
target_link_libraries(dlc_server PRIVATE dlc_server_core dlc_cli)
