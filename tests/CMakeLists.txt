# One Catch2 binary for all unit tests: a Catch2 main is expensive to compile.
file(GLOB DLC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(dlc_tests ${DLC_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/test_protocol.cpp)
target_link_libraries(dlc_tests PRIVATE dlc_common dlc_robot dlc_protocol Boost::headers
                                        dlc_server_core dlc_client_core
                                        dlc_fault_campaign_core dlc_security_attacks dlc_cli
                                        Catch2::Catch2WithMain)
target_compile_definitions(dlc_tests PRIVATE DLC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                            DLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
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
