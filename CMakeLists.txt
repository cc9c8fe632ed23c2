cmake_minimum_required(VERSION 3.18)
project(dlc_jump_planner VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

# ---- Options (every one of the build; CMakePresets.json combines them) ----
# The robot computer's build: the protocol, the plan client, replay and the jump controller.
# Configuring it needs neither Eigen, yaml-cpp, MuJoCo, OpenGL nor PNG (./dlc robot).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for the clang-tidy gate (scripts/check_tidy.sh)
option(DLC_ROBOT_ONLY "Build only what the robot computer needs (no planner, server, simulator)" OFF)
option(DLC_BUILD_SIM "Build the MuJoCo simulator when MuJoCo is found" ON)
option(DLC_CLIENT_SIM "dlc_client --execute sim (links the simulator when it is built)" ON)
option(DLC_WERROR "Treat compiler warnings as errors" OFF)
set(DLC_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
# libFuzzer builds (fuzz/README.md, scripts/fuzz.sh): every target is compiled with coverage
# instrumentation and the address and undefined-behaviour sanitizers; only fuzz/ links libFuzzer.
option(DLC_FUZZ "Build the libFuzzer binaries of fuzz/ (needs clang: CXX=clang++)" OFF)
# The shipped data of the source tree: programs of this build find it when DLC_DATA_DIR is not
# set and they do not run from an installed prefix (common/cli/include/dlc_cli/data_dir.hpp).
set(DLC_DATA_DIR "${PROJECT_SOURCE_DIR}/library_data" CACHE PATH "Default library_data directory")

# ---- Dependencies ----
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Networking: Asio is header-only (no Boost components).
find_package(Boost 1.74 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
if(NOT DLC_ROBOT_ONLY)
  find_package(Eigen3 REQUIRED NO_MODULE)
  find_package(yaml-cpp REQUIRED)
endif()

add_compile_options(-Wall -Wextra)
if(DLC_WERROR)
  add_compile_options(-Werror)
endif()
if(DLC_SANITIZE)
  add_compile_options(-fsanitize=${DLC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DLC_SANITIZE})
endif()
if(DLC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DLC_FUZZ=ON needs clang (configure with CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- Targets: libraries dlc::<name> (the same names in this tree and in an installed package) ----
add_subdirectory(common/types)  # dlc::types: constants, leg and joint names, landing mode
add_subdirectory(common/cli)  # dlc::cli: the command-line conventions of every program
add_subdirectory(proto)       # dlc::proto, dlc::trajectory_codec
add_subdirectory(protocol)    # dlc::protocol
add_subdirectory(robot_client)         # dlc::robot
if(NOT DLC_ROBOT_ONLY)
  add_subdirectory(common)    # dlc::planner
  add_subdirectory(server)    # dlc::server
  if(DLC_BUILD_SIM)
    add_subdirectory(simulator)  # dlc::sim (when MuJoCo is found)
  endif()
endif()
add_subdirectory(robot_client/client)  # dlc::client; after simulator: --execute sim links it
add_subdirectory(robot_client/onboard)  # dlc::onboard, dlc_onboard: the robot computer's program
if(NOT DLC_ROBOT_ONLY)
  add_subdirectory(tools)
endif()

include(CTest)
if(BUILD_TESTING AND NOT DLC_ROBOT_ONLY)
  find_package(Catch2 REQUIRED)
  add_subdirectory(tests)
endif()
if(NOT DLC_ROBOT_ONLY)
  add_subdirectory(fuzz)
endif()

# ---- Package: cmake --install build --prefix P, then find_package(dlc) with P on the prefix path ----
include(cmake/dlc_package.cmake)
