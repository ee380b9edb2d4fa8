#!/usr/bin/env bash
# Installs what is missing, builds, runs every test (gtest through catkin), and ends with the line
# "N passed, N failed". Exits non-zero on any failure.
#   scripts/test.sh              the whole suite (Release, .build/ws)
#   scripts/test.sh --sanitize   the core, mapping, render (and parameter) gtests built with GCC's
#                                AddressSanitizer + UndefinedBehaviorSanitizer (float-cast-overflow included)
#                                in $OC_SCRATCH/ws-sanitize (/tmp/online_coverage-<hash>, see common.sh);
#                                test_mapping_coverage (minutes even unsanitized) is left out
#   scripts/test.sh --colcon     colcon build and colcon test in $OC_SCRATCH/colcon (a second full build, minutes;
#                                installs colcon's Debian packages), counted by colcon test-result
set -o pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

finish() {  # passed failed
  echo "$1 passed, $2 failed"
  [ "$2" -eq 0 ] && [ "$1" -gt 0 ]
  exit $?
}

# The gtests of the sanitizer stage: everything ROS-free (core, mapping, render) and the parameter reader.
OC_SANITIZE_TESTS=(test_map_io test_backtracking_points test_boustrophedon test_planners test_coverage test_run_json
  test_redirect test_plugins test_bench_cli test_mapping_laser test_mapping_projection test_mapping_sensor
  test_scan_mapper test_render test_hostile_inputs test_param_reader)

sanitize() {
  oc_install_deps || { echo "dependency installation failed"; finish 0 1; }
  OC_WS="$OC_SCRATCH/ws-sanitize"
  OC_BUILD_TYPE=RelWithDebInfo
  local flags="-fsanitize=address,undefined -fsanitize=float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer"
  mkdir -p "$OC_WS"
  oc_log "sanitizer build in $OC_WS: ${OC_SANITIZE_TESTS[*]}"
  if ! OC_BUILD_LOG="$OC_WS/sanitize-build.log" oc_build -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DOC_SANITIZE_TESTS="$(IFS=';'; echo "${OC_SANITIZE_TESTS[*]}")" oc_sanitize_tests; then
    echo "sanitizer build failed"
    finish 0 1
  fi
  local results="$OC_WS/sanitize-results" bin="$OC_WS/devel/lib/online_coverage" t rc passed=0 failed=0 p f
  rm -rf "$results"
  mkdir -p "$results"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$OC_ROOT/test/sanitizer/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # Devel-space environment (plugins for test_plugins); it reads unset variables, so before any set -u.
  source "$OC_WS/devel/setup.bash"
  for t in "${OC_SANITIZE_TESTS[@]}"; do
    "$bin/$t" --gtest_output="xml:$results/$t.xml" > "$results/$t.log" 2>&1
    rc=$?
    read -r p f < <(python3 - "$results/$t.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except (OSError, ET.ParseError):
    print(0, 0); sys.exit()
p = f = 0
for case in root.iter("testcase"):
    if case.find("failure") is not None or case.find("error") is not None:
        f += 1
    elif case.find("skipped") is None and case.get("status") != "notrun":
        p += 1
print(p, f)
PY
)
    passed=$((passed + p))
    failed=$((failed + f))
    # A sanitizer report at exit (a leak) or a crash fails the binary even when its cases passed.
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
      failed=$((failed + 1))
      echo "FAILED $t: exit $rc with no failed case (a sanitizer report? see $results/$t.log)"
    fi
    if grep -qE "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:" "$results/$t.log"; then
      grep -E "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:" "$results/$t.log" | head -n 5 | sed "s|^|$t: |"
    fi
    echo "$t: $p passed, $f failed, exit $rc" | sed 's/ passed, / ok, /'
  done
  finish "$passed" "$failed"
}
[ "${1:-}" = "--sanitize" ] && sanitize

# colcon build / colcon test of the package in $OC_SCRATCH/colcon (the repository as colcon's base path, so no
# link back into it), with colcon's own result count. A second full build: opt-in, not part of CI.
OC_COLCON_DEBS=(colcon python3-colcon-ros python3-colcon-cmake python3-colcon-bash python3-colcon-test-result
  python3-colcon-output python3-colcon-parallel-executor python3-colcon-package-selection
  python3-colcon-recursive-crawl python3-colcon-defaults python3-colcon-library-path python3-colcon-metadata)
