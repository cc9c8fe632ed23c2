cmake_minimum_required(VERSION 3.18)
project(dlc_jump_planner VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Where the shipped data lives; tools default to it so they run from any directory.
set(DLC_DATA_DIR "${CMAKE_SOURCE_DIR}/library_data" CACHE PATH "Default library_data directory")

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Networking: Asio is header-only (no Boost components).
find_package(Boost 1.74 REQUIRED)

add_compile_options(-Wall -Wextra)

# libFuzzer builds (fuzz/README.md, scripts/fuzz.sh): every target is compiled with coverage
# instrumentation and the address and undefined-behaviour sanitizers; only fuzz/ links libFuzzer.
option(DLC_FUZZ "Build the libFuzzer binaries of fuzz/ (needs clang: CXX=clang++)" OFF)
if(DLC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DLC_FUZZ=ON needs clang (configure with CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(common)
add_subdirectory(common/cli)  # dlc_cli: the command-line conventions of every program
add_subdirectory(proto)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(robot_client)
add_subdirectory(simulator)
add_subdirectory(robot_client/client)  # after simulator: --execute sim links it when built
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
