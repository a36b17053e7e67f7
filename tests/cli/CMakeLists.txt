if(NOT TARGET pats)
  return()
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
find_package(nlohmann_json REQUIRED)

pats_add_gtest(pats_cli_tests LABELS integration
  SOURCES cli_test.cpp
  LIBS opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(pats_cli_tests pats)

# pats trial: the harness's parts, and one short trial when the robot programs exist.
if(TARGET pats_cli_trial)
  include(${CMAKE_CURRENT_SOURCE_DIR}/trial_tests.cmake)
endif()
