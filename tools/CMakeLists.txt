# Asset generators (meshes of the bundled engine bay; run by scripts/regenerate_assets.sh) and
# synthetic_clouds, the depth-camera clouds of known ropes that fit-rope is tried and measured on.
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE augment augscope_warnings)
endforeach()
