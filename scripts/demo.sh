#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs demo.launch headless on maps/map1.yaml with
# TWPS and the simulated laser, faster than real time. Prints progress and the summary when coverage is
# complete, writes out/run.json and out/octomap.bt, and exits.
#
#   scripts/demo.sh                 headless, as above
#   scripts/demo.sh --rviz          the same run shown in rviz (needs a display)
#   scripts/demo.sh --bench [ARGS]  the coverage benchmark instead (coverage_bench ARGS; default map1, TWPS)
#   scripts/demo.sh [roslaunch args] e.g. map:=$PWD/maps/map4.yaml planner:=online_coverage/AStarSPT speed:=50
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

oc_install_deps
log="$OC_WS/demo-build.log"
mkdir -p "$OC_WS"
oc_build > "$log" 2>&1 || { tail -n 40 "$log"; oc_log "build failed (full log: $log)"; exit 1; }

if [ "${1:-}" = "--bench" ]; then
  shift
  args=("$@")
  [ ${#args[@]} -eq 0 ] && args=(--map "$OC_ROOT/maps/map1.yaml" --planner TWPS)
  exec "$OC_WS/devel/lib/online_coverage/coverage_bench" "${args[@]}"
fi

rviz=false
if [ "${1:-}" = "--rviz" ]; then
  shift
  if [ -z "${DISPLAY:-}" ]; then
    oc_log "--rviz needs a display (DISPLAY is not set); run without it for the headless job"
    exit 1
  fi
  rviz=true
fi

out="$OC_ROOT/out"
mkdir -p "$out"
set +u
source "$OC_WS/devel/setup.bash"
export PATH="/usr/bin:$PATH"
# A private ROS master port, so that the demo does not disturb (or join) another ROS system.
export ROS_MASTER_URI="http://localhost:${OC_DEMO_PORT:-11611}"
oc_log "running demo.launch on maps/map1.yaml with online_coverage/TWPS (outputs in $out)"
roslaunch --port "${OC_DEMO_PORT:-11611}" online_coverage demo.launch \
  map:="$OC_ROOT/maps/map1.yaml" planner:=online_coverage/TWPS speed:=100 \
  output_dir:="$out" watch:=true rviz:="$rviz" "$@" 2>&1 \
  | grep --line-buffered -v -E '^\s*$|process\[|started roslaunch|SUMMARY|PARAMETERS|NODES|ROS_MASTER_URI|setting /run_id|auto-starting|^ \* |^  /|killing on exit|shutting down|done$|REQUIRED process|log file:|Initiating shutdown|====|process has finished|core service|Loading nodelet|waitForService|-> /coverage/goal|Unloading nodelet|Initializing nodelet|^\[master\]|^\[rosout'
test -s "$out/run.json" && test -s "$out/octomap.bt" || { oc_log "the run did not finish (no $out/run.json)"; exit 1; }
oc_log "wrote $out/run.json and $out/octomap.bt"
