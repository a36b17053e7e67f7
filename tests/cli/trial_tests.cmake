# Tests of `pats trial` (included by tests/cli/CMakeLists.txt when the harness is built).
pats_add_gtest(pats_trial_harness_tests LABELS unit
    SOURCES trial_harness_test.cpp
    LIBS pats_cli_trial)

# One object through the whole trial: pats-sim and pats-executor as child processes.
if(TARGET pats_sim_app AND TARGET pats_executor_app)
  pats_add_gtest(pats_trial_cli_tests LABELS integration physics
      SOURCES trial_cli_test.cpp
      LIBS nlohmann_json::nlohmann_json
      TIMEOUT 300)
  add_dependencies(pats_trial_cli_tests pats pats_sim_app pats_executor_app)
endif()

# `pats faults`: every fail-safe scenario on real processes.
if(TARGET pats_cli_faults AND TARGET pats_sim_app AND TARGET pats_executor_app)
  pats_add_gtest(pats_faults_cli_tests LABELS integration physics
      SOURCES faults_cli_test.cpp
      LIBS nlohmann_json::nlohmann_json
      TIMEOUT 900)
  add_dependencies(pats_faults_cli_tests pats pats_sim_app pats_executor_app)
endif()
