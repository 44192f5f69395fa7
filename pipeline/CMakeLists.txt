# The pipeline layer: runs, batches, shards, resumption, evaluation scoring, recording simulation and
# dataset export on top of augment/. No rendering and no command-line parsing: viz/, cli/ and the
# Python module build on it.
file(GLOB PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(augscope_pipeline STATIC ${PIPELINE_SOURCES})
target_link_libraries(augscope_pipeline PUBLIC augment PRIVATE augscope_warnings)
# Debian's serial HDF5 C library (libhdf5-dev) for the dataset export. Named "hdf5-serial": the
# plain "hdf5" module may be the OpenMPI build, which PCL's dependencies also install.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-serial)  # GLOBAL: the fuzz target too
target_link_libraries(augscope_pipeline PRIVATE PkgConfig::HDF5)
