# libFuzzer harnesses, one program per parser (doc/fuzzing.md). Built by -DTREAD_FUZZ=ON in the clang sanitizer
# build: the top level adds -fsanitize=fuzzer-no-link to core, yaml, io and sim, this folder compiles with it, and
# the harnesses link libFuzzer's main with -fsanitize=fuzzer. `cmake --build B --target tread_fuzzers` builds
# only them.
add_compile_options(-fsanitize=fuzzer-no-link)

# The four parameter-file readers, compiled from their modules' sources without the rest of those modules
# (features, baseline, runtime and terrain pull in Ceres, libsvm and OpenCV, which no harness needs).
add_library(tread_fuzz_configs STATIC
  ${CMAKE_SOURCE_DIR}/features/src/FeatureConfigFile.cpp
  ${CMAKE_SOURCE_DIR}/baseline/src/CascadeConfigFile.cpp
  ${CMAKE_SOURCE_DIR}/runtime/src/ScanPipelineConfigFile.cpp
  ${CMAKE_SOURCE_DIR}/terrain/src/TerrainConfigFile.cpp)
target_include_directories(tread_fuzz_configs PUBLIC
  ${CMAKE_SOURCE_DIR}/features/include ${CMAKE_SOURCE_DIR}/baseline/include
  ${CMAKE_SOURCE_DIR}/runtime/include ${CMAKE_SOURCE_DIR}/terrain/include)
target_link_libraries(tread_fuzz_configs PUBLIC tread::core tread::io Eigen3::Eigen PRIVATE tread::yaml)

set(TREAD_FUZZ_HARNESSES
  bag_db3 bag_mcap mcap_nocrc cdr bag_metadata carmen beam_table
  calib_yaml sensor_yaml robot_yaml scene_yaml config_yaml)
foreach(h ${TREAD_FUZZ_HARNESSES})
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE tread::io)
  target_compile_definitions(fuzz_${h} PRIVATE TREAD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
# Harnesses of readers private to io (the MCAP reader with its CRC switch, metadata.yaml).
target_include_directories(fuzz_mcap_nocrc PRIVATE ${CMAKE_SOURCE_DIR}/io/src)
target_include_directories(fuzz_bag_metadata PRIVATE ${CMAKE_SOURCE_DIR}/io/src)
target_link_libraries(fuzz_scene_yaml PRIVATE tread::sim)
target_link_libraries(fuzz_config_yaml PRIVATE tread_fuzz_configs)

# The seeds that are made rather than taken from files (scripts/test --fuzz).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE tread::io tread::sim)

add_custom_target(tread_fuzzers)
foreach(h ${TREAD_FUZZ_HARNESSES})
  add_dependencies(tread_fuzzers fuzz_${h})
endforeach()
add_dependencies(tread_fuzzers fuzz_make_seeds)
