# What every layer shares and nothing else: the one exception type for bad input. Header-only.
add_library(augscope_core INTERFACE)
target_include_directories(augscope_core INTERFACE ${PROJECT_SOURCE_DIR})
