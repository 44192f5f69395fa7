# Two gtest binaries per source folder (see below). ctest runs a binary once per group of at most
# AUGSCOPE_TEST_GROUP_SIZE tests of one suite (augscope_add_test_groups below), not once per test.
find_package(GTest REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # comes with liburdfdom-dev

# Support code shared by the tests (common/*.cpp; its own tests are common/*_test.cpp): the exact
# geometric oracle, primitive meshes, robot surface samples, URDF kinematics. Headers of common/
# are included as "common/....h".
file(GLOB test_support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
list(FILTER test_support_sources EXCLUDE REGEX "(_test|gtest_main)\\.cpp$")
add_library(augscope_test_support STATIC ${test_support_sources})
target_include_directories(augscope_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(augscope_test_support PUBLIC augment
                      PRIVATE PkgConfig::TINYXML augscope_warnings)
# Each test file parses gtest, Eigen and nlohmann-json again; a precompiled header per test binary
# parses them once (docs/benchmarks.md). Project headers stay out, so an edit to one rebuilds only
# the files that include it. With AUGSCOPE_UNITY_TESTS the files compile in batches of 8, which
# share the libraries' headers too: file-local helpers of different files must have different names
# (shared ones live in common/). A batch parses those headers once anyway, so it gets no
# precompiled header: making one cost more than it saved.
function(augscope_test_compile_settings target)
  if(AUGSCOPE_UNITY_TESTS)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  elseif(AUGSCOPE_TEST_PCH)
    target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core>
                              <Eigen/Geometry> <nlohmann/json.hpp> <filesystem> <string> <vector>)
  endif()
endfunction()
augscope_test_compile_settings(augscope_test_support)

# Every test binary's main: tells a skip from a pass by its exit code (common/gtest_main.cpp).
set(augscope_skipped_exit_code 77)
add_library(augscope_gtest_main STATIC common/gtest_main.cpp)
target_include_directories(augscope_gtest_main PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(augscope_gtest_main PUBLIC GTest::gtest PRIVATE augscope_warnings)
target_compile_definitions(augscope_gtest_main PUBLIC
  AUGSCOPE_SKIPPED_EXIT_CODE=${augscope_skipped_exit_code})

# A test process costs its start before any test runs (0.2-0.7 s: the dynamic loader, and under the
# sanitizers their start-up), and a fixture's SetUpTestSuite work is done once per process: so
# ctest runs groups of at most this many tests of one suite per process (docs/benchmarks.md). To
# run one test: the binary with --gtest_filter=Suite.Test.
set(AUGSCOPE_TEST_GROUP_SIZE 8 CACHE STRING "gtest tests of one suite that ctest runs per process")
function(augscope_add_test_groups binary)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABELS" "")
  set(ctest_file ${CMAKE_CURRENT_BINARY_DIR}/${binary}_groups.cmake)
  add_custom_command(TARGET ${binary} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D TEST_EXECUTABLE=$<TARGET_FILE:${binary}> -D CTEST_FILE=${ctest_file}
            -D WORKING_DIR=${CMAKE_CURRENT_BINARY_DIR} -D GROUP_SIZE=${AUGSCOPE_TEST_GROUP_SIZE}
            -D SKIP_RETURN_CODE=${augscope_skipped_exit_code} -D LABELS=${arg_LABELS}
            -P ${PROJECT_SOURCE_DIR}/cmake/gtest_groups.cmake
    BYPRODUCTS ${ctest_file}
    VERBATIM)
  # ctest reads this; before the binary is built it declares one test that fails
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${binary}_include.cmake)
  file(WRITE ${include_file} "if(EXISTS [[${ctest_file}]])\n  include([[${ctest_file}]])\n"
       "else()\n  add_test([[${binary}_NOT_BUILT]] [[${binary}_NOT_BUILT]])\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()

# The test files compile at AUGSCOPE_TEST_OPTIMIZATION (scripts/build.sh, scripts/test.sh): their
# own code is thin (the libraries do the work), and most of their compile time is the optimizer on
# gtest's expansions (docs/benchmarks.md). The support library above keeps the build type's flags:
# its oracles loop over every triangle.
function(augscope_test_optimization target)
  if(AUGSCOPE_TEST_OPTIMIZATION)
    target_compile_options(${target} PRIVATE ${AUGSCOPE_TEST_OPTIMIZATION})
  endif()
endfunction()

# Tests of the support code itself: no rendering, no command line.
file(GLOB common_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*_test.cpp)
add_executable(common_tests ${common_test_sources})
target_link_libraries(common_tests PRIVATE augscope_test_support augscope_gtest_main GTest::gmock
                      augscope_warnings)
augscope_test_compile_settings(common_tests)
augscope_test_optimization(common_tests)
target_compile_definitions(common_tests PRIVATE
  AUGSCOPE_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")
augscope_add_test_groups(common_tests)

# Per folder two binaries: <folder>_tests, and <folder>_gl_tests from the *_gl_test.cpp files, the
# tests that draw through OSMesa (in process, or by running a command that renders). Their ctest
# tests carry the label RENDERS_GL, which the sanitizer stage excludes (scripts/test.sh: ASan
# cannot run Debian's OSMesa); sanitizer builds do not build them at all.
foreach(folder augment render cli golden)
  file(GLOB all_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  set(gl_tests ${all_tests})
  list(FILTER gl_tests INCLUDE REGEX "_gl_test\\.cpp$")
  set(plain_tests ${all_tests})
  list(FILTER plain_tests EXCLUDE REGEX "_gl_test\\.cpp$")
  set(binaries)
  if(plain_tests)
    add_executable(${folder}_tests ${plain_tests})
    list(APPEND binaries ${folder}_tests)
  endif()
  if(gl_tests AND NOT AUGSCOPE_SANITIZE AND NOT AUGSCOPE_FUZZ)
    add_executable(${folder}_gl_tests ${gl_tests})
    list(APPEND binaries ${folder}_gl_tests)
  endif()
  foreach(binary ${binaries})
    target_include_directories(${binary} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # opencv_videoio and opencv_imgcodecs: tests decode the videos and images the writers made with
    # another library than their own
    target_link_libraries(${binary} PRIVATE augment render augscope_test_support opencv_videoio
                          opencv_imgcodecs
                          augscope_gtest_main GTest::gmock augscope_warnings)
    augscope_test_compile_settings(${binary})
    augscope_test_optimization(${binary})
    if(AUGSCOPE_SANITIZE OR AUGSCOPE_FUZZ)
      target_compile_definitions(${binary} PRIVATE AUGSCOPE_SANITIZED_TESTS)  # common/test_scale.h
    endif()
    add_dependencies(${binary} augscope)
    if(folder STREQUAL "cli")
      # unit tests of the command line; assimp reads back what export-gltf writes
      target_link_libraries(${binary} PRIVATE augscope_cli assimp::assimp)
    endif()
    if(folder STREQUAL "augment")
      # the cloud filter's search and outlier statistic are checked against PCL's own
      target_include_directories(${binary} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
      target_link_libraries(${binary} PRIVATE ${PCL_LIBRARIES_EXCEPT_IO})
      # the closed-form FCL queries are checked against FCL's own
      target_link_libraries(${binary} PRIVATE fcl)
    endif()
    # Paths are compiled in, so that a binary run by hand finds them too.
    target_compile_definitions(${binary} PRIVATE
      AUGSCOPE_BINARY_PATH="$<TARGET_FILE:augscope>" AUGSCOPE_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
      AUGSCOPE_TEST_CACHE_PATH="${CMAKE_BINARY_DIR}/test-cache")
    if(binary MATCHES "_gl_tests$")
      augscope_add_test_groups(${binary} LABELS RENDERS_GL)
    else()
      augscope_add_test_groups(${binary})
    endif()
  endforeach()
endforeach()
