#!/usr/bin/env bash
# Measures rviz's frame rate on a large run: a private roscore, publish_large_run (a COLS x ROWS-tile run on the
# coverage nodelet's topics at RATE Hz), and rviz with CONFIG under Xvfb at
# 1280x720, once per VARIANT; the Coverage panel logs rviz's own frame-rate readout every second
# (OC_RVIZ_FPS_LOG). Prints each variant's readings and their median (the first 5 s left out: rviz is still
# loading the messages).
#   measure_fps.sh CONFIG OUTDIR [SECONDS [COLS ROWS RATE [VARIANT...]]]     (default 30 s, 1000 1000 2, "config::")
# A VARIANT is LABEL:DISABLE:VIEW: the names of displays to switch off (separated by ';'; DISPLAY#NS: only the
# marker namespace NS of that MarkerArray display), and the top-down
# view: empty (the config's), "whole" (the whole run), or "X Y SCALE" (centre [m], scale [px/m]).
# Environment: PUBLISH_LARGE_RUN (the executable; default: found with catkin_find), OC_RVIZ_PORT (roscore port,
# default a free one).
# Writes into OUTDIR/LABEL: the config used (config.rviz), rviz.log, shot.png, fps.txt; OUTDIR/publisher.log.
# Needs a sourced workspace (the panel plugin, the messages), xvfb-run, rviz, roscore and ImageMagick's import.
set -u
CONFIG="$1"
OUT="$2"
SECS="${3:-30}"
COLS="${4:-1000}"
ROWS="${5:-1000}"
RATE="${6:-2}"
shift $(($# < 6 ? $# : 6))
VARIANTS=("$@")
[ ${#VARIANTS[@]} -gt 0 ] || VARIANTS=("config::")
mkdir -p "$OUT"

PUB_EXE="${PUBLISH_LARGE_RUN:-$(catkin_find --first-only online_coverage publish_large_run 2>/dev/null)}"
[ -x "$PUB_EXE" ] || { echo "publish_large_run not found (build it: make publish_large_run)" >&2; exit 2; }

# make_config DIR DISABLE VIEW: DIR/config.rviz, CONFIG with those displays off and that view.
make_config() {
/usr/bin/python3 - "$CONFIG" "$1/config.rviz" "$2" "$3" "$COLS" "$ROWS" <<'EOF'
import sys, yaml
src, dst, disable, view, cols, rows = sys.argv[1:7]
cfg = yaml.safe_load(open(src))
names = [n for n in disable.split(";") if n]
displays = cfg["Visualization Manager"]["Displays"]
for n in names:
    n, _, ns = n.partition("#")  # DISPLAY#NAMESPACE: only that marker namespace off
    hit = [d for d in displays if d.get("Name") == n]
    if not hit:
        sys.exit("no display named %r in %s (have: %s)" % (n, src, ", ".join(d.get("Name", "?") for d in displays)))
    for d in hit:
        if ns:
            d["Namespaces"] = dict(d.get("Namespaces") or {}, **{ns: False})
        else:
            d["Enabled"] = False
            d["Value"] = False
current = cfg["Visualization Manager"]["Views"]["Current"]
if view == "whole":
    # publish_large_run's tiles are 0.2 m (robot radius 0.1), origin at 0: fit COLS x ROWS tiles into the
    # render area (about 900 x 600 px at 1280x720 with the left dock).
    w, h = 0.2 * int(cols), 0.2 * int(rows)
    current["X"], current["Y"], current["Scale"] = w / 2, h / 2, min(900 / w, 600 / h)
elif view:
    x, y, scale = (float(v) for v in view.split())
    current["X"], current["Y"], current["Scale"] = x, y, scale
yaml.safe_dump(cfg, open(dst, "w"), default_flow_style=False, sort_keys=False)
EOF
}

PORT="${OC_RVIZ_PORT:-$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')}"
export ROS_MASTER_URI="http://127.0.0.1:$PORT"
export ROS_HOSTNAME=127.0.0.1
export ROS_HOME="$OUT/ros_home"
export ROS_LOG_DIR="$OUT/ros_home/log"
mkdir -p "$ROS_LOG_DIR"
CORE=""
PUB=""
cleanup() {
  [ -n "$PUB" ] && kill -INT "$PUB" 2>/dev/null && wait "$PUB" 2>/dev/null
  [ -n "$CORE" ] && kill -INT "$CORE" 2>/dev/null && wait "$CORE" 2>/dev/null
}
trap cleanup EXIT
roscore -p "$PORT" >"$OUT/roscore.log" 2>&1 &
CORE=$!
for _ in $(seq 1 60); do
  rosparam get /rosdistro >/dev/null 2>&1 && break
  sleep 0.25
done

stdbuf -oL "$PUB_EXE" "$COLS" "$ROWS" "$RATE" >"$OUT/publisher.log" 2>&1 &
PUB=$!
# The run is computed first (tens of seconds for 1000 x 1000 tiles): start rviz once it publishes.
for _ in $(seq 1 600); do
  grep -q "publishing at" "$OUT/publisher.log" && break
  kill -0 "$PUB" 2>/dev/null || { echo "publish_large_run ended:" >&2; cat "$OUT/publisher.log" >&2; exit 3; }
  sleep 0.5
done
grep -h "publishing at" "$OUT/publisher.log"

for variant in "${VARIANTS[@]}"; do
  IFS=: read -r label disable view <<<"$variant"
  dir="$OUT/$label"
  mkdir -p "$dir"
  rm -f "$dir/rviz.log" "$dir/shot.png" "$dir/fps.txt"
  make_config "$dir" "$disable" "$view" || exit 2
  OC_RVIZ_FPS_LOG=1 xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
    stdbuf -oL -eL rviz -d "$1" >"$2/rviz.log" 2>&1 &  # line-buffered: a crash keeps the log
    RV=$!
    sleep "$3"
    import -window root "$2/shot.png"
    kill -INT "$RV" 2>/dev/null
    for _ in $(seq 1 20); do kill -0 "$RV" 2>/dev/null || break; sleep 0.25; done
    kill -KILL "$RV" 2>/dev/null
    wait "$RV" 2>/dev/null
    exit 0' _ "$dir/config.rviz" "$dir" "$SECS"
  # "[ INFO] [<wall time>]: CoveragePanel: rviz frame rate 24 fps": the readings after the first 5.
  grep -o 'rviz frame rate [0-9]* fps' "$dir/rviz.log" | awk '{print $4}' | tail -n +6 >"$dir/fps.txt"
  n=$(wc -l <"$dir/fps.txt")
  if [ "$n" -eq 0 ]; then
    echo "$label: no frame-rate readings in $dir/rviz.log" >&2
    continue
  fi
  median=$(sort -n "$dir/fps.txt" | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}')
  echo "$label: median $median fps; readings: $(tr '\n' ' ' <"$dir/fps.txt"); load average $(cut -d' ' -f1-3 /proc/loadavg)"
done
