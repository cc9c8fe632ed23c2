# dlc_client_core: the robot's network side (protocol client, plan verification and conversion,
# request log). No planner, no Eigen, no simulator.
add_library(dlc_client_core STATIC src/plan_client.cpp src/plan_conversion.cpp
                                   src/request_log.cpp src/obstacle_file.cpp src/run_stats.cpp)
add_library(dlc::client ALIAS dlc_client_core)
set_target_properties(dlc_client_core PROPERTIES EXPORT_NAME client)
target_include_directories(dlc_client_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_client_core PUBLIC dlc_protocol dlc_proto dlc_trajectory_codec dlc_robot Boost::headers
                                             Threads::Threads)

add_executable(dlc_client dlc_client_main.cpp)
target_link_libraries(dlc_client PRIVATE dlc_client_core dlc_cli)
add_executable(dlc_replay dlc_replay_main.cpp)
target_link_libraries(dlc_replay PRIVATE dlc_client_core dlc_cli)
# --execute sim plays the plan in the simulator when it is built (as dlc_demo does).
if(DLC_CLIENT_SIM AND TARGET dlc_sim_core)
  target_link_libraries(dlc_client PRIVATE dlc_sim_core)
  target_compile_definitions(dlc_client PRIVATE DLC_HAVE_SIM=1)
endif()