colcon_suite() {
  oc_install_deps "${OC_DEBS[@]}" "${OC_COLCON_DEBS[@]}" || { echo "dependency installation failed"; finish 0 1; }
  export PATH="/usr/bin:$PATH"
  local ws="$OC_SCRATCH/colcon" log
  export MAKEFLAGS="-j${OC_JOBS:-2}"   # colcon-cmake would use every core
  mkdir -p "$ws"
  log="$ws/colcon-build.log"
  oc_log "colcon build in $ws; full log: $log"
  if ! (cd "$ws" && PYTHONUNBUFFERED=1 colcon build --base-paths "$OC_ROOT" --event-handlers console_cohesion+ \
      --parallel-workers 1 --cmake-args -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
      -DCMAKE_BUILD_TYPE="$OC_BUILD_TYPE" > "$log" 2>&1 < /dev/null); then
    grep -E 'error:|CMake Error' "$log" | head -n 20
    tail -n 30 "$log"
    echo "colcon build failed (full log: $log)"
    finish 0 1
  fi
  log="$ws/colcon-test.log"
  oc_log "colcon test; full log: $log"
  rm -rf "$ws/build/online_coverage/test_results"
  # colcon test exits 0 even when tests fail; colcon test-result counts the JUnit files.
  (cd "$ws" && colcon test --base-paths "$OC_ROOT" --event-handlers console_cohesion+ --ctest-args -j1 \
    > "$log" 2>&1 < /dev/null)
  local summary
  summary="$(cd "$ws" && colcon test-result --test-result-base build/online_coverage/test_results --verbose 2>&1)"
  grep -vE '^(Summary|$)' <<< "$summary" | tail -n 40
  grep -E '^Summary' <<< "$summary"
  # "Summary: N tests, E errors, F failures, S skipped"
  [[ "$(grep -E '^Summary' <<< "$summary")" =~ ([0-9]+)\ tests,\ ([0-9]+)\ errors,\ ([0-9]+)\ failures,\ ([0-9]+)\ skipped ]] \
    || { echo "no colcon test-result summary (full log: $log)"; finish 0 1; }
  local total="${BASH_REMATCH[1]}" bad=$((BASH_REMATCH[2] + BASH_REMATCH[3])) skipped="${BASH_REMATCH[4]}"
  finish $((total - bad - skipped)) "$bad"
}
[ "${1:-}" = "--colcon" ] && colcon_suite

# OC_CHECK_DEBS: test/test_check_sh.py runs scripts/check.sh (clang-format).
oc_install_deps "${OC_DEBS[@]}" "${OC_CHECK_DEBS[@]}" || { echo "dependency installation failed"; finish 0 1; }
mkdir -p "$OC_WS"
# oc_build prints its progress and, on failure, the errors and where the full log is.
OC_BUILD_LOG="$OC_WS/test-build.log" oc_build || { echo "build failed"; finish 0 1; }
OC_BUILD_LOG="$OC_WS/test-build-tests.log" oc_build tests || { echo "test build failed"; finish 0 1; }

results="$OC_WS/build/test_results"
rm -rf "$results"
# run_tests exits 0 even when tests fail; the JUnit files are what to trust.
(cd "$OC_WS" && catkin_make --source "$OC_ROOT" run_tests -j1) 2>&1 | grep -E '^\[ *(RUN|OK|FAILED|PASSED|SKIPPED) *\]|Failure|error:|Expected|Which is|actual' \
  | grep -v '^\[       OK \]' | tail -n 200

read -r passed failed < <(python3 - "$results" <<'PY'
import sys, pathlib, xml.etree.ElementTree as ET
passed = failed = 0
# gtest-*.xml: one per gtest binary; rosunit-*.xml: the gtest cases of each rostest node (one file per
# test-name); roslaunch-check-*.xml: the launch file checks. rostest-*.xml only summarise their
# rosunit files (and can say 0 failures for a node that failed), so they are not counted.
for f in sorted(pathlib.Path(sys.argv[1]).rglob("*.xml")):
    if f.name.startswith("rostest-"):
        continue
    try:
        root = ET.parse(f).getroot()
    except ET.ParseError:
        print(f"unreadable result file {f}", file=sys.stderr); failed += 1; continue
    for case in root.iter("testcase"):
        if case.find("failure") is not None or case.find("error") is not None:
            failed += 1
            print(f"FAILED {f.stem}: {case.get('classname')}.{case.get('name')}", file=sys.stderr)
        elif case.find("skipped") is not None or case.get("status") == "notrun":
            continue
        else:
            passed += 1
print(passed, failed)
PY
)
(cd "$OC_WS" && catkin_test_results build/test_results >/dev/null 2>&1) || [ "$failed" -gt 0 ] || failed=$((failed + 1))
finish "${passed:-0}" "${failed:-1}"
