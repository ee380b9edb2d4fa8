#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs demo.launch headless on maps/map1.yaml with
# TWPS and the simulated laser, faster than real time. Prints progress and the summary when coverage is
# complete, writes run.json and octomap.bt into out/ (or output_dir:=), and exits.
#
#   scripts/demo.sh                 headless, as above
#   scripts/demo.sh --rviz          the same run shown in rviz (needs a display); rviz stays open at the end
#                                   and the demo ends when you close it
#   scripts/demo.sh --bench [ARGS]  the coverage benchmark instead (coverage_bench ARGS; default map1, TWPS)
#   scripts/demo.sh [NAME:=VALUE]   demo.launch arguments, e.g. map:=maps/map4.yaml planner:=online_coverage/AStarSPT
#                                   speed:=50 robot_radius:=0.17; an argument demo.launch does not declare is
#                                   an error (exit 2), listing the ones it does
#
# Environment: OC_DEMO_PORT (the private ROS master port, 11611), OC_SKIP_BUILD=1 (no install and no build:
# use the workspace $OC_WS as it is), OC_WS (the workspace, .build/ws).
# Exit codes: 0 the coverage completed and its files are written; 1 the build or the run failed (a FATAL
# of a node ends the run at once with its message); 2 bad arguments.
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

usage() { sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

mode=demo
case "${1:-}" in
  --bench) mode=bench; shift ;;
  --rviz) mode=rviz; shift ;;
  -h|--help) usage; exit 0 ;;
esac

launch_file="$OC_ROOT/launch/demo.launch"
port="${OC_DEMO_PORT:-11611}"
if [ "$mode" != bench ]; then
  [[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1024 ] && [ "$port" -le 65535 ] || {
    oc_log "OC_DEMO_PORT=$port is not a port number in 1024-65535"; exit 2; }
  # The arguments demo.launch declares (its top-level <arg> elements), to reject the others: roslaunch
  # itself ignores an argument that the launch file does not declare.
  mapfile -t known < <(python3 - "$launch_file" <<'PY'
import sys, xml.etree.ElementTree as ET
for a in ET.parse(sys.argv[1]).getroot().findall("arg"):
    print(a.get("name"))
PY
)
  [ ${#known[@]} -gt 0 ] || { oc_log "could not read the arguments of $launch_file"; exit 1; }
  own=(watch watch_required rviz_required)   # set by this script from its mode
  allowed=()
  for a in "${known[@]}"; do [[ " ${own[*]} " == *" $a "* ]] || allowed+=("$a"); done
  map="$OC_ROOT/maps/map1.yaml"
  planner=online_coverage/TWPS
  out="$OC_ROOT/out"
  user_args=()
  for a in "$@"; do
    if [[ ! "$a" =~ ^([A-Za-z_][A-Za-z0-9_]*):=(.*)$ ]]; then
      oc_log "'$a' is not an option (--rviz, --bench, --help) nor a demo.launch argument NAME:=VALUE"
      exit 2
    fi
    name="${BASH_REMATCH[1]}"
    value="${BASH_REMATCH[2]}"
    if [[ " ${known[*]} " != *" $name "* ]]; then
      oc_log "unknown argument '$name' ($a): demo.launch declares ${allowed[*]}"
      oc_log "(roslaunch online_coverage demo.launch --ros-args lists them with their defaults)"
      exit 2
    fi
    case "$name" in
      # Relative paths are the user's (the nodes run in ~/.ros): make them absolute.
      map) value="$(realpath -m -- "$value")"; map="$value"
           [ -f "$map" ] || { oc_log "$a: no such map file $map"; exit 2; } ;;
      output_dir) value="$(realpath -m -- "$value")"; out="$value" ;;
      planner) planner="$value" ;;
      watch|watch_required|rviz_required)  # the list "own" above
        oc_log "'$name' is set by demo.sh itself (run roslaunch online_coverage demo.launch to choose it)"; exit 2 ;;
      rviz) [ "$value" != true ] || mode=rviz; continue ;;
    esac
    user_args+=("$name:=$value")
  done
fi

