#!/usr/bin/env bash
# Plays a CARMEN log (converted by carmen_to_bag.py) through bag.launch at the given rates and prints one
# JSON line per run (scripts/measure_bag.py). Usage: scripts/measure_real_logs.sh LOG.gz RATE... ; the
# grid is fitted to the log's poses plus ~max_range (MAX_RANGE, 8 m). Snapshots go to OUT (/tmp/oc_real).
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
log="$1"; shift
max_range="${MAX_RANGE:-8.0}"
out="${OUT:-/tmp/oc_real}"
mkdir -p "$out"
name="$(basename "$log" .log.gz)"
bag="$out/$name.bag"
/usr/bin/python3 "$OC_ROOT/scripts/carmen_to_bag.py" "$log" "$bag"
read -r scans ox oy w h < <(zcat -f "$log" | awk -v r="$max_range" '$1 == "FLASER" { n = $2; x = $(n + 3); y = $(n + 4);
  if (c == 0 || x < a) a = x; if (c == 0 || x > b) b = x; if (c == 0 || y < d) d = y; if (c == 0 || y > e) e = y; c++ }
  END { printf "%d %.1f %.1f %.1f %.1f\n", c, a - r - 1, d - r - 1, b - a + 2 * r + 2, e - d + 2 * r + 2 }')
duration="$(zcat -f "$log" | awk '$1 == "FLASER" { if (!n++) a = $NF; b = $NF } END { print b - a }')"
source "$OC_WS/devel/setup.bash"
export PATH="/usr/bin:$PATH" ROS_MASTER_URI="http://localhost:${OC_PORT:-11611}"
roscore -p "${OC_PORT:-11611}" > /dev/null 2>&1 &
core=$!
trap 'kill $launch $core 2>/dev/null; wait 2>/dev/null' EXIT
sleep 3
for rate in "$@"; do
  dir="$out/${name}_${rate}x"
  mkdir -p "$dir"
  roslaunch online_coverage bag.launch bag:="$bag" rate:="$rate" max_range:="$max_range" output_dir:="$dir" \
      grid_origin:="[$ox, $oy]" grid_size:="[$w, $h]" > "$dir/launch.log" 2>&1 &
  launch=$!
  # The log's duration at this rate plus a margin: a scan whose transform never arrives is not counted.
  limit="$(awk -v d="$duration" -v r="$rate" 'BEGIN { printf "%.0f", d / r + 30 }')"
  result="$(/usr/bin/python3 "$OC_ROOT/scripts/measure_bag.py" --scans "$scans" --max-range "$max_range" --timeout "$limit")"
  rosservice call /coverage/save > /dev/null || true
  rosservice call /coverage/snapshot > /dev/null || true
  echo "{\"log\": \"$name\", \"rate\": $rate, \"max_range\": $max_range, \"result\": $result}"
  kill -INT $launch; wait $launch 2>/dev/null || true
  launch=
  sleep 2
done
