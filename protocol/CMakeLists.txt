# dlc_protocol: datagram framing, encryption, freshness, chunking and reassembly, key files.
# Knows nothing of the planner, Eigen or the simulator, and nothing of the message schema
# (proto/ builds that as dlc_proto).
add_library(dlc_protocol STATIC
  src/header.cpp src/auth.cpp src/drop_counters.cpp src/replay_window.cpp src/framing.cpp
  src/chunker.cpp src/reassembler.cpp src/key_file.cpp src/host_port.cpp src/realtime.cpp
  src/robot_key.cpp src/freshness.cpp src/key_dir.cpp src/legacy_v1.cpp)
add_library(dlc::protocol ALIAS dlc_protocol)
set_target_properties(dlc_protocol PROPERTIES EXPORT_NAME protocol)
target_include_directories(dlc_protocol PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dlc_protocol PUBLIC PkgConfig::SODIUM)
set_target_properties(dlc_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
