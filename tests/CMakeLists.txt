find_package(GTest REQUIRED)
include(GoogleTest)

# tests/<layer>/ mirrors the sources. Each suite's CMakeLists returns early when the target it
# tests is not part of this build (a layer not landed yet or left out with PATS_SKIP_LAYERS).
foreach(layer IN ITEMS common vision session grasp motion sim comms ui cli executor operator)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
