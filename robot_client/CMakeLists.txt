# dlc_robot: the robot-side jump controller and the hardware interface (RobotIO: the simulator's
# UDP backend, a loopback double). Deliberately light (no Eigen, no planner, no
# simulator) so the same library runs on the robot computer and inside the simulator.
add_library(dlc_robot STATIC src/controller.cpp src/leg_geometry.cpp src/loopback_robot_io.cpp
                             src/lowlevel_protocol.cpp src/plan_file.cpp src/robot_io.cpp src/rolling_contact.cpp
                             src/sim_robot_io.cpp src/stance_feedback.cpp src/trajectory.cpp)
add_library(dlc::robot ALIAS dlc_robot)
set_target_properties(dlc_robot PROPERTIES EXPORT_NAME robot)
target_include_directories(dlc_robot
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dlc_robot PUBLIC dlc_types nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(dlc_robot PROPERTIES POSITION_INDEPENDENT_CODE ON)
