#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test with CTest.
# Extra arguments go to ctest (for example: scripts/test.sh -L unit).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/scripts/install-deps.sh"
"$top/scripts/build.sh"
cd "${PATS_BUILD_DIR:-$top/build}"
ctest --output-on-failure --timeout 900 -j "${PATS_TEST_JOBS:-2}" "$@"
