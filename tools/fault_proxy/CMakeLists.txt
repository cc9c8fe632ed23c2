# dlc_fault_proxy: a seeded UDP fault proxy (loss, duplication, reordering, delay, corruption)
# for the reliability campaign (RELIABILITY.md, "Fault injection"): a library the tests use and a
# program. dlc_fault_campaign measures plan delivery through it.
add_library(dlc_fault_proxy STATIC src/fault_settings.cpp src/fault_decider.cpp
                                   src/fault_counters.cpp src/fault_proxy.cpp)
target_include_directories(dlc_fault_proxy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dlc_fault_proxy PUBLIC Boost::headers Threads::Threads)

# The program is build/bin/dlc_fault_proxy (the target has another name than the library).
add_executable(dlc_fault_proxy_program dlc_fault_proxy_main.cpp)
set_target_properties(dlc_fault_proxy_program PROPERTIES OUTPUT_NAME dlc_fault_proxy)
target_link_libraries(dlc_fault_proxy_program PRIVATE dlc_fault_proxy dlc_protocol dlc_cli)

# The campaign: requests through the proxy, every accepted plan compared with its reference.
add_library(dlc_fault_campaign_core STATIC src/plan_identity.cpp src/fault_campaign.cpp)
target_include_directories(dlc_fault_campaign_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dlc_fault_campaign_core PUBLIC dlc_fault_proxy dlc_client_core)

add_executable(dlc_fault_campaign dlc_fault_campaign_main.cpp)
target_link_libraries(dlc_fault_campaign PRIVATE dlc_fault_campaign_core dlc_cli)
