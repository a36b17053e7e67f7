# The cloud view (pats::ui_cloud) under Xvfb: golden screenshot of a real mOSD scene, pixel
# mapping of the highlight, bad input, mouse and touch; and its frame-time benchmark.
if(NOT TARGET pats::ui_cloud OR NOT COMMAND pats_add_ui_test)
  return()
endif()

add_library(pats_ui_cloud_test_scene STATIC mosd_preview.cpp)
target_include_directories(pats_ui_cloud_test_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pats_ui_cloud_test_scene PUBLIC pats::session opencv_core)
target_compile_definitions(pats_ui_cloud_test_scene PRIVATE
    PATS_SHARED_DATA_DIR="${PATS_SHARED_DATA_DIR}")
pats_warnings(pats_ui_cloud_test_scene)

pats_add_ui_test(ui_cloud_view_test LABELS unit TIMEOUT 120 SOURCES cloud_view_test.cpp
                 LIBS pats::ui_cloud pats_ui_cloud_test_scene)

# Frame-time benchmark (not a test): tests/ui/support/xvfb-run-test.sh build/bin/pats-bench-cloud-view
add_executable(pats-bench-cloud-view bench_cloud_view.cpp)
target_link_libraries(pats-bench-cloud-view PRIVATE pats::ui_cloud pats_ui_cloud_test_scene
                                               pats_ui_test_support)
set_target_properties(pats-bench-cloud-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
pats_warnings(pats-bench-cloud-view)
