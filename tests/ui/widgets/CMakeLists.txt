# Screenshot goldens of the operator window (pats::ui) over a real segmented scene.
if(NOT TARGET pats::ui OR NOT COMMAND pats_add_ui_test)
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Qt6 REQUIRED COMPONENTS Test)

add_library(pats_ui_widgets_test_scene STATIC scene_fixture.cpp)
target_include_directories(pats_ui_widgets_test_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pats_ui_widgets_test_scene PUBLIC pats::session pats::vision opencv_imgproc)
target_compile_definitions(pats_ui_widgets_test_scene PRIVATE
  PATS_SHARED_DATA_DIR="${PATS_SHARED_DATA_DIR}")
pats_warnings(pats_ui_widgets_test_scene)

pats_add_ui_test(ui_widgets_golden_tests LABELS unit TIMEOUT 120
  SOURCES widgets_golden_test.cpp
  LIBS pats::ui pats::session_test_support pats_ui_widgets_test_scene Qt6::Test)

# Keyboard-only operation, the status strip, the stale / lost cues, the accessibility tree, the
# fail-safe command path (heartbeat, STOP acknowledgement, latch and Resume).
foreach(suite keyboard status_strip link_cues accessibility fail_safe)
  pats_add_ui_test(ui_${suite}_tests LABELS unit TIMEOUT 120
    SOURCES ${suite}_test.cpp
    LIBS pats::ui pats::session_test_support pats_ui_widgets_test_scene Qt6::Test)
endforeach()

# OperatorController's speculative segmentation of live frames (no window; real scene).
pats_add_ui_test(ui_speculation_tests LABELS unit TIMEOUT 120
  SOURCES speculation_test.cpp
  LIBS pats::ui pats::session_test_support pats_ui_widgets_test_scene)

# Live tap -> selection painted with a noisy camera (a benchmark, not a test):
#   tests/ui/support/xvfb-run-test.sh build/bin/pats-bench-live-tap [--sigma S] [--taps N] [--exact]
add_executable(pats-bench-live-tap bench_live_tap.cpp)
target_link_libraries(pats-bench-live-tap PRIVATE pats::ui pats::session_test_support
                      pats_ui_widgets_test_scene pats_ui_test_support Qt6::Test)
target_compile_definitions(pats-bench-live-tap PRIVATE PATS_SHARED_DATA_DIR="${PATS_SHARED_DATA_DIR}")
set_target_properties(pats-bench-live-tap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
pats_warnings(pats-bench-live-tap)

# The scene view's cached selection layer equals the direct paint (private overlay_painter).
pats_add_ui_test(ui_selection_layer_tests NO_MAIN LABELS unit TIMEOUT 60
  SOURCES selection_layer_test.cpp
  LIBS pats::ui pats_ui_widgets_test_scene)
target_include_directories(ui_selection_layer_tests PRIVATE ${PROJECT_SOURCE_DIR}/ui/widgets/src)
