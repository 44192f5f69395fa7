cmake_minimum_required(VERSION 3.25)
project(augscope VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(AUGSCOPE_WERROR "Treat warnings as errors" OFF)
option(AUGSCOPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUGSCOPE_BENCH "Build the Google Benchmark programs in bench/" ON)
option(AUGSCOPE_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang; implies ASan+UBSan)" OFF)
option(AUGSCOPE_UNITY_LIBRARIES
       "Compile each library's sources in batches (CMake unity build): about half the CPU time" OFF)
option(AUGSCOPE_UNITY_TESTS
       "Compile each test binary's sources in batches (CMake unity build)" OFF)
option(AUGSCOPE_TEST_PCH
       "Precompile the third-party headers every test file includes (gtest, Eigen, json), when the \
test files compile one by one (AUGSCOPE_UNITY_TESTS off)" ON)
set(AUGSCOPE_TEST_OPTIMIZATION "" CACHE STRING
    "Optimization flag for the test files themselves (e.g. -O1); empty: the build type's")
option(AUGSCOPE_TEST_OBJECTIVE
       "Register the weight-0 probe objective (augment/objective_list.h), for the sanitizer stage" OFF)

# Warnings for our own targets only (third-party headers are included as SYSTEM by their targets).
add_library(augscope_warnings INTERFACE)
target_compile_options(augscope_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-deprecated-copy)
if(AUGSCOPE_WERROR)
  target_compile_options(augscope_warnings INTERFACE -Werror)
endif()
if(AUGSCOPE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AUGSCOPE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(AUGSCOPE_SANITIZE OR AUGSCOPE_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")  # UBSan leaves Eigen's and libstdc++'s headers alone
    add_compile_options(-fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/cmake/sanitizer_ignorelist.txt)
  endif()
endif()

# Debian's GCC links with --as-needed by default and its clang does not. Without it, the sanitizer
# build's test binaries loaded 275 shared libraries instead of 57 at every start
# (docs/benchmarks.md).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_link_options(LINKER:--as-needed)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# FFmpeg's libraries for MP4 writing (render/video_writer.h): x264's preset is set through them.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng16)
# PCL without VTK/Qt: PCD files, kd-trees, and the filters and clustering of fit-rope.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters segmentation)
# PCL's I/O library (it brings VTK and OpenNI) is linked only by the PCD module
# (augment/pcd_module.h); everything else links the rest.
set(PCL_LIBRARIES_EXCEPT_IO ${PCL_LIBRARIES})
list(REMOVE_ITEM PCL_LIBRARIES_EXCEPT_IO ${PCL_IO_LIBRARIES})
list(FILTER PCL_LIBRARIES_EXCEPT_IO EXCLUDE REGEX "OpenNI|libusb")  # the I/O library's devices
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/augscope_version.h @ONLY)

add_subdirectory(core)
add_subdirectory(augment)
add_subdirectory(render)
add_subdirectory(pipeline)
add_subdirectory(viz)
add_subdirectory(cli)
# libFuzzer's coverage hooks go into the libraries, whose code the fuzz targets explore, and the
# fuzz targets themselves (tests/fuzz/), not into the tests, where they would only slow them down.
if(AUGSCOPE_FUZZ)
  foreach(library augment render augscope_pipeline augscope_viz augscope_cli)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
# The libraries share their heavy headers (Eigen, PCL, OpenCV, nlohmann-json), which a unity build
# parses once per batch instead of once per file (docs/benchmarks.md). Files with their own compile
# options (the -O3 hot path) stay out of the batches, so no result changes. Test binaries can be
# batched too (AUGSCOPE_UNITY_TESTS, tests/CMakeLists.txt).
if(AUGSCOPE_UNITY_LIBRARIES)
  set_target_properties(augment render augscope_pipeline augscope_viz augscope_cli
                        PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
if(NOT AUGSCOPE_SANITIZE AND NOT AUGSCOPE_FUZZ)  # asset generators: no test runs them
  add_subdirectory(tools)
endif()

enable_testing()
add_subdirectory(tests)
# The Python module (python/): on by default, so a machine without Debian's pybind11 or Python
# headers fails to configure (python/CMakeLists.txt finds them REQUIRED) rather than dropping the
# Python tests without a word; off in sanitizer and fuzzing builds (the interpreter would need the
# sanitizer runtime preloaded).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the augscope module (with numpy)")
if(AUGSCOPE_SANITIZE OR AUGSCOPE_FUZZ)
  set(AUGSCOPE_PYTHON_DEFAULT OFF)
else()
  set(AUGSCOPE_PYTHON_DEFAULT ON)
endif()
option(AUGSCOPE_PYTHON "Build the Python module (python/)" ${AUGSCOPE_PYTHON_DEFAULT})
if(AUGSCOPE_PYTHON)
  add_subdirectory(python)
endif()
if(AUGSCOPE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(AUGSCOPE_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
