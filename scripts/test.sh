#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test with CTest.
# Extra arguments go to ctest (for example: scripts/test.sh -L unit).
#
# Tests whose verdict rests on simulated contact physics (label `physics`: a whole pick-and-place
# judged on the simulator's truth) run after the others and get up to three tries: a grasp that
# slips in MuJoCo is a measured property of the robot side (the trial harness's Table I counts it),
# not a regression of the code under test. Every other test runs once and must pass.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/scripts/install-deps.sh"
"$top/scripts/build.sh"
cd "${PATS_BUILD_DIR:-$top/build}"
"$top/scripts/raise-socket-buffers.sh"
status=0
echo "== tests (all but label physics)"
ctest --output-on-failure --timeout 900 -j "${PATS_TEST_JOBS:-2}" -LE physics "$@" || status=$?
echo "== tests judged on simulated physics (label physics, up to 3 tries each)"
# One at a time: two simulators and executors competing for the 2 cores make grasps slip more.
ctest --output-on-failure --timeout 900 -j 1 -L physics --repeat until-pass:3 --no-tests=ignore "$@" ||
  status=$?
exit "$status"
