#!/usr/bin/env bash
# Records test/data/u_trap.bag, the bag of the bag-mode rostest: the simulated robot covering
# maps/test/u_trap.yaml (demo.launch, headless) for about 40 s of simulated time; topics /scan, /tf,
# /tf_static (the clock is rebuilt by rosbag play --clock). Usage: scripts/record_test_bag.sh [WALL_SECONDS]
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
seconds="${1:-4}"
out="$OC_ROOT/test/data/u_trap.bag"
[ -f "$OC_WS/devel/setup.bash" ] || { oc_log "build first (scripts/test.sh or scripts/demo.sh)"; exit 1; }
source "$OC_WS/devel/setup.bash"
export PATH="/usr/bin:$PATH" ROS_MASTER_URI="http://localhost:${OC_PORT:-11411}"
roscore -p "${OC_PORT:-11411}" > /dev/null 2>&1 &
core=$!
trap 'kill $rec $launch $core 2>/dev/null; wait 2>/dev/null' EXIT
sleep 2
roslaunch online_coverage demo.launch map:="$OC_ROOT/maps/test/u_trap.yaml" speed:=10 output_dir:=/tmp/oc_record > /dev/null 2>&1 &
launch=$!
sleep 1
rosbag record -O "$out" /scan /tf /tf_static > /dev/null 2>&1 &
rec=$!
sleep "$seconds"
kill -INT $rec; wait $rec 2>/dev/null || true
rec=
oc_log "wrote $out ($(du -h "$out" | cut -f1))"
rosbag info "$out" | sed -n '1,20p'
