# One program per file; each links the planner and the command-line conventions.
set(DLC_TOOLS dlc_bench dlc_cspace dlc_demo dlc_keys dlc_library dlc_model dlc_plan
              dlc_transport_bench dlc_wire_example)
foreach(name ${DLC_TOOLS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE dlc_common dlc_cli)
endforeach()
# The demo also simulates when the (optional) simulator is built.
# So does dlc_library check --sim.
if(TARGET dlc_sim_core)
  target_link_libraries(dlc_demo PRIVATE dlc_sim_core)
  target_compile_definitions(dlc_demo PRIVATE DLC_HAVE_SIM=1)
  target_link_libraries(dlc_library PRIVATE dlc_sim_core)
  target_compile_definitions(dlc_library PRIVATE DLC_HAVE_SIM=1)
endif()
# dlc_demo --server asks a running dlc_server through the robot client library.
target_link_libraries(dlc_demo PRIVATE dlc_client_core)
# The transport benchmark times the server's encoding and sending and the client's side.
target_link_libraries(dlc_transport_bench PRIVATE dlc_server_core dlc_client_core)
# The UDP fault proxy and fault-injection campaign, and the security probe (own CMakeLists).
add_subdirectory(fault_proxy)
add_subdirectory(security_probe)
# dlc_keys manages the per-robot key files.
target_link_libraries(dlc_keys PRIVATE dlc_protocol)
# dlc_wire_example prints proto/README.md's worked byte example.
target_link_libraries(dlc_wire_example PRIVATE dlc_protocol dlc_proto)
