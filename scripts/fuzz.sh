#!/usr/bin/env bash
# Builds the libFuzzer harnesses (test/fuzz, Debian's clang, ASan+UBSan) and fuzzes one loader:
#   scripts/fuzz.sh TARGET SECONDS      TARGET: map, octomap, run_json, map_spec (or "list")
# The seed corpus comes from maps/test, test/data and test/fuzz/seeds; the working corpus is kept in
# .build/fuzz/corpus/TARGET between runs. A finding (crash, sanitizer report, uncaught exception, a hang over
# 5 s or more than 1 GB of RSS) is written to .build/fuzz/artifacts/ and the script exits non-zero.
set -o pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

OC_FUZZ_TARGETS=(map octomap run_json map_spec)
target="${1:-}"
seconds="${2:-60}"
if [ "$target" = list ]; then printf '%s\n' "${OC_FUZZ_TARGETS[@]}"; exit 0; fi
if [[ ! " ${OC_FUZZ_TARGETS[*]} " =~ " $target " ]] || ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS (TARGET: ${OC_FUZZ_TARGETS[*]})" >&2
  exit 2
fi

oc_install_deps "${OC_SANITIZE_DEBS[@]}" || exit 1
build="$OC_ROOT/.build/fuzz"
log="$build/build.log"
mkdir -p "$build"
if ! { CC=clang CXX=clang++ cmake -S "$OC_ROOT/test/fuzz" -B "$build" -DCMAKE_BUILD_TYPE=None &&
       cmake --build "$build" -j"${OC_JOBS:-2}"; } > "$log" 2>&1; then
  tail -n 40 "$log"
  echo "fuzz build failed (full log: $log)" >&2
  exit 1
fi

corpus="$build/corpus/$target"
artifacts="$build/artifacts"
mkdir -p "$corpus" "$artifacts"
seed() { [ -f "$1" ] && cp -n "$1" "$corpus/" 2>/dev/null; return 0; }
case "$target" in
  map)      for f in "$OC_ROOT"/maps/test/* "$OC_ROOT"/test/data/*.yaml "$OC_ROOT"/test/data/*.pgm \
                     "$OC_ROOT"/test/data/*.png "$OC_ROOT"/test/data/hostile/*.yaml "$OC_ROOT"/test/data/hostile/*.pgm \
                     "$OC_ROOT"/test/fuzz/seeds/map/*; do
              seed "$f"; done ;;
  octomap)  for f in "$OC_ROOT"/test/data/hostile/*.bt "$OC_ROOT"/test/data/hostile/*.ot; do seed "$f"; done ;;
  run_json) for f in "$OC_ROOT"/test/data/hostile/*.json; do seed "$f"; done ;;
  map_spec) for f in "$OC_ROOT"/test/fuzz/seeds/map_spec/*; do seed "$f"; done ;;
esac

oc_log "fuzzing $target for $seconds s (corpus $corpus)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
"$build/fuzz_$target" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=1024 -malloc_limit_mb=1024 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$target-" "$corpus"
rc=$?
if [ $rc -ne 0 ]; then
  echo "fuzz $target: finding (exit $rc); see $artifacts/$target-*" >&2
  exit 1
fi
echo "fuzz $target: no finding in $seconds s"
