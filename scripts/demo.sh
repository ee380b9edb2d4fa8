#!/usr/bin/env bash
# The main job on an embedded default: installs what is missing, builds, and runs the coverage
# benchmark on maps/map1.yaml with TWPS, printing the table. Extra arguments go to coverage_bench
# (e.g. scripts/demo.sh --planner all --json out/run.json).
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

oc_install_deps
log="$OC_WS/demo-build.log"
mkdir -p "$OC_WS"
oc_build > "$log" 2>&1 || { tail -n 40 "$log"; oc_log "build failed (full log: $log)"; exit 1; }
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--map "$OC_ROOT/maps/map1.yaml" --planner TWPS)
exec "$OC_WS/devel/lib/online_coverage/coverage_bench" "${args[@]}"
