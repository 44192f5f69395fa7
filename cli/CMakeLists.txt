# The command line: one setup function per subcommand (commands.h) and the option registration
# (CLI11) over viz/ and pipeline/. Everything but main.cpp is the library augscope_cli, which the
# command-line tests link.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(augscope_cli STATIC ${CLI_SOURCES})
target_link_libraries(augscope_cli PUBLIC augscope_viz augscope_pipeline CLI11::CLI11 opencv_highgui
  ${CMAKE_DL_LIBS} PRIVATE augscope_warnings)
add_executable(augscope main.cpp)
target_link_libraries(augscope PRIVATE augscope_cli augscope_warnings)
# build/augscope: one short path for the README, the scripts and the users.
set_target_properties(augscope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
