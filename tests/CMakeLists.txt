# One Catch2 binary for all unit tests: a Catch2 main is expensive to compile.
set(DLC_TEST_SOURCES
  atomic_file_test.cpp cli_bad_input_test.cpp cli_test.cpp compact_trajectory_test.cpp
  constraints_test.cpp cspace_test.cpp data_safety_test.cpp datagram_sender_test.cpp
  fault_injection_test.cpp host_port_test.cpp jump_formulation_test.cpp jump_plane_test.cpp
  key_dir_test.cpp key_file_test.cpp kinematics_test.cpp library_data_test.cpp obstacle_file_test.cpp
  optim_test.cpp plan_encoding_test.cpp plan_file_reader_test.cpp plan_file_test.cpp planner_test.cpp
  premotion_library_test.cpp protocol_fuzz_findings_test.cpp realtime_test.cpp
  robot_controller_test.cpp robot_keys_attack_test.cpp robot_model_test.cpp
  rolling_contact_test.cpp security_test.cpp server_bad_input_test.cpp server_loopback_test.cpp
  server_requests_test.cpp sim_terrain_test.cpp sim_test.cpp stance_feedback_test.cpp
  transformation_test.cpp wire_example_test.cpp test_protocol.cpp plan_regression_test.cpp
  robot_selection_test.cpp motion_kind_test.cpp)
add_executable(dlc_tests ${DLC_TEST_SOURCES})
target_link_libraries(dlc_tests PRIVATE dlc_common dlc_robot dlc_protocol Boost::headers
                                        dlc_server_core dlc_client_core
                                        dlc_fault_campaign_core dlc_security_attacks dlc_cli
                                        Catch2::Catch2WithMain)
