# UI tests: support (Xvfb wrapper, golden comparison), the cloud view, the widgets.
foreach(part support cloud widgets)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
