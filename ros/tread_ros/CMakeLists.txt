# tread_ros: the ROS 2 node of tread (doc/ros.md). An ament_cmake package that builds tread's libraries from the
# repository it lives in (ros/tread_ros -> ../..) and links one thin node against them. ROS 2 is not packaged
# for Debian 12, so CI does not build this package; it compiles and drives src/TreadNode.cpp against a test
# double of rclcpp (tests/ros_double/), and the node's logic is in the library and tested there.
cmake_minimum_required(VERSION 3.22)
project(tread_ros LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(ament_cmake REQUIRED)
find_package(rclcpp REQUIRED)
find_package(sensor_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(std_srvs REQUIRED)
find_package(rclcpp_components REQUIRED)

# The tread repository root: two levels up from this package's real folder (a symlinked package resolves to
# its checkout). Override with -DTREAD_SOURCE_DIR=... to build against another checkout.
get_filename_component(tread_ros_real_dir "${CMAKE_CURRENT_SOURCE_DIR}" REALPATH)
get_filename_component(tread_default_root "${tread_ros_real_dir}/../.." ABSOLUTE)
set(TREAD_SOURCE_DIR "${tread_default_root}" CACHE PATH "The tread repository root")
if(NOT EXISTS "${TREAD_SOURCE_DIR}/runtime/include/tread/runtime/ClassifierSession.hpp")
  message(FATAL_ERROR "TREAD_SOURCE_DIR=${TREAD_SOURCE_DIR} is not a tread checkout (no runtime/ there)")
endif()
# Only the libraries: no GoogleTest suite, no benchmarks; EXCLUDE_FROM_ALL builds just what the node links.
set(TREAD_BUILD_TESTS OFF CACHE BOOL "tread's tests are built by tread's own build, not here" FORCE)
set(TREAD_BUILD_BENCH OFF CACHE BOOL "tread's benchmarks are built by tread's own build, not here" FORCE)
# tread's static libraries go into the component's shared library, so they are compiled position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_subdirectory("${TREAD_SOURCE_DIR}" tread EXCLUDE_FROM_ALL)

# The node class as a component (a container loads `tread_ros::TreadNode` from this library, doc/ros.md) ...
add_library(tread_ros_component SHARED src/TreadNode.cpp)
target_include_directories(tread_ros_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(tread_ros_component PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(tread_ros_component PUBLIC tread::runtime rclcpp::rclcpp rclcpp_components::component
                      ${sensor_msgs_TARGETS} ${nav_msgs_TARGETS} ${std_srvs_TARGETS})
rclcpp_components_register_nodes(tread_ros_component "tread_ros::TreadNode")

# ... and in a process of its own: tread_node's main reports a start-up error in one line with exit code 2.
add_executable(tread_node src/tread_node.cpp)
target_compile_options(tread_node PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(tread_node PRIVATE tread_ros_component)

install(TARGETS tread_ros_component ARCHIVE DESTINATION lib LIBRARY DESTINATION lib RUNTIME DESTINATION bin)
install(TARGETS tread_node DESTINATION lib/${PROJECT_NAME})
install(DIRECTORY launch config DESTINATION share/${PROJECT_NAME})

ament_package()
