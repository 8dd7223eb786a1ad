# One GoogleTest executable per module: tests/<module>/*.cpp -> test_<module>, one file per class.
# test_<module> links its module and the modules its tests need (tread_test_deps_<module>), so a module
# under construction elsewhere does not break another module's tests.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(tread_test_common STATIC common/TestData.cpp)
target_include_directories(tread_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(tread_test_common PUBLIC GTest::gtest tread::core)
target_compile_definitions(tread_test_common PUBLIC
  TREAD_SHARED_DATA_DIR="${TREAD_SHARED_DATA_DIR}"
  TREAD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TREAD_BINARY_DIR="${CMAKE_BINARY_DIR}"
  TREAD_EXECUTABLE="$<TARGET_FILE:tread>"
  TREAD_CMAKE_COMMAND="${CMAKE_COMMAND}"
  TREAD_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  TREAD_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

set(tread_test_deps_core core)
set(tread_test_deps_io io)
set(tread_test_deps_sim sim io)
set(tread_test_deps_calib calib sim io)
set(tread_test_deps_features features runtime calib sim io)
set(tread_test_deps_baseline baseline sim io)
set(tread_test_deps_eval eval baseline sim io)
set(tread_test_deps_svdd svdd io)
set(tread_test_extra_svdd tread_yaml tread_libsvm tread_opencv)
set(tread_test_deps_runtime runtime features sim io)
set(tread_test_deps_terrain terrain io eval)
set(tread_test_deps_apps io)
# Libraries that tests use directly but their module keeps private (the strict YAML reader, zlib, OpenCV, sqlite3).
set(tread_test_extra_io tread_yaml ZLIB::ZLIB tread_opencv PkgConfig::SQLITE3)
set(tread_test_extra_sim tread_yaml)
set(tread_test_extra_calib tread_yaml tread_opencv)
set(tread_test_extra_features tread_yaml)
set(tread_test_extra_baseline tread_yaml)
set(tread_test_extra_runtime tread_yaml tread_opencv)
set(tread_test_extra_terrain tread_yaml)

set(tread_unity_test_modules core sim features baseline eval runtime apps io terrain calib svdd)
foreach(module core io sim calib features baseline eval svdd runtime terrain apps)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT test_srcs)
    continue()
  endif()
  set(deps tread_test_common GTest::gtest_main tread::core)
  set(have_all TRUE)
  foreach(m ${tread_test_deps_${module}})
    if(TARGET tread_${m})
      list(APPEND deps tread::${m})
    else()
      set(have_all FALSE)
    endif()
  endforeach()
  if(NOT have_all)
    message(STATUS "tests/${module}: skipped, a module it needs is not built")
    continue()
  endif()
  add_executable(test_${module} ${test_srcs})
  target_link_libraries(test_${module} PRIVATE ${deps} ${tread_test_extra_${module}})
  target_include_directories(test_${module} PRIVATE ${CMAKE_SOURCE_DIR}/ros/tread_ros/include)  # ROS-free converter
  if(module STREQUAL "io")
    target_include_directories(test_io PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)  # the fuzz regressions made at run time
    target_include_directories(test_io PRIVATE ${CMAKE_SOURCE_DIR}/io/src)  # readers private to io
  endif()
  if(module STREQUAL "runtime")
    # tread_node's own source, built against the rclcpp test double (ros_double/README.md) where ROS 2 is not
    # installed: TreadNodeTest drives it message by message.
    target_sources(test_runtime PRIVATE ${CMAKE_SOURCE_DIR}/ros/tread_ros/src/TreadNode.cpp)
    set_source_files_properties(${CMAKE_SOURCE_DIR}/ros/tread_ros/src/TreadNode.cpp PROPERTIES
                                SKIP_UNITY_BUILD_INCLUSION ON)
    target_include_directories(test_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ros_double/include)
  endif()
  # GoogleTest and Eigen are in nearly every test file: precompile them once per test binary.
  target_precompile_headers(test_${module} PRIVATE <gtest/gtest.h> <Eigen/Core> <vector> <string>)
  # Unity build (five test files per translation unit): about half the compile time of a test binary. Two test
  # files of one module may not define a file-local helper of the same name (their anonymous namespaces meet
  # in one translation unit, whichever batch a new file shifts them into): name helpers after their file's
  # subject, and share common constants from tests/common/ (Angles.hpp). A clash is a compile error naming both.
  if(module IN_LIST tread_unity_test_modules)
    set_target_properties(test_${module} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
  endif()
  # Tests that run the CLI need the program built first.
  add_dependencies(test_${module} tread)
  # ctest -j starts the tests of higher COST first. A fresh build has no timing history, so without it the
  # slowest tests (the terrain module's KITTI forests, about 70 s each under AddressSanitizer) start last and
  # run alone at the end.
  set(cost 0)
  if(module STREQUAL "terrain")
    set(cost 100)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 COST ${cost})
endforeach()
