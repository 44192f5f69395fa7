# Offscreen rendering: GL context, shaders, camera, layers, colormaps, overlays, image/video writers.
# Knows nothing of the optimizer's math; takes plain arrays. Only this library includes GL headers.
# Link OSMesa alone: never libGL/GLVND/GLEW (with OSMesa after libGL, glGetString returns NULL).
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(render STATIC ${RENDER_SOURCES})
target_include_directories(render PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(render PRIVATE GL_GLEXT_PROTOTYPES)
target_link_libraries(render
  PUBLIC augscope_core Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBPNG nlohmann_json::nlohmann_json augscope_warnings)
target_include_directories(render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's fixed-size expressions in the tube
# builder; keep it a warning there so -Werror builds pass.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # clang has no such warning (the fuzz build)
  set_source_files_properties(layers.cpp PROPERTIES COMPILE_OPTIONS "-Wno-error=maybe-uninitialized")
endif()

# Modules (core/module_loader.h): their libraries load only in a process that uses them.
augscope_module(augscope_mp4 modules/mp4_module.cpp PkgConfig::LIBAV opencv_imgproc)
target_include_directories(augscope_mp4 SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(render augscope_mp4)
augscope_module(augscope_window modules/window_module.cpp opencv_highgui)
target_include_directories(augscope_window SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(render augscope_window)
augscope_module(augscope_codecs modules/codec_module.cpp opencv_imgcodecs)
target_include_directories(augscope_codecs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(render augscope_codecs)
