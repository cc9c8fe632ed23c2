# A project outside the tree that uses the installed package, as a lab's own code would: the
# package_* tests (tests/CMakeLists.txt) install this build to a temporary prefix, then configure,
# build and run this against it.
cmake_minimum_required(VERSION 3.18)
project(dlc_package_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dlc 0.1 REQUIRED)
add_executable(plan_and_load main.cpp)
target_link_libraries(plan_and_load PRIVATE dlc::planner dlc::robot)
target_compile_definitions(plan_and_load PRIVATE INSTALLED_DATA_DIR="${dlc_DATA_DIR}")
