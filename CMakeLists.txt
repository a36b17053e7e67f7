cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's CMake config looks for MPI C.
project(pats VERSION 0.1.0 DESCRIPTION "Assisted pick-and-place on Partition Tree Saliency"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# RelWithDebInfo defaults to -O2; the hot paths (segmentation) want -O3 too.
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")

# Every executable lands in <build>/bin/, every library in <build>/lib/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PatsTargets)

option(PATS_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ON)
# Real data shared beside the repository (../shared/data); tests skip cases when it is absent.
set(PATS_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared benchmark data (sod/, rgbd/, robots/, ros2_msgs/)")

# Layers, lowest first (ARCHITECTURE.md). A layer that has not landed yet is skipped.
set(PATS_LAYERS
    core/common
    core/vision
    core/session
    core/grasp
    core/motion
    core/sim
    core/executor
    comms
    comms/executor
    ui
    app/cli
    app/executor
    app/sim
    app/operator)
set(PATS_SKIP_LAYERS "" CACHE STRING "Layers (as in PATS_LAYERS) to leave out of this build")
# Accept both a CMake list and a space-separated list (-DPATS_SKIP_LAYERS="ui app/operator").
string(REPLACE " " ";" pats_skip_layers "${PATS_SKIP_LAYERS}")
foreach(layer IN LISTS PATS_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt AND NOT layer IN_LIST pats_skip_layers)
    add_subdirectory(${layer})
  endif()
endforeach()

if(PATS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Debian packages pats-operator and pats-robot (CPack; packaging/check-packages.sh).
include(${CMAKE_CURRENT_SOURCE_DIR}/packaging/Packaging.cmake)
