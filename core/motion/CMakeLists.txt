# pats::motion — arm model (urdfdom + KDL), IK, collision (FCL + octomap), OMPL planning, timing.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)

add_library(pats_motion
    src/arm_model.cpp
    src/collision_scene.cpp
    src/inverse_kinematics.cpp
    src/motion_planner.cpp
    src/robot_configs.cpp
    src/time_parameterization.cpp
    src/triangle_mesh.cpp)
add_library(pats::motion ALIAS pats_motion)
target_include_directories(pats_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pats_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS}
                           ${urdfdom_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(pats_motion
    PUBLIC pats::common Eigen3::Eigen
    PRIVATE ${OMPL_LIBRARIES} fcl ${OCTOMAP_LIBRARIES} ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
set_target_properties(pats_motion PROPERTIES POSITION_INDEPENDENT_CODE ON)
pats_warnings(pats_motion)
