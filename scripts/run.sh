#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job — the operator
# app on the embedded simulated robot (pats-operator starts pats-sim and pats-executor itself).
#   - with a display ($DISPLAY or $WAYLAND_DISPLAY set): the interactive app;
#   - without one (a server, CI): under xvfb-run, the scripted demo — one whole pick-and-place,
#     progress on stdout, screenshots in out/demo/ (PATS_OUT to choose the folder).
# Extra arguments go to pats-operator (for example: scripts/run.sh --scene tabletop).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/scripts/install-deps.sh"
"$top/scripts/build.sh"
"$top/scripts/raise-socket-buffers.sh"
build=${PATS_BUILD_DIR:-$top/build}
out=${PATS_OUT:-$top/out}
operator="$build/bin/pats-operator"
if [ ! -x "$operator" ]; then
  echo "run: $operator was not built (see the build output above)" >&2
  exit 1
fi
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec "$operator" "$@"
fi
echo "run: no display — the scripted demo under xvfb-run; screenshots go to $out/demo/"
mkdir -p "$out/demo"
export QT_QPA_PLATFORM=xcb LIBGL_ALWAYS_SOFTWARE=1 QT_SCALE_FACTOR=1
exec xvfb-run -a -s "-screen 0 1600x1200x24 -nolisten tcp" "$operator" --demo --out "$out/demo" "$@"
