# One gtest binary per source folder; each test case is a ctest test (gtest_discover_tests).
find_package(GTest REQUIRED)
include(GoogleTest)

# Sanitizer builds leave out golden/: every test there renders through OSMesa, which ASan cannot run
# (scripts/test.sh, sanitizer stage), so building it would be wasted time.
set(test_folders augment render app golden)
if(AUGSCOPE_SANITIZE OR AUGSCOPE_FUZZ)
  list(REMOVE_ITEM test_folders golden)
endif()
foreach(folder ${test_folders})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(tests)
    add_executable(${folder}_tests ${tests})
    target_include_directories(${folder}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${folder}_tests PRIVATE augment render GTest::gtest_main GTest::gmock augscope_warnings)
    add_dependencies(${folder}_tests augscope)
    if(folder STREQUAL "app")
      target_link_libraries(app_tests PRIVATE augscope_app)  # unit tests of the command line glue
    endif()
    # Paths are compiled in: gtest_discover_tests would split a list-valued ENVIRONMENT property.
    target_compile_definitions(${folder}_tests PRIVATE
      AUGSCOPE_BINARY_PATH="$<TARGET_FILE:augscope>" AUGSCOPE_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
      AUGSCOPE_TEST_CACHE_PATH="${CMAKE_BINARY_DIR}/test-cache")
    gtest_discover_tests(${folder}_tests
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
