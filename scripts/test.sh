#!/usr/bin/env bash
# Installs what is missing, builds, runs every test (gtest through catkin), and ends with the line
# "N passed, N failed". Exits non-zero on any failure.
set -o pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

finish() {  # passed failed
  echo "$1 passed, $2 failed"
  [ "$2" -eq 0 ] && [ "$1" -gt 0 ]
  exit $?
}

oc_install_deps || { echo "dependency installation failed"; finish 0 1; }
log="$OC_WS/test-build.log"
mkdir -p "$OC_WS"
if ! oc_build > "$log" 2>&1; then
  tail -n 60 "$log"
  echo "build failed (full log: $log)"
  finish 0 1
fi
oc_build tests > "$log" 2>&1 || { tail -n 60 "$log"; echo "test build failed (full log: $log)"; finish 0 1; }

results="$OC_WS/build/test_results"
rm -rf "$results"
# run_tests exits 0 even when tests fail; the JUnit files are what to trust.
(cd "$OC_WS" && catkin_make run_tests -j1) 2>&1 | grep -E '^\[ *(RUN|OK|FAILED|PASSED|SKIPPED) *\]|Failure|error:|Expected|Which is|actual' \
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
