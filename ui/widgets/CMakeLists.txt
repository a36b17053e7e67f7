# pats::ui — the operator station's widgets over pats::session: scene view, tree browser, control
# panel, phase strip, status strip, help overlay, main window, and the controller that owns the
# workflow on the GUI thread. No PCL, OMPL, MuJoCo or DDS here (the app adapts the transport).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

# Headers are listed too: AUTOMOC finds the Q_OBJECT classes only in files of the target.
add_library(pats_ui
  include/pats/ui/control_panel.hpp
  include/pats/ui/help_overlay.hpp
  include/pats/ui/image_projection.hpp
  include/pats/ui/main_window.hpp
  include/pats/ui/operator_actions.hpp
  include/pats/ui/operator_controller.hpp
  include/pats/ui/phase_strip.hpp
  include/pats/ui/queued_wakeup.hpp
  include/pats/ui/scene_view.hpp
  include/pats/ui/station_status.hpp
  include/pats/ui/status_strip.hpp
  include/pats/ui/theme.hpp
  include/pats/ui/tree_browser.hpp
  include/pats/ui/view_model.hpp
  src/control_panel.cpp
  src/enter_activation.cpp
  src/enter_activation.hpp
  src/help_overlay.cpp
  src/image_projection.cpp
  src/ladder_accessible.cpp
  src/ladder_accessible.hpp
  src/ladder_list.cpp
  src/ladder_list.hpp
  src/main_window.cpp
  src/operator_actions.cpp
  src/operator_controller.cpp
  src/overlay_painter.cpp
  src/overlay_painter.hpp
  src/phase_strip.cpp
  src/queued_wakeup.cpp
  src/scene_view.cpp
  src/station_status.cpp
  src/status_strip.cpp
  src/theme.cpp
  src/tree_browser.cpp
  ${PROJECT_SOURCE_DIR}/resources/ui/ui.qrc)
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
