if(NOT TARGET pats::motion)
  return()
endif()

pats_add_gtest(pats_motion_unit_tests LABELS unit
    SOURCES time_parameterization_test.cpp triangle_mesh_test.cpp
    LIBS pats::motion)
pats_add_gtest(pats_motion_robot_tests LABELS integration
    SOURCES arm_model_test.cpp collision_scene_test.cpp motion_planner_test.cpp
    LIBS pats::motion)
