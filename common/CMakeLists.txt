# dlc::planner (target dlc_common): the planner core. No networking, no knowledge of the server's
# files.
add_library(dlc_common STATIC
  src/constraints.cpp src/cspace.cpp src/file_io.cpp src/jump_evaluation.cpp src/jump_formulation.cpp
  src/jump_kinematics.cpp src/jump_plane.cpp src/jump_problem.cpp src/jump_profile.cpp
  src/kinematics.cpp src/library_build.cpp src/library_grid.cpp src/motion.cpp src/motion_kind.cpp
  src/optim_differential_evolution.cpp src/optim_lhs.cpp src/optim_population.cpp src/optim_problem.cpp src/optim_random.cpp
  src/optim_thread_pool.cpp src/plan_file.cpp src/planner.cpp src/premotion_library.cpp
  src/request_fields.cpp src/robot_mjcf.cpp src/robot_model.cpp src/target_sampling.cpp
  src/terrain.cpp src/whole_body.cpp)
add_library(dlc::planner ALIAS dlc_common)
set_target_properties(dlc_common PROPERTIES EXPORT_NAME planner)
target_include_directories(dlc_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_common PRIVATE dlc_cli)
target_link_libraries(dlc_common PUBLIC dlc_types Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                                        Threads::Threads)
