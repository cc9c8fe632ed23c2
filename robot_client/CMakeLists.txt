# dlc_robot: the robot-side jump controller. Deliberately light (no Eigen, no planner, no
# simulator) so the same library runs on the robot computer and inside the simulator.
file(GLOB DLC_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dlc_robot STATIC ${DLC_ROBOT_SOURCES})
target_include_directories(dlc_robot
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dlc_robot PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(dlc_robot PROPERTIES POSITION_INDEPENDENT_CODE ON)
