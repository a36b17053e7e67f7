#!/usr/bin/env bash
# Runs one command under a private Xvfb with the pinned settings of the screenshot tests
# (OPERATOR_UI.md): xcb platform, Mesa llvmpipe, scale factor 1, Fusion style.
#
# Unlike `xvfb-run -a`, which probes /tmp/.X<n>-lock and can hand the same display to two tests
# started at once (CTest runs -j2), the X server picks a free display itself (-displayfd) and
# reports it when it is ready to accept connections. Each run gets its own runtime folder;
# the server is stopped when the command ends. Exit status: the command's, or 125 when Xvfb
# does not come up.
#
# Usage: xvfb-run-test.sh <command> [args...]
#   PATS_XVFB_SCREEN  screen geometry and depth (default 1600x1200x24)
set -uo pipefail
if [ $# -eq 0 ]; then
  echo "usage: $0 <command> [args...]" >&2
  exit 2
fi
screen=${PATS_XVFB_SCREEN:-1600x1200x24}
work=$(mktemp -d "${TMPDIR:-/tmp}/pats-xvfb.XXXXXX")
xvfb_pid=
cleanup() {
  if [ -n "$xvfb_pid" ]; then
    kill "$xvfb_pid" 2>/dev/null
    wait "$xvfb_pid" 2>/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

Xvfb -displayfd 3 -screen 0 "$screen" -nolisten tcp -noreset +extension GLX \
  3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
display=
for _ in $(seq 1 200); do
  if grep -q '^[0-9][0-9]*$' "$work/display" 2>/dev/null; then
    display=$(head -n1 "$work/display")
    break
  fi
  if ! kill -0 "$xvfb_pid" 2>/dev/null; then
    break
  fi
  sleep 0.05
done
if [ -z "$display" ]; then
  echo "xvfb-run-test: Xvfb did not start:" >&2
  cat "$work/xvfb.log" >&2
  exit 125
fi

mkdir -m 700 "$work/runtime"
export DISPLAY=":$display"
export XDG_RUNTIME_DIR="$work/runtime"
export QT_QPA_PLATFORM=xcb
export LIBGL_ALWAYS_SOFTWARE=1
export GALLIUM_DRIVER=llvmpipe
export QT_SCALE_FACTOR=1
export QT_ENABLE_HIGHDPI_SCALING=0
export QT_STYLE_OVERRIDE=Fusion
unset QT_SCREEN_SCALE_FACTORS QT_AUTO_SCREEN_SCALE_FACTOR QT_FONT_DPI QT_QPA_PLATFORMTHEME
unset WAYLAND_DISPLAY XAUTHORITY
"$@"
