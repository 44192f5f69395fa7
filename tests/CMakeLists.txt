# One gtest binary per source folder; each test case is a ctest test (gtest_discover_tests).
find_package(GTest REQUIRED)
include(GoogleTest)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # comes with liburdfdom-dev

# Support code shared by the tests (common/*.cpp; its own tests are common/*_test.cpp): the exact
# geometric oracle, primitive meshes, robot surface samples, URDF kinematics. Headers of common/
# are included as "common/....h".
file(GLOB test_support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
list(FILTER test_support_sources EXCLUDE REGEX "_test\\.cpp$")
add_library(augscope_test_support STATIC ${test_support_sources})
target_include_directories(augscope_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(augscope_test_support PUBLIC augment
                      PRIVATE PkgConfig::TINYXML augscope_warnings)
# Tests of the support code itself: no rendering, no command line.
file(GLOB common_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*_test.cpp)
add_executable(common_tests ${common_test_sources})
target_link_libraries(common_tests PRIVATE augscope_test_support GTest::gtest_main
                      augscope_warnings)
target_compile_definitions(common_tests PRIVATE
  AUGSCOPE_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(common_tests DISCOVERY_TIMEOUT 60)

# Sanitizer builds leave out golden/: every test there renders through OSMesa, which ASan cannot run
# (scripts/test.sh, sanitizer stage), so building it would be wasted time.
set(test_folders augment render cli golden)
if(AUGSCOPE_SANITIZE OR AUGSCOPE_FUZZ)
  list(REMOVE_ITEM test_folders golden)
endif()
foreach(folder ${test_folders})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(tests)
    add_executable(${folder}_tests ${tests})
    target_include_directories(${folder}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${folder}_tests PRIVATE augment render augscope_test_support
                          GTest::gtest_main GTest::gmock augscope_warnings)
    add_dependencies(${folder}_tests augscope)
    if(folder STREQUAL "cli")
      target_link_libraries(cli_tests PRIVATE augscope_cli)  # unit tests of the command line
    endif()
    # Paths are compiled in: gtest_discover_tests would split a list-valued ENVIRONMENT property.
    target_compile_definitions(${folder}_tests PRIVATE
      AUGSCOPE_BINARY_PATH="$<TARGET_FILE:augscope>" AUGSCOPE_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
      AUGSCOPE_TEST_CACHE_PATH="${CMAKE_BINARY_DIR}/test-cache")
    gtest_discover_tests(${folder}_tests
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

