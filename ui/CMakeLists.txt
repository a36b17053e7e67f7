# pats::ui — the operator station's widgets (Qt 6 Widgets, VTK without its Qt module) over
# pats::session. No PCL, OMPL or MuJoCo here.
#   cloud/    pats::ui_cloud  the VTK cloud view, rendered offscreen on its own thread
#   widgets/  pats::ui        scene view, tree browser, control panel, status strip, main window
foreach(part cloud widgets)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