target_compile_definitions(dlc_tests PRIVATE DLC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                            DLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# RobotIO, the low-level protocol and dlc_sim serve.
target_sources(dlc_tests PRIVATE lowlevel_protocol_test.cpp robot_io_test.cpp sim_serve_test.cpp)
# The robot computer's program (dlc_onboard): its parts, and whole sessions.
target_sources(dlc_tests PRIVATE onboard_test.cpp)
target_link_libraries(dlc_tests PRIVATE dlc_onboard_core)
add_dependencies(dlc_tests dlc_onboard)
# The loopback and command-line tests run the programs.
add_dependencies(dlc_tests dlc_client dlc_replay dlc_server dlc_fault_proxy_program dlc_keys
                 dlc_wire_example dlc_plan dlc_bench dlc_library dlc_demo dlc_cspace dlc_model
                 dlc_transport_bench dlc_fault_campaign dlc_security_probe)
if(NOT DLC_FUZZ)  # fuzz/ builds the seed generator only then
  add_dependencies(dlc_tests dlc_fuzz_seeds)
  target_compile_definitions(dlc_tests PRIVATE DLC_HAVE_FUZZ_SEEDS=1)
endif()
include(Catch)
# One ctest entry per Catch2 test case, labelled by kind so that `ctest -L unit` (./dlc test --unit)
# runs the fast in-process tests alone: sim (MuJoCo), integration (spawns the programs or talks
# over sockets) and unit (the rest). The three specs partition the test cases. --warn NoTests
# makes an entry whose name matches no test case fail instead of passing empty.
set(DLC_INTEGRATION_TAGS cli server udp network fault security)
set(DLC_INTEGRATION_SPEC "")
set(DLC_UNIT_SPEC "~[sim]")
foreach(tag ${DLC_INTEGRATION_TAGS})
  list(APPEND DLC_INTEGRATION_SPEC "[${tag}]~[sim]")
  string(APPEND DLC_UNIT_SPEC "~[${tag}]")
endforeach()
list(JOIN DLC_INTEGRATION_SPEC "," DLC_INTEGRATION_SPEC)
catch_discover_tests(dlc_tests TEST_SPEC "[sim]" EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS sim)
catch_discover_tests(dlc_tests TEST_SPEC "${DLC_INTEGRATION_SPEC}" EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS integration)
catch_discover_tests(dlc_tests TEST_SPEC "${DLC_UNIT_SPEC}" EXTRA_ARGS --warn NoTests
                     PROPERTIES LABELS unit)
if(TARGET dlc_sim_core)
  add_dependencies(dlc_tests dlc_sim)
  target_link_libraries(dlc_tests PRIVATE dlc_sim_core)
  target_compile_definitions(dlc_tests PRIVATE DLC_HAVE_SIM=1)
endif()
# A library build killed with SIGKILL at seeded random moments keeps every finished entry
# (scripts/library_kill_test.sh; the long run: more --kills, RELIABILITY.md "Data safety").
add_test(NAME library_sigkill
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/library_kill_test.sh --kills 3 --seed 1
                 --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/library_sigkill)
set_tests_properties(library_sigkill PROPERTIES PROCESSORS 2 TIMEOUT 600 LABELS "integration;slow")
# The Dockerfiles, checked without a Docker engine: syntax, exec-form CMD, RUN steps and their
# scripts linted, COPY sources against .dockerignore, multi-stage images whose final stage has the
# runtime package of every library its programs need (scripts/check_dockerfiles.py).
add_test(NAME dockerfiles
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_dockerfiles.py
                 --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(dockerfiles PROPERTIES TIMEOUT 120 LABELS integration)
# The robot computer's build (scripts/robot_build.sh, ./dlc robot) from this tree, in a build
# directory of its own: configured without the planner's and simulator's packages, and one real
# request against this build's server (scripts/robot_build_check.sh).
add_test(NAME robot_only_build
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/robot_build_check.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/robot_only_build)
set_tests_properties(robot_only_build PROPERTIES PROCESSORS 2 TIMEOUT 900 LABELS "integration;slow")
# The installed package: this build installed to a temporary prefix, then tests/package_consumer
# (a project outside the tree that does find_package(dlc)) configured, built and run against it.
set(DLC_PACKAGE_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/package/prefix)
add_test(NAME package_install
         COMMAND sh -c "rm -rf \"$1\" && \"$2\" --install \"$3\" --prefix \"$1\" >/dev/null" sh
                 ${DLC_PACKAGE_PREFIX} ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP dlc_package TIMEOUT 300
                                                LABELS integration)
add_test(NAME package_consumer
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer
                 ${CMAKE_CURRENT_BINARY_DIR}/package/consumer
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${DLC_PACKAGE_PREFIX} -DCMAKE_BUILD_TYPE=Release
                 --test-command ${CMAKE_CURRENT_BINARY_DIR}/package/consumer/plan_and_load
                                ${CMAKE_CURRENT_BINARY_DIR}/package/consumer/plan.json)
set_tests_properties(package_consumer PROPERTIES FIXTURES_REQUIRED dlc_package TIMEOUT 600
                                                 LABELS integration)
# An installed program finds the installed data (share/dlc/library_data), not the source tree's.
add_test(NAME package_installed_data
         COMMAND sh -c "env -u DLC_DATA_DIR \"$1/bin/dlc_plan\" --help | grep -F -- \"$1/share/dlc/library_data\""
                 sh ${DLC_PACKAGE_PREFIX})
set_tests_properties(package_installed_data PROPERTIES FIXTURES_REQUIRED dlc_package TIMEOUT 60
                                                       LABELS integration)
# The clang-tidy gate on the sources the last commit changed (.clang-tidy, scripts/check_tidy.sh).
add_test(NAME tidy COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_tidy.sh ${CMAKE_BINARY_DIR}
                           --changed HEAD~1)
set_tests_properties(tidy PROPERTIES TIMEOUT 1200 LABELS integration)
# The format gate: every source as clang-format writes it (scripts/check_format.sh).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(format PROPERTIES TIMEOUT 300 LABELS integration)
# The example commands of the README and of docs/planning.md, simulator.md, server-and-client.md,
# benchmarks.md and library.md run against this build, their outputs as shown (numbers, addresses
# and paths aside): scripts/check_readme_examples.py.
add_test(NAME readme_examples
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_readme_examples.py
                 --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/readme_examples README.md docs/planning.md
                 docs/simulator.md docs/server-and-client.md docs/benchmarks.md docs/library.md)
set_tests_properties(readme_examples PROPERTIES TIMEOUT 600 LABELS integration)
# The picture scripts on real plans: a window jump in its terrain, a coronal side-flip, a yaw spin,
# and the window jump planned against simulated; and dlc_replay's latency plot of a small CSV
# (scripts/check_pictures.sh; needs matplotlib).
add_test(NAME pictures
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_pictures.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/pictures)
set_tests_properties(pictures PROPERTIES TIMEOUT 300 LABELS integration)
