#!/usr/bin/env bash
# Static checks of the source tree, without a build:
#   format     every C++ file as .clang-format says (clang-format --dry-run -Werror)
#   maps       the generated maps and maps/README.md are what scripts/make_maps.py makes (--check)
#   sizes      no file of src/ over 500 lines, no function over 120 (scripts/check_sizes.py)
# Installs clang-format from Debian's archive when run as root and it is missing.
# Usage: scripts/check.sh          run the checks; the last line is "N passed, N failed"; exits 1 on a failure
#        scripts/check.sh --fix    format the C++ files in place (then review and commit the change)
set -o pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cd "$OC_ROOT" || exit 2

oc_install_deps "${OC_CHECK_DEBS[@]}" python3 python3-numpy python3-pil || exit 2

# The C++ sources under version control (git ls-files: a build tree or a scratch file is never checked).
cxx_files() {
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files -- '*.cpp' '*.h' '*.hpp'
  else
    find include src test -name '*.cpp' -o -name '*.h' -o -name '*.hpp'
  fi
}

if [ "${1:-}" = "--fix" ]; then
  cxx_files | xargs clang-format -i --style=file
  oc_log "formatted $(cxx_files | wc -l) files with $(clang-format --version)"
  exit 0
fi
[ $# -eq 0 ] || { echo "usage: scripts/check.sh [--fix]" >&2; exit 2; }

passed=0
failed=0
check() {  # name command...
  local name="$1"
  shift
  if "$@"; then
    echo "[ OK ] $name"
    passed=$((passed + 1))
  else
    echo "[FAIL] $name"
    failed=$((failed + 1))
  fi
}

format_check() {
  local bad
  bad="$(cxx_files | xargs clang-format --dry-run -Werror --style=file 2>&1 | grep -oE '^[^:]+\.(cpp|h|hpp):' |
         sort -u | tr -d ':')"
  [ -z "$bad" ] && return 0
  echo "not formatted as .clang-format says ($(clang-format --version | grep -oE '[0-9]+\.[0-9.]+')):"
  printf '  %s\n' $bad
  echo "fix: scripts/check.sh --fix"
  return 1
}

maps_check() {  # the generator's table only when something differs
  local out rc
  out="$(/usr/bin/python3 scripts/make_maps.py --check 2>&1)"
  rc=$?
  if [ $rc -eq 0 ]; then tail -n 1 <<<"$out"; else echo "$out"; fi
  return $rc
}

sizes_check() {
  [ -f scripts/check_sizes.py ] || { echo "scripts/check_sizes.py missing"; return 1; }
  /usr/bin/python3 scripts/check_sizes.py
}

check "format" format_check
check "maps" maps_check
check "sizes" sizes_check
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
