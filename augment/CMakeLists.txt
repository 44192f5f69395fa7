# The method: SE(3) math, scene and example model, SDF, objectives, solver, IK, trace.
# No rendering and no image I/O here.
file(GLOB AUGMENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/objectives/*.cpp)
add_library(augment STATIC ${AUGMENT_SOURCES})
target_include_directories(augment PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_include_directories(augment SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(augment
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE augscope_warnings fcl assimp::assimp orocos-kdl urdfdom::urdfdom_model ${PCL_LIBRARIES})
