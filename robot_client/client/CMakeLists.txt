# dlc_client_core: the robot's network side (protocol client, plan verification and conversion,
# request log). No planner, no Eigen, no simulator.
add_library(dlc_client_core STATIC src/plan_client.cpp src/plan_conversion.cpp
                                   src/request_log.cpp src/obstacle_file.cpp src/run_stats.cpp)
target_include_directories(dlc_client_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dlc_client_core PUBLIC dlc_protocol dlc_proto dlc_trajectory_codec dlc_robot Boost::headers
                                             Threads::Threads)

add_executable(dlc_client dlc_client_main.cpp)
target_link_libraries(dlc_client PRIVATE dlc_client_core dlc_cli)
add_executable(dlc_replay dlc_replay_main.cpp)
target_link_libraries(dlc_replay PRIVATE dlc_client_core dlc_cli)
target_compile_definitions(dlc_replay PRIVATE DLC_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
# --execute sim plays the plan in the simulator when it is built (as dlc_demo does).
option(DLC_CLIENT_SIM "dlc_client --execute sim (links the simulator when it is built)" ON)
if(DLC_CLIENT_SIM AND TARGET dlc_sim_core)
  target_link_libraries(dlc_client PRIVATE dlc_sim_core)
  target_compile_definitions(dlc_client PRIVATE DLC_HAVE_SIM=1)
endif()