if [ "${OC_SKIP_BUILD:-0}" = 1 ]; then
  [ -f "$OC_WS/devel/setup.bash" ] || { oc_log "OC_SKIP_BUILD=1 but $OC_WS is not built (no devel/setup.bash)"; exit 1; }
else
  oc_install_deps
  OC_BUILD_LOG="$OC_WS/demo-build.log" oc_build || exit 1
fi

if [ "$mode" = bench ]; then
  args=("$@")
  [ ${#args[@]} -eq 0 ] && args=(--map "$OC_ROOT/maps/map1.yaml" --planner TWPS)
  exec "$OC_WS/devel/lib/online_coverage/coverage_bench" "${args[@]}"
fi

launch_mode=(rviz:=false watch_required:=true rviz_required:=false)
if [ "$mode" = rviz ]; then
  if [ -z "${DISPLAY:-}" ]; then
    oc_log "--rviz needs a display (DISPLAY is not set); run without it for the headless job"
    exit 1
  fi
  # coverage_watch still saves and prints the summary when the coverage is complete, but the launch (and
  # rviz) goes on until the user closes rviz.
  launch_mode=(rviz:=true watch_required:=false rviz_required:=true)
fi

mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
touch "$tmp/started"   # run.json and octomap.bt must be newer than this: never report a stale file
set +u
source "$OC_WS/devel/setup.bash"
export PATH="/usr/bin:$PATH"
# A private ROS master port, so that the demo does not disturb (or join) another ROS system.
export ROS_MASTER_URI="http://localhost:$port"
oc_log "running demo.launch on $map with $planner (outputs in $out, ROS master port $port)"
[ "$mode" = rviz ] && oc_log "rviz stays open when the coverage is complete: close it to end the demo"

# roslaunch's output, less its banner; a FATAL line (a nodelet that cannot start: a bad parameter, an unknown
# plugin, a map that does not load) stops the launch at once. $tmp/pid: roslaunch's pid; $tmp/fatal: the lines.
noise='^[[:space:]]*$|process\[|started roslaunch|SUMMARY|PARAMETERS|NODES|ROS_MASTER_URI|setting /run_id|auto-starting|^ \* |^  /|killing on exit|shutting down|done$|REQUIRED process|log file:|Initiating shutdown|====|process has finished|core service|Loading nodelet|waitForService|-> /coverage/goal|Unloading nodelet|Initializing nodelet|^\[master\]|^\[rosout|^\.\.\. logging to|Checking log directory|Press Ctrl-C|Done checking log|^    [a-z_]+ \([a-z_]+/[a-z_]+\)$'
noise+="|^"$'\e'"\\]2;"   # the terminal title roslaunch sets
shopt -s extglob
watch_output() {
  local line
  while IFS= read -r line; do
    if [[ "$line" == *"[FATAL]"* ]]; then
      printf '%s\n' "$line" >> "$tmp/fatal"
      kill -INT "$(cat "$tmp/pid")" 2>/dev/null || true
    fi
    [[ "${line//$'\e['*([0-9;])m/}" =~ $noise ]] || printf '%s\n' "$line"   # matched without colours
  done
}
set +e
(echo "$BASHPID" > "$tmp/pid"; exec roslaunch --port "$port" online_coverage demo.launch \
  map:="$map" planner:=online_coverage/TWPS speed:=100 output_dir:="$out" watch:=true \
  "${launch_mode[@]}" "${user_args[@]}" 2>&1) | watch_output
rc=${PIPESTATUS[0]}
set -e
if [ -s "$tmp/fatal" ]; then
  oc_log "the run stopped on a FATAL error:"
  sed -e 's/\x1b\[[0-9;]*m//g' -e 's/^/  /' "$tmp/fatal" >&2
  exit 1
fi
if ! { [ "$out/run.json" -nt "$tmp/started" ] && [ "$out/octomap.bt" -nt "$tmp/started" ]; }; then
  oc_log "the run did not finish: no new $out/run.json (roslaunch exit $rc)"
  exit 1
fi
oc_log "wrote $out/run.json and $out/octomap.bt"
