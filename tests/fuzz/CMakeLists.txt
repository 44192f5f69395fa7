# libFuzzer targets, one per parser of outside input (AUGSCOPE_FUZZ=ON; clang only). The whole
# build then carries -fsanitize=address,undefined and the libraries libFuzzer's coverage hooks
# (top-level CMakeLists.txt); the targets add the hooks to their own code and libFuzzer's main.
# Run one: build-asan/tests/fuzz/scene_fuzz -max_total_time=30 tests/fuzz/corpus/scene
# (scripts/test.sh's fuzz stage runs them all). Crashes found become regression inputs in
# tests/fuzz/regressions/<target>/, replayed by ctest (FuzzRegression.*).
set(FUZZ_TARGETS scene recording pcd mesh urdf augmentations trace compare dataset cloud)
foreach(name ${FUZZ_TARGETS})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE augment render augscope_warnings)
  if(name STREQUAL "dataset")  # edits its input through the HDF5 library, reads it back
    target_link_libraries(${name}_fuzz PRIVATE augscope_pipeline PkgConfig::HDF5)
  endif()
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name}_fuzz PRIVATE AUGSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Every committed regression input (and the seed corpus) must run clean: libFuzzer given files
  # runs each once and exits non-zero on a crash.
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME FuzzRegression.${name} COMMAND ${name}_fuzz -runs=0 ${inputs})
  set_tests_properties(FuzzRegression.${name} PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_suppressions.txt")
endforeach()
add_custom_target(fuzz_targets)
foreach(name ${FUZZ_TARGETS})
  add_dependencies(fuzz_targets ${name}_fuzz)
endforeach()
