# dlc_onboard: the robot computer's program (session state machine, state estimator, posture
# control) around dlc::robot (controller, RobotIO) and dlc::client (plans over UDP). No Eigen,
# no planner, no simulator: it is part of the robot-only build.
add_library(dlc_onboard_core STATIC src/jump_script.cpp src/loop_timing.cpp src/plan_source.cpp
                                    src/posture.cpp src/restep.cpp src/session.cpp src/session_report.cpp
                                    src/state_estimator.cpp)
add_library(dlc::onboard ALIAS dlc_onboard_core)
set_target_properties(dlc_onboard_core PROPERTIES EXPORT_NAME onboard)
target_include_directories(dlc_onboard_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_onboard_core PUBLIC dlc_client_core dlc_robot Threads::Threads)

add_executable(dlc_onboard dlc_onboard_main.cpp)
target_link_libraries(dlc_onboard PRIVATE dlc_onboard_core dlc_cli)
