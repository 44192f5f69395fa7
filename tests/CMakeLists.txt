# One gtest binary per source folder; each test case is a ctest test (gtest_discover_tests).
find_package(GTest REQUIRED)
include(GoogleTest)

set(AUGSCOPE_TEST_ENV "AUGSCOPE_SOURCE_DIR=${PROJECT_SOURCE_DIR};AUGSCOPE_BINARY=$<TARGET_FILE:augscope>;AUGSCOPE_CACHE=${CMAKE_BINARY_DIR}/test-cache")

foreach(folder augment render app)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(tests)
    add_executable(${folder}_tests ${tests})
    target_include_directories(${folder}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${folder}_tests PRIVATE augment render GTest::gtest_main GTest::gmock augscope_warnings)
    add_dependencies(${folder}_tests augscope)
    gtest_discover_tests(${folder}_tests
      PROPERTIES ENVIRONMENT "${AUGSCOPE_TEST_ENV}"
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
