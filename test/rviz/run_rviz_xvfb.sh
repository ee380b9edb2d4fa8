#!/usr/bin/env bash
# Runs rviz with an rviz config under Xvfb (a 1280x720 screen) against a private roscore, with a fake /coverage/status publisher.
#   run_rviz_xvfb.sh CONFIG OUTDIR [SECONDS]
# Writes into OUTDIR: rviz.log (rviz's stdout+stderr), alive (when rviz still ran after SECONDS),
# shot.png (the Xvfb screen just before rviz is stopped), roscore.log, pub.log.
# Used by test_rviz_panel; needs xvfb-run, rviz, roscore, rostopic and ImageMagick's import.
set -u
CONFIG="$1"
OUT="$2"
SECONDS_ALIVE="${3:-12}"
mkdir -p "$OUT"
rm -f "$OUT/alive" "$OUT/shot.png" "$OUT/rviz.log"

# OC_RVIZ_PORT / OC_RVIZ_DISPLAY pin the roscore port and the X display number (default: a free port, xvfb-run -a).
PORT="${OC_RVIZ_PORT:-$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')}"
XVFB_SERVER="-a"
[ -n "${OC_RVIZ_DISPLAY:-}" ] && XVFB_SERVER="-n ${OC_RVIZ_DISPLAY}"
export ROS_MASTER_URI="http://127.0.0.1:$PORT"
export ROS_HOSTNAME=127.0.0.1
export ROS_HOME="$OUT/ros_home"
export ROS_LOG_DIR="$OUT/ros_home/log"
mkdir -p "$ROS_LOG_DIR"

CORE=""
PUB=""
cleanup() {
  [ -n "$PUB" ] && kill "$PUB" 2>/dev/null && wait "$PUB" 2>/dev/null
  [ -n "$CORE" ] && kill -INT "$CORE" 2>/dev/null && wait "$CORE" 2>/dev/null
}
trap cleanup EXIT

roscore -p "$PORT" >"$OUT/roscore.log" 2>&1 &
CORE=$!
for _ in $(seq 1 60); do
  rosparam get /rosdistro >/dev/null 2>&1 && break
  sleep 0.25
done
if ! rosparam get /rosdistro >/dev/null 2>&1; then
  echo "roscore on port $PORT did not come up" >&2
  exit 3
fi

# A fake coverage status, so that the panel has something to show (no coverage nodelet runs here:
# the panel must also cope with its services being absent).
rostopic pub -r 2 /coverage/status online_coverage/CoverageStatus \
  "{state: exploring, planner: online_coverage/TWPS, criterion: eq5, selection: euclidean, covered_tiles: 42,
    known_reachable_tiles: 100, coverage_rate: 0.42, regions: 3, backtracks: 2, coverage_length: 50.5,
    boustrophedon_length: 41.0, backtracking_length: 9.5, planner_expanded: 1234, planner_peak_held: 56,
    planner_seconds: 0.0021, scans_inserted: 77, scans_rejected: 1}" >"$OUT/pub.log" 2>&1 &
PUB=$!

xvfb-run $XVFB_SERVER -s "-screen 0 1280x720x24" bash -c '
  rviz -d "$1" >"$2/rviz.log" 2>&1 &
  RV=$!
  sleep "$3"
  kill -0 "$RV" 2>/dev/null && echo alive >"$2/alive"
  import -window root "$2/shot.png"
  kill -INT "$RV" 2>/dev/null
  for _ in $(seq 1 20); do kill -0 "$RV" 2>/dev/null || break; sleep 0.25; done
  kill -KILL "$RV" 2>/dev/null
  wait "$RV" 2>/dev/null
  exit 0' _ "$CONFIG" "$OUT" "$SECONDS_ALIVE"
echo "xvfb-run exit $?"
