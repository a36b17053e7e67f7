#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job.
# Until the operator app lands, the main job is `pats saliency` on the bundled sample images
# (plus the shared benchmark sample when ../shared/data is beside the repository): it writes one
# saliency map per image to out/saliency/ and a contact sheet (image beside map) to
# out/contact_sheet.png.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/scripts/install-deps.sh"
"$top/scripts/build.sh"
build=${PATS_BUILD_DIR:-$top/build}
out=${PATS_OUT:-$top/out}
inputs=("$top/resources/samples")
shared="$top/../shared/data/sod/MSRA10K_sample/images"
[ -d "$shared" ] && inputs+=("$shared")
"$build/bin/pats" saliency --out "$out/saliency" --sheet "$out/contact_sheet.png" "${inputs[@]}"
echo "pats: saliency maps in $out/saliency/, contact sheet: $out/contact_sheet.png"
