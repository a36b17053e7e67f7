# Header-only vocabulary shared by the layers (no dependencies).
add_library(pats_common INTERFACE)
add_library(pats::common ALIAS pats_common)
target_include_directories(pats_common INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
