# The MuJoCo simulator: optional, built when MuJoCo (Debian libmujoco-dev) is present.
find_package(mujoco QUIET)
if(NOT mujoco_FOUND)
  message(STATUS "MuJoCo not found: dlc_sim is not built")
  return()
endif()
find_package(PNG REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)

add_library(dlc_sim_core STATIC src/mujoco_robot.cpp src/jump_run.cpp src/filmstrip.cpp src/obstacle_clearance.cpp
                                 src/ground_truth.cpp src/serve.cpp src/terrain_scene.cpp)
add_library(dlc::sim ALIAS dlc_sim_core)
set_target_properties(dlc_sim_core PROPERTIES EXPORT_NAME sim)
target_include_directories(dlc_sim_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_sim_core PRIVATE dlc_cli)
target_link_libraries(dlc_sim_core PUBLIC dlc_robot mujoco::mujoco nlohmann_json::nlohmann_json
                                          PNG::PNG OpenGL::EGL)

add_executable(dlc_sim src/dlc_sim_main.cpp)
target_link_libraries(dlc_sim PRIVATE dlc_sim_core dlc_cli)
set(DLC_HAVE_SIM ON PARENT_SCOPE)
