cmake_minimum_required(VERSION 3.22)
project(tread VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TREAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TREAD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TREAD_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(TREAD_FUZZ "Also build the libFuzzer harnesses of fuzz/ (clang, with TREAD_SANITIZE)" OFF)
option(TREAD_TSAN "Build with ThreadSanitizer (scripts/test --threads; not with TREAD_SANITIZE)" OFF)
# As a subproject (ros/tread_ros adds this tree with add_subdirectory) tread installs nothing of its own: the
# parent installs what it builds, and tread's program is not among it.
option(TREAD_INSTALL "Install the program, the libraries as a CMake package and the shipped files"
       ${PROJECT_IS_TOP_LEVEL})
include(GNUInstallDirs)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(TREAD_SANITIZE)
  # -O1 with line tables only: the sanitizer build is for finding faults, and full debug info of Eigen, Ceres and
  # CLI11 templates doubles its compile time on a 2-core CI machine.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(TREAD_SANITIZE_BUILD=1)
endif()
if(TREAD_TSAN)
  if(TREAD_SANITIZE)
    message(FATAL_ERROR "TREAD_TSAN and TREAD_SANITIZE exclude each other: ThreadSanitizer cannot run with ASan")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=thread)
  add_compile_definitions(TREAD_SANITIZE_BUILD=1)
endif()
if(TREAD_FUZZ)
  # libFuzzer ships with clang only (Debian: clang and libclang-rt-dev; scripts/install-deps --fuzz).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TREAD_FUZZ needs clang (libFuzzer), but the compilers are ${CMAKE_C_COMPILER_ID} / "
                        "${CMAKE_CXX_COMPILER_ID}: configure a fresh build folder with CC=clang CXX=clang++ "
                        "(scripts/test --sanitize does).")
  endif()
  # The harnesses live in the sanitizer build, beside the tests: one build of the libraries serves both.
  if(NOT TREAD_SANITIZE)
    message(FATAL_ERROR "TREAD_FUZZ builds in the sanitizer build: configure with -DTREAD_SANITIZE=ON as well")
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
# Debian's per-module OpenCV dev packages ship no OpenCVConfig.cmake; find the four modules used directly.
find_path(OPENCV_INCLUDE_DIR NAMES opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(tread_opencv INTERFACE)
foreach(cvmod core imgproc imgcodecs ml)
  find_library(OPENCV_${cvmod}_LIBRARY NAMES opencv_${cvmod} REQUIRED)
  target_link_libraries(tread_opencv INTERFACE ${OPENCV_${cvmod}_LIBRARY})
endforeach()
target_include_directories(tread_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR NAMES svm.h PATH_SUFFIXES libsvm REQUIRED)
add_library(tread_libsvm INTERFACE)
target_link_libraries(tread_libsvm INTERFACE ${LIBSVM_LIBRARY})
target_include_directories(tread_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})

# Where the real shared recordings live (read in place, never copied).
set(TREAD_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real recordings")
get_filename_component(TREAD_SHARED_DATA_DIR "${TREAD_SHARED_DATA_DIR}" ABSOLUTE)

# A module is a library target; its public headers live under <module>/include/tread/<module>/.
# DEPS are public: libraries the module's public headers include (their users need them too). PRIVATE_DEPS are
# used by the sources only, so a user of the module neither sees their headers nor depends on their API.
# Installed, it is tread::<name> of the `tread` CMake package (doc/install.md), its headers under include/tread/.
function(tread_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(tread_${name} STATIC ${srcs})
  target_include_directories(tread_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(tread_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  # The headers use C++20 (<span>, <numbers>, ranges): a program that includes them needs it too.
  target_compile_features(tread_${name} PUBLIC cxx_std_20)
  set_target_properties(tread_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(tread::${name} ALIAS tread_${name})
  if(TREAD_INSTALL)
    install(TARGETS tread_${name} EXPORT treadTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

add_subdirectory(core)
# A program linking sanitized static libraries needs the sanitizer's run time: an installed sanitizer build
# hands it on to its users (in this tree add_link_options already gives it to every target).
if(TREAD_SANITIZE)
  target_link_options(tread_core INTERFACE -fsanitize=address,undefined)
elseif(TREAD_TSAN)
  target_link_options(tread_core INTERFACE -fsanitize=thread)
endif()
foreach(module io sim calib features baseline eval svdd terrain runtime)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(apps)

# `cmake --install build --prefix P` (doc/install.md): the program in P/bin; under P/share/tread the shipped
# descriptions and configurations at the paths they have in the repository (P/share/tread/data/robots/
# tetra_ds.yaml, P/share/tread/features/config/features.yaml, ...), so that the files they name relative to
# themselves are found there too; and the libraries as the CMake package `tread` (find_package(tread), targets
# tread::core ... tread::runtime, static, their headers in P/include/tread/).
if(TREAD_INSTALL)
  install(TARGETS tread RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(TREAD_INSTALL_SHAREDIR ${CMAKE_INSTALL_DATADIR}/tread)
  install(DIRECTORY data/ DESTINATION ${TREAD_INSTALL_SHAREDIR}/data)
  foreach(module baseline features runtime svdd terrain)
    install(DIRECTORY ${module}/config/ DESTINATION ${TREAD_INSTALL_SHAREDIR}/${module}/config)
  endforeach()
  install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
  install(DIRECTORY doc/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")
  # The two groups of system libraries found by path above travel with the package as they were found (Debian
  # 12's paths); the config finds every other dependency again (cmake/treadConfig.cmake.in).
  set_target_properties(tread_opencv PROPERTIES EXPORT_NAME opencv)
  set_target_properties(tread_libsvm PROPERTIES EXPORT_NAME libsvm)
  install(TARGETS tread_opencv tread_libsvm EXPORT treadTargets)
  set(TREAD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/tread)
  install(EXPORT treadTargets NAMESPACE tread:: DESTINATION ${TREAD_INSTALL_CMAKEDIR})
  include(CMakePackageConfigHelpers)
  configure_package_config_file(cmake/treadConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/treadConfig.cmake
                                INSTALL_DESTINATION ${TREAD_INSTALL_CMAKEDIR})
  # 0.x: a new minor version may change the API.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/treadConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/treadConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/treadConfigVersion.cmake
          DESTINATION ${TREAD_INSTALL_CMAKEDIR})
endif()
if(TREAD_FUZZ)
  # Coverage for libFuzzer on the parsers' libraries only: the tests link the same libraries, and the
  # instrumentation's hooks are no-ops outside a fuzzer (the sanitizer runtime defines them weakly).
  foreach(target tread_core tread_yaml tread_io tread_sim)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  add_subdirectory(fuzz)
endif()

if(TREAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TREAD_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
