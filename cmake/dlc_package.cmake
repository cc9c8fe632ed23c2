# The installed package: the libraries as dlc::<name> with their headers, the programs, the
# shipped data and plot scripts (share/dlc), and a CMake config so that another project does
#   find_package(dlc REQUIRED)
#   target_link_libraries(app PRIVATE dlc::planner dlc::robot)
# (tests/package_consumer is such a project; the package_* tests install and build it).
include(CMakePackageConfigHelpers)
set(DLC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dlc)

set(DLC_PACKAGE_LIBRARIES dlc_types dlc_cli dlc_proto dlc_trajectory_codec dlc_protocol dlc_robot
                          dlc_client_core dlc_onboard_core)
set(DLC_PACKAGE_HEADER_DIRS common/types/include common/cli/include protocol/include proto/include
                            robot_client/include robot_client/client/include
                            robot_client/onboard/include)
set(DLC_PACKAGE_PROGRAMS dlc_client dlc_replay dlc_onboard)
if(NOT DLC_ROBOT_ONLY)
  list(APPEND DLC_PACKAGE_LIBRARIES dlc_common dlc_server_core)
  list(APPEND DLC_PACKAGE_HEADER_DIRS common/include server/include)
  list(APPEND DLC_PACKAGE_PROGRAMS dlc_server dlc_plan dlc_library dlc_bench dlc_keys dlc_demo
              dlc_cspace dlc_model dlc_transport_bench)
endif()
set(DLC_PACKAGE_HAS_SIM OFF)
if(TARGET dlc_sim_core)
  set(DLC_PACKAGE_HAS_SIM ON)
  list(APPEND DLC_PACKAGE_LIBRARIES dlc_sim_core)
  list(APPEND DLC_PACKAGE_HEADER_DIRS simulator/include)
  list(APPEND DLC_PACKAGE_PROGRAMS dlc_sim)
endif()

install(TARGETS ${DLC_PACKAGE_LIBRARIES} EXPORT dlcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir ${DLC_PACKAGE_HEADER_DIRS})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/proto/dlc.pb.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${DLC_PACKAGE_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/library_data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dlc/library_data)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_replay.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/dlc/scripts)

install(EXPORT dlcTargets NAMESPACE dlc:: DESTINATION ${DLC_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dlcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dlcConfig.cmake
                              INSTALL_DESTINATION ${DLC_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dlcConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dlcConfig.cmake ${PROJECT_BINARY_DIR}/dlcConfigVersion.cmake
        DESTINATION ${DLC_INSTALL_CMAKEDIR})
