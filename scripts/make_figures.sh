#!/usr/bin/env bash
# Makes the README's figures: coverage_bench --snapshots for A*SPT and TWPS on two maps, composed side by side
# into docs/images/<map>_astarspt_vs_twps.png (each kept under 300 KB).
#
#   scripts/make_figures.sh [--no-build] [MAP ...]      (default maps: map1 map4)
#
# Builds into $OC_WS (default .build/ws, see scripts/common.sh) unless --no-build, in which case the binaries
# of $OC_WS are used as they are. Composes with ImageMagick's convert if present, else with Python's Pillow.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
export PATH="/usr/bin:$PATH"   # Debian's python3 (Pillow) before any other

build=1
maps=()
for a in "$@"; do
  case "$a" in
    --no-build) build=0 ;;
    -h|--help) sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) oc_log "unknown option '$a' (see --help)"; exit 2 ;;
    *) maps+=("$a") ;;
  esac
done
[ ${#maps[@]} -eq 0 ] && maps=(map1 map4)

if [ "$build" -eq 1 ]; then
  oc_install_deps
  oc_build >/dev/null
fi
bench="$OC_WS/devel/lib/online_coverage/coverage_bench"
[ -x "$bench" ] || { oc_log "$bench is missing: build first (drop --no-build)"; exit 1; }

out_dir="$OC_ROOT/docs/images"
max_bytes=300000
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out_dir"

map_args=()
for m in "${maps[@]}"; do
  yaml="$OC_ROOT/maps/$m.yaml"
  [ -f "$yaml" ] || { oc_log "no map $yaml"; exit 2; }
  map_args+=(--map "$yaml")
done
oc_log "coverage_bench --snapshots on ${maps[*]} with AStarSPT and TWPS"
env -u DISPLAY "$bench" "${map_args[@]}" --sensor neighbours --planner AStarSPT --planner TWPS --snapshots "$tmp" --quiet >"$tmp/tables.md"

# compose LEFT RIGHT OUT WIDTH: side by side with a white gap, scaled to WIDTH px, 256 colours.
compose() {
  if command -v convert >/dev/null 2>&1; then
    convert "$1" -size 24x1 xc:white "$2" +append -resize "$4x" -dither None -colors 256 -depth 8 "PNG8:$3"
  elif python3 -c 'import PIL' 2>/dev/null; then
    python3 - "$1" "$2" "$3" "$4" <<'PY'
import sys
from PIL import Image
left, right, out, width = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
a, b = Image.open(left).convert("RGB"), Image.open(right).convert("RGB")
gap = 24
both = Image.new("RGB", (a.width + gap + b.width, max(a.height, b.height)), "white")
both.paste(a, (0, 0))
both.paste(b, (a.width + gap, 0))
both = both.resize((width, round(both.height * width / both.width)), Image.LANCZOS)
both.quantize(256, dither=Image.Dither.NONE).save(out, optimize=True)
PY
  else
    oc_log "neither ImageMagick (apt-get install imagemagick) nor Pillow (python3-pil) is installed"
    return 1
  fi
}

for m in "${maps[@]}"; do
  left="$tmp/${m}_eq5_AStarSPT.png" right="$tmp/${m}_eq5_TWPS.png" out="$out_dir/${m}_astarspt_vs_twps.png"
  for width in 1800 1600 1400 1200; do
    compose "$left" "$right" "$out" "$width"
    [ "$(stat -c %s "$out")" -le "$max_bytes" ] && break
  done
  oc_log "$out: $(stat -c %s "$out") bytes, ${width} px wide"
done
