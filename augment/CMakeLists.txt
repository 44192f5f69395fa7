# The method: SE(3) math, scene and example model, SDF, objectives, solver, IK, trace.
# No rendering and no image I/O here.
# objectives/: one file per objective (objectives.h lists them).
file(GLOB OBJECTIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/objectives/*.cpp)
file(GLOB AUGMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(augment STATIC ${AUGMENT_SOURCES} ${OBJECTIVE_SOURCES})
target_include_directories(augment PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_include_directories(augment SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(augment
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE augscope_warnings fcl assimp::assimp orocos-kdl urdfdom::urdfdom_model ${PCL_LIBRARIES})
# The solver's hot path at -O3, which is faster here (docs/benchmarks.md). -O3 changes no
# floating-point result: no -ffast-math, and without -mfma nothing is contracted. Not in sanitizer
# builds, which keep their own -O1.
if(NOT AUGSCOPE_SANITIZE AND NOT AUGSCOPE_FUZZ)
  set_source_files_properties(
    ${OBJECTIVE_SOURCES} objectives.cpp sdf_batch.cpp moved_points.cpp solver.cpp se3.cpp
    DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release,RelWithDebInfo>:-O3>")
endif()
