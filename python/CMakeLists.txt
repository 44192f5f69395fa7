# The Python package `augscope`: the compiled module augscope._augscope (src/, pybind11) and the
# pure-Python layer (augscope/). Both land in ${CMAKE_BINARY_DIR}/python/augscope, so
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import augscope"
# works straight from the build tree.
find_package(Python3 COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# The module is a shared object: the static libraries it links must be position independent.
set_target_properties(augment render augscope_pipeline augscope_viz PROPERTIES POSITION_INDEPENDENT_CODE ON)
# -fPIC alone lets every exported function be interposed, so GCC stops inlining and cloning calls
# inside a library, which slows the hot loops (docs/benchmarks.md); nothing here is meant to be
# interposed.
foreach(target augment render augscope_pipeline augscope_viz)
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endforeach()

set(AUGSCOPE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(GLOB PYBIND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimization (a slow serial link for nothing: the work is in augment/).
pybind11_add_module(_augscope MODULE NO_EXTRAS ${PYBIND_SOURCES})
target_link_libraries(_augscope PRIVATE augscope_viz augscope_pipeline augscope_warnings)
set_target_properties(_augscope PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${AUGSCOPE_PYTHON_DIR}/augscope)

# The pure-Python files, copied next to the module at build time (again whenever one changes).
file(GLOB PY_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/augscope/*.py)
set(PY_COPIES)
foreach(f ${PY_FILES})
  add_custom_command(OUTPUT ${AUGSCOPE_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${AUGSCOPE_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND PY_COPIES ${AUGSCOPE_PYTHON_DIR}/${f})
endforeach()
add_custom_target(augscope_python_files ALL DEPENDS ${PY_COPIES})
add_dependencies(_augscope augscope_python_files)

# pytest through ctest: the module must be built (it depends on the augscope CLI for comparisons,
# and on tools/synthetic_clouds for the fit-rope tests' clouds).
add_dependencies(_augscope augscope synthetic_clouds)
# A test still running after 180 s dumps every thread's stack (pytest's faulthandler), so that a
# hang shows where it is before ctest's timeout kills it.
add_test(NAME PythonPackage
         COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/tests -q -p no:cacheprovider
                 -o faulthandler_timeout=180
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(PythonPackage PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${AUGSCOPE_PYTHON_DIR};AUGSCOPE_BINARY=$<TARGET_FILE:augscope>;AUGSCOPE_SYNTHETIC_CLOUDS=$<TARGET_FILE:synthetic_clouds>;AUGSCOPE_CACHE=${CMAKE_BINARY_DIR}/test-cache;AUGSCOPE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 600 LABELS RENDERS_GL)  # its render() tests draw through OSMesa

# `cmake --install build --component python` puts the package where Debian's /usr/bin/python3 finds
# it (with the default prefix /usr/local: /usr/local/lib/python3.11/dist-packages/augscope).
set(AUGSCOPE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the augscope package (relative to the prefix)")
install(TARGETS _augscope LIBRARY DESTINATION ${AUGSCOPE_PYTHON_INSTALL_DIR}/augscope
        COMPONENT python)
install(FILES ${PY_FILES} DESTINATION ${AUGSCOPE_PYTHON_INSTALL_DIR}/augscope COMPONENT python)
