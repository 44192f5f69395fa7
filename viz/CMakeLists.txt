# The visualization layer: turns runs (pipeline/) into render/ layers, figures, evaluation reports
# and the viewer's state. No command-line parsing: cli/ and the Python module build on it.
file(GLOB VIZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(augscope_viz STATIC ${VIZ_SOURCES})
target_link_libraries(augscope_viz PUBLIC augscope_pipeline render
                      PRIVATE augscope_warnings)
