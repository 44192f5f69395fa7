# What every layer shares and nothing else: the one exception type for bad input, and the loader
# of the modules (module_loader.h). Header-only.
add_library(augscope_core INTERFACE)
target_include_directories(augscope_core INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(augscope_core INTERFACE
  AUGSCOPE_MODULE_DIR="${CMAKE_BINARY_DIR}/modules")
target_link_libraries(augscope_core INTERFACE ${CMAKE_DL_LIBS})

# augscope_module(NAME SOURCE LIBRARIES...): lib<NAME>.so in the build's modules/ folder, which
# core::moduleFunction loads on first use. The libraries it links are loaded only then.
function(augscope_module name source)
  add_library(${name} MODULE ${source})
  target_link_libraries(${name} PRIVATE augscope_core augscope_warnings ${ARGN})
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/modules)
endfunction()
