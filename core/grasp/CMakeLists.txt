# pats::grasp — grasp and place geometry from (pixel, mask, organized cloud). PCL stays private
# (PCD reading in cloud_io.cpp): the public headers expose Eigen and plain structs only. The
# filters work on the organized image grid, which needs no k-d tree.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

add_library(pats_grasp
    src/cloud_filter.cpp
    src/cloud_io.cpp
    src/convex_hull_2d.cpp
    src/grasp_planner.cpp
    src/organized_cloud.cpp
    src/place_planner.cpp
    src/plane_fit.cpp
    src/support_plane.cpp)
add_library(pats::grasp ALIAS pats_grasp)
target_include_directories(pats_grasp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pats_grasp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# The component libraries themselves, not PCL_LIBRARIES nor the pcl_* targets: those carry every
# VTK module PCL was built with, GUISupportQt (Qt5) among them. libpcl_io.so pulls in only the VTK
# IO modules it needs through its own DT_NEEDED entries.
target_link_libraries(pats_grasp PUBLIC pats::common Eigen3::Eigen
                      PRIVATE ${PCL_COMMON_LIBRARY} ${PCL_IO_LIBRARY})
set_target_properties(pats_grasp PROPERTIES POSITION_INDEPENDENT_CODE ON)
pats_warnings(pats_grasp)
