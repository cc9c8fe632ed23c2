# Security probe (RELIABILITY.md, "Security"): the datagrams an attacker without the key can send
# (dlc_security_attacks, also used by the tests) and dlc_security_probe, which sends them to a
# running server and measures what comes back.
add_library(dlc_security_attacks STATIC src/attack_datagrams.cpp src/attack_socket.cpp)
target_include_directories(dlc_security_attacks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dlc_security_attacks PUBLIC dlc_protocol Boost::headers Threads::Threads)

add_executable(dlc_security_probe dlc_security_probe_main.cpp)
target_link_libraries(dlc_security_probe PRIVATE dlc_security_attacks dlc_client_core dlc_cli)
