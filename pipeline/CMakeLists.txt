# The pipeline layer: runs, batches, shards, resumption, evaluation scoring, recording simulation
# on top of augment/. No rendering and no command-line parsing: viz/, cli/ and the
# Python module build on it.
file(GLOB PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(augscope_pipeline STATIC ${PIPELINE_SOURCES})
target_link_libraries(augscope_pipeline PUBLIC augment PRIVATE augscope_warnings)
