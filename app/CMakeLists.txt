# The augscope command line: glue only.
# Everything but main.cpp is the static library augscope_app, which the Python module (python/)
# links too, so both run the same pipeline and figure code.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(augscope_app STATIC ${APP_SOURCES})
target_include_directories(augscope_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(augscope_app PUBLIC augment render CLI11::CLI11 opencv_highgui ${CMAKE_DL_LIBS}
  PRIVATE augscope_warnings)
add_executable(augscope main.cpp)
target_link_libraries(augscope PRIVATE augscope_app augscope_warnings)
