# Google Benchmark programs; not run by ctest. Run: build/bench/augscope_bench
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(BENCH_SOURCES)
  add_executable(augscope_bench ${BENCH_SOURCES})
  target_link_libraries(augscope_bench PRIVATE augment render opencv_imgcodecs benchmark::benchmark benchmark::benchmark_main augscope_warnings)
  target_compile_definitions(augscope_bench PRIVATE AUGSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(BENCH_SOURCES)  # fit_rope_bench.cpp's floor runs PCL's voxel grid
  target_include_directories(augscope_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(augscope_bench PRIVATE ${PCL_LIBRARIES_EXCEPT_IO})
endif()
