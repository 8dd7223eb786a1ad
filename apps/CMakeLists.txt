# The one command-line program, `tread`. Each command lives in src/cmd_<name>.cpp and registers itself;
# commands only parse arguments, call the modules and print.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(tread ${app_srcs})
set(tread_app_deps tread::core tread::io CLI11::CLI11)
foreach(m sim calib features baseline eval svdd runtime terrain)
  if(TARGET tread_${m})
    list(APPEND tread_app_deps tread::${m})
  endif()
endforeach()
target_link_libraries(tread PRIVATE ${tread_app_deps} tread_opencv)
# CLI11 is header-only and in every command file.
target_precompile_headers(tread PRIVATE <CLI/CLI.hpp> <Eigen/Core> <yaml-cpp/yaml.h> <string> <vector>)
target_compile_definitions(tread PRIVATE TREAD_VERSION="${PROJECT_VERSION}")
# Unity build, four command files per translation unit: every file that includes CLI11 2.1 compiles its
# namespace-scope validator objects and what they call again (about 5 s at -O3 per file, measured in
# doc/architecture.md), so fewer translation units build the program in about half the time.
set_target_properties(tread PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
