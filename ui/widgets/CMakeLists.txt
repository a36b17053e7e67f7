# pats::ui — the operator station's widgets over pats::session: scene view, tree browser, control
# panel, phase strip, status strip, help overlay, main window, and the controller that owns the
# workflow on the GUI thread. No PCL, OMPL, MuJoCo or DDS here (the app adapts the transport).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(pats_ui
  src/control_panel.cpp
  src/help_overlay.cpp
  src/image_projection.cpp
  src/main_window.cpp
  src/operator_actions.cpp
  src/operator_controller.cpp
  src/overlay_painter.cpp
  src/phase_strip.cpp
  src/queued_wakeup.cpp
  src/scene_view.cpp
  src/status_strip.cpp
  src/theme.cpp
  src/tree_browser.cpp
  ${PROJECT_SOURCE_DIR}/resources/ui/ui.qrc)
# AUTOMOC finds the Q_OBJECT classes only in headers that are part of the target.
file(GLOB pats_ui_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/pats/ui/*.hpp)
target_sources(pats_ui PRIVATE ${pats_ui_headers} src/overlay_painter.hpp)
add_library(pats::ui ALIAS pats_ui)
set_target_properties(pats_ui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(pats_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pats_ui PUBLIC pats::common pats::session pats::vision Qt6::Core Qt6::Gui Qt6::Widgets
                                     opencv_core
                              PRIVATE opencv_imgproc)
# The 3D cloud view (ui/cloud) joins the main window once it is part of the build.
if(TARGET pats_ui_cloud)
  target_link_libraries(pats_ui PUBLIC pats::ui_cloud)
  target_compile_definitions(pats_ui PUBLIC PATS_UI_HAS_CLOUD=1)
endif()
pats_warnings(pats_ui)
