# UI test support: the Xvfb wrapper for CTest (pats_add_ui_test), the golden-screenshot
# comparison (pats_ui_test_support) and the UI test main (pats_ui_test_main).
find_package(Qt6 COMPONENTS Core Gui Widgets Test QUIET)
if(NOT Qt6_FOUND)
  message(STATUS "UI tests skipped: Qt 6 (Core, Gui, Widgets, Test) not found")
  return()
endif()
find_program(PATS_XVFB Xvfb)
if(NOT PATS_XVFB)
  message(STATUS "UI tests skipped: Xvfb not found (package xvfb)")
  return()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/PatsUiTest.cmake)

add_library(pats_ui_test_support STATIC src/golden.cpp src/widget_capture.cpp)
target_include_directories(pats_ui_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pats_ui_test_support PUBLIC Qt6::Gui Qt6::Widgets Qt6::Test GTest::gtest)
target_compile_definitions(pats_ui_test_support PRIVATE
    PATS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PATS_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_features(pats_ui_test_support PUBLIC cxx_std_20)
pats_warnings(pats_ui_test_support)

# The main of every UI test: GL default surface format (when the cloud view is built), a
# QApplication, then the tests. `--gtest_list_tests` needs no application.
add_library(pats_ui_test_main STATIC src/ui_test_main.cpp)
target_link_libraries(pats_ui_test_main PUBLIC Qt6::Widgets GTest::gtest)
if(TARGET pats::ui_cloud)
  target_link_libraries(pats_ui_test_main PUBLIC pats::ui_cloud)
  target_compile_definitions(pats_ui_test_main PRIVATE PATS_UI_TEST_WITH_CLOUD=1)
endif()
pats_warnings(pats_ui_test_main)

pats_add_ui_test(ui_golden_test LABELS unit SOURCES golden_test.cpp)
