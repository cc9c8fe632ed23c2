# dlc_cli: what every program shares on its command line (strict number options, --version,
# --help with defaults and exit codes, output path checks) and the one atomic file write. Only
# CLI11 and the standard library, so the robot-side programs link it without the planner.
set(DLC_CLI_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(dlc_cli_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${DLC_CLI_GENERATED}/dlc_cli_build_commit.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_build_commit.cmake
  BYPRODUCTS ${DLC_CLI_GENERATED}/dlc_cli_build_commit.hpp
  VERBATIM)

add_library(dlc_cli STATIC src/options.cpp src/output_paths.cpp src/atomic_file.cpp
            src/version.cpp src/data_dir.cpp)
add_library(dlc::cli ALIAS dlc_cli)
set_target_properties(dlc_cli PROPERTIES EXPORT_NAME cli)
add_dependencies(dlc_cli dlc_cli_build_commit)
target_include_directories(dlc_cli PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                   PRIVATE ${DLC_CLI_GENERATED})
target_compile_definitions(dlc_cli PRIVATE DLC_PROJECT_VERSION="${PROJECT_VERSION}"
                                           DLC_SOURCE_DATA_DIR="${DLC_DATA_DIR}"
                                           DLC_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(dlc_cli PUBLIC CLI11::CLI11)
