# One GoogleTest executable per module: tests/<module>/*.cpp -> test_<module>, one file per class.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(tread_test_common STATIC common/TestData.cpp)
target_include_directories(tread_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(tread_test_common PUBLIC GTest::gtest tread::core)
target_compile_definitions(tread_test_common PUBLIC
  TREAD_SHARED_DATA_DIR="${TREAD_SHARED_DATA_DIR}"
  TREAD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TREAD_BINARY_DIR="${CMAKE_BINARY_DIR}"
  TREAD_EXECUTABLE="$<TARGET_FILE:tread>")

foreach(module core io calib features svdd sim runtime terrain apps)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT test_srcs)
    continue()
  endif()
  if(NOT module STREQUAL "apps" AND NOT TARGET tread_${module})
    continue()
  endif()
  add_executable(test_${module} ${test_srcs})
  set(deps tread_test_common GTest::gtest_main)
  foreach(m core io calib features svdd sim runtime terrain)
    if(TARGET tread_${m})
      list(APPEND deps tread::${m})
    endif()
  endforeach()
  target_link_libraries(test_${module} PRIVATE ${deps})
  if(module STREQUAL "apps")
    add_dependencies(test_${module} tread)
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endforeach()
