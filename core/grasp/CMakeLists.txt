# pats::grasp — grasp and place geometry from (pixel, mask, organized cloud). Stored clouds are
# read by pats::pcd; the public headers expose Eigen and plain structs only. The filters work on
# the organized image grid, which needs no k-d tree.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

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
target_link_libraries(pats_grasp PUBLIC pats::common pats::pcd Eigen3::Eigen)
set_target_properties(pats_grasp PROPERTIES POSITION_INDEPENDENT_CODE ON)
pats_warnings(pats_grasp)
