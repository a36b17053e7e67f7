# pats-operator: its stall monitor (unit), and the app end to end: the real app (in-process)
# against pats-sim and pats-executor over DDS, driven by QTest taps (integration, ~1–2 min).
if(NOT TARGET pats_operator_core OR NOT COMMAND pats_add_ui_test)
  return()
endif()
find_package(Qt6 REQUIRED COMPONENTS Test)
pats_add_ui_test(operator_stall_monitor_test NO_MAIN LABELS unit TIMEOUT 60
  SOURCES stall_monitor_test.cpp
  LIBS pats_operator_core)
pats_add_gtest(operator_nicer_participant_test LABELS unit TIMEOUT 60
  SOURCES nicer_participant_test.cpp
  LIBS pats_operator_core pats::common)
pats_add_ui_test(operator_child_process_test NO_MAIN LABELS unit TIMEOUT 60
  SOURCES child_process_test.cpp
  LIBS pats_operator_core Qt6::Test)

if(NOT TARGET pats_sim_app OR NOT TARGET pats_executor_app)
  return()
endif()
pats_add_ui_test(operator_e2e_test LABELS integration physics TIMEOUT 300
  SOURCES operator_e2e_test.cpp
  LIBS pats_operator_core Qt6::Test)
target_compile_definitions(operator_e2e_test PRIVATE
  PATS_BIN_DIR="$<TARGET_FILE_DIR:pats_sim_app>")
add_dependencies(operator_e2e_test pats_operator_app pats_sim_app pats_executor_app)

# `pats-operator --robot --demo` against a pats-sim and a pats-executor the test starts (~1–3 min).
pats_add_ui_test(operator_robot_demo_test LABELS integration physics TIMEOUT 400
  SOURCES robot_demo_test.cpp
  LIBS pats_operator_core Qt6::Test)
target_compile_definitions(operator_robot_demo_test PRIVATE
  PATS_BIN_DIR="$<TARGET_FILE_DIR:pats_sim_app>")
add_dependencies(operator_robot_demo_test pats_operator_app pats_sim_app pats_executor_app)

# The station's STOP / latch / Resume over DDS against comms' scripted executor peer (~5 s).
if(TARGET pats_comms_test_peer)
  pats_add_ui_test(operator_stop_over_dds_test LABELS integration TIMEOUT 120
    SOURCES stop_over_dds_test.cpp
    LIBS pats_operator_core Qt6::Test)
  target_compile_definitions(operator_stop_over_dds_test PRIVATE
    PATS_COMMS_TEST_PEER="$<TARGET_FILE:pats_comms_test_peer>")
  add_dependencies(operator_stop_over_dds_test pats_comms_test_peer)
endif()
