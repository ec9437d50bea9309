#!/usr/bin/env bash
# Writes scripts/hot_functions.txt: the (mangled) functions that the HP115
# periodic-orbit benchmark and the main job's Hopf analysis execute, which
# CMake has lld place first in the bifctl executable (BIFCTL_ORDER_FUNCTIONS),
# so that the code a run needs lies on few pages. Rerun after larger changes
# (names that no longer exist are ignored, new functions just go unordered):
#
#   bash scripts/hot_functions.sh [BUILD_DIR]
#
# Needs valgrind (callgrind lists every function executed).
set -euo pipefail
cd "$(dirname "$0")/.."
bifctl="${1:-build}/bifctl"
[ -x "$bifctl" ] || { echo "no $bifctl: build first" >&2; exit 2; }
command -v valgrind > /dev/null || { echo "needs valgrind" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=(
  "cycles hp115 --param alpha --at 0.2753 --from 0.1 --to 0.6 --ntst 50 --ncol 4 --cycle-ds 0.01 --cycle-ds-min 1e-5 --cycle-ds-max 0.05 --cycle-tol 1e-7 --locate-tol 1e-5 --quiet"
  "hopf hp115 --param alpha --from 0.05 --to 0.6"
)
i=0
for run in "${runs[@]}"; do
  # shellcheck disable=SC2086  # the run's words are its arguments
  valgrind --tool=callgrind --demangle=no --compress-strings=no --dump-instr=no \
    --callgrind-out-file="$work/run$i.out" "$bifctl" $run > /dev/null 2>&1
  i=$((i + 1))
done
# Every function named in the profiles, in order of first mention; not
# addresses without a symbol, nor valgrind's own names.
cat "$work"/run*.out | sed -n 's/^c\{0,1\}fn=//p' | sed "s/'[0-9]*\$//" |
  grep -v -e '^0x' -e '^(below main)' | awk '!seen[$0]++' > scripts/hot_functions.txt
echo "scripts/hot_functions.txt: $(wc -l < scripts/hot_functions.txt) functions"
