# The augscope command line: glue only.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(augscope ${APP_SOURCES})
target_link_libraries(augscope PRIVATE augment render CLI11::CLI11 opencv_highgui ${CMAKE_DL_LIBS}
  augscope_warnings)
