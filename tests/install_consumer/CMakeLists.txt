# A program outside tread's tree built against an installed tread (tests/apps/InstallTest.cpp): what a user's
# own CMake project does with `find_package(tread)` (doc/install.md).
cmake_minimum_required(VERSION 3.22)
project(tread_consumer LANGUAGES CXX)
# No C++ standard set here: the tread targets ask for the C++20 their headers need.
find_package(tread 0.1 REQUIRED CONFIG)
add_executable(flat_floor_baseline flat_floor_baseline.cpp)
target_link_libraries(flat_floor_baseline PRIVATE tread::runtime tread::sim)
