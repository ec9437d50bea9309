#!/usr/bin/env bash
# Times bifctl and AUTO-07p on the same curves of cycle bifurcations in two
# parameters, in one run on the same machine:
#   - HP115's curve of folds of cycles (LPC) in (alpha, n3), from the fold of
#     the wing-rock orbits at n3 = -1 (alpha = 0.2687): one way to the
#     generalised Hopf point (n3 = -1.3486), where both tools stop, the other
#     way STEPS steps;
#   - the Roessler orbits' curve of period doublings (PD) in (a, c), from the
#     period doubling at c = 4, STEPS steps each way.
# NTST = 50, NCOL = 4, the same tolerances (Newton 1e-7, AUTO's EPSL = EPSU
# = 1e-7) and steps (DS = 0.005, DSMAX = 0.02), Floquet multipliers and the
# codimension-two tests at every point (bifctl also computes the LPC or PD
# normal form at every point; AUTO does not). Both single-threaded.
#
# A curve cannot be timed alone as a process: each tool's time for the
# curves is its whole run minus the same run without them (bifctl: the same
# command without --curve; AUTO: the driver's own times of the curve runs 4
# to 6), and the comparison is per point of the curves, since the two tools
# measure the arclength differently and take different numbers of points.
# Peak memory: the maximum resident set of the whole run (GNU time; for
# AUTO, its largest process, the Python driver or the AUTO executable).
#
#   bash bench/compare_auto_cycle_curves.sh [BUILD_DIR] [REPEAT] [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
repeat="${2:-5}"
steps="${3:-200}"
bifctl="$build/bifctl"
driver="tests/auto07p/run_auto_cycles.py"
python=/usr/bin/python3
[ -x "$python" ] || python=python3
if ! "$python" "$driver" --check > /dev/null; then
  echo "AUTO-07p unavailable: $("$python" "$driver" --check)" >&2
  exit 77
fi
[ -x "$bifctl" ] || { echo "no $bifctl: build first" >&2; exit 2; }

tolerances="EPSL = 1e-7, EPSU = 1e-7, EPSS = 1e-5, DSMIN = 1e-5, DSMAX = 0.02"
fastest() { sort -g | head -1; }

# AUTO: the sum of the curve runs' times (4: start data, 5 and 6: both
# ways), their points and the peak memory of one driver run.
auto_run() {  # $@: driver arguments
  "$python" "$driver" "$@" --curve-nmx "$steps" --set "$tolerances"
}
auto_curve() {
  auto_run "$@" | awk '$1 == "time" && $2 >= 4 {t += $3} END {printf "%.6f\n", t}'
}
auto_points() {
  auto_run "$@" | awk '$1 == "points" {n += $3} END {print n}'
}
# Peak memory in MB, "n/a" without GNU time (Debian package time).
auto_memory() {
  [ -x /usr/bin/time ] || { echo n/a; return; }
  /usr/bin/time -f "%M" "$python" "$driver" "$@" --curve-nmx "$steps" --set "$tolerances" \
    2>&1 >/dev/null | tail -1 | awk '{printf "%.1f\n", $1 / 1024}'
}

# bifctl: the whole run with and without the curves.
bifctl_time() {  # $@: arguments
  "$python" bench/fastest_run.py 1 "$bifctl" "$@" --quiet
}
bifctl_points() {  # the points of the curves
  "$bifctl" "$@" | sed -n 's/^[A-Z]* curve from .*; \([0-9]*\) points$/\1/p' |
    awk '{n += $1} END {print n}'
}
bifctl_memory() {
  [ -x /usr/bin/time ] || { echo n/a; return; }
  /usr/bin/time -f "%M" "$bifctl" "$@" --quiet 2>&1 >/dev/null | tail -1 |
    awk '{printf "%.1f\n", $1 / 1024}'
}

common=(--ntst 50 --ncol 4 --cycle-tol 1e-7 --curve-ds 0.005 --curve-ds-max 0.02
        --curve-steps "$steps")
hp115=(cycles hp115 --set n3=-1.0 --param alpha --at 0.2753 --from 0.1 --to 0.6)
hp115_curve=(--curve n3=-1.5:5)
rossler=(cycles models/rossler.toml --param a --from 0.1 --to 0.4)
rossler_curve=(--curve c=0.5:40)

measure() {  # $1: title; $2, $3, $4: names of the arrays of AUTO's arguments,
             # bifctl's run and bifctl's curve options
  local title="$1"
  local -n auto_args="$2" run="$3" curve="$4"
  local runs_auto=() runs_with=() runs_without=()
  for _ in $(seq "$repeat"); do
    runs_auto+=("$(auto_curve "${auto_args[@]}")")
    runs_with+=("$(bifctl_time "${run[@]}" "${common[@]}" "${curve[@]}")")
    runs_without+=("$(bifctl_time "${run[@]}" "${common[@]}")")
  done
  local t_auto t_with t_without t_bifctl n_auto n_bifctl m_auto m_bifctl
  t_auto=$(printf '%s\n' "${runs_auto[@]}" | fastest)
  t_with=$(printf '%s\n' "${runs_with[@]}" | fastest)
  t_without=$(printf '%s\n' "${runs_without[@]}" | fastest)
  t_bifctl=$(echo "$t_with - $t_without" | bc -l)
  n_auto=$(auto_points "${auto_args[@]}")
  n_bifctl=$(bifctl_points "${run[@]}" "${common[@]}" "${curve[@]}")
  m_auto=$(auto_memory "${auto_args[@]}")
  m_bifctl=$(bifctl_memory "${run[@]}" "${common[@]}" "${curve[@]}")
  printf '%s (fastest of %d runs)\n' "$title" "$repeat"
  printf '  AUTO-07p   %8.1f ms  %4d points  %6.2f ms/point  peak %6s MB\n' \
    "$(echo "$t_auto * 1000" | bc -l)" "$n_auto" "$(echo "$t_auto * 1000 / $n_auto" | bc -l)" "$m_auto"
  printf '  bifctl     %8.1f ms  %4d points  %6.2f ms/point  peak %6s MB\n' \
    "$(echo "$t_bifctl * 1000" | bc -l)" "$n_bifctl" "$(echo "$t_bifctl * 1000 / $n_bifctl" | bc -l)" "$m_bifctl"
  printf '  ratio AUTO / bifctl per point  %.2f\n' \
    "$(echo "($t_auto / $n_auto) / ($t_bifctl / $n_bifctl)" | bc -l)"
}

hp115_auto=(hp115 --set "PAR = {2: -1.0}" --curve 2 LP -)
rossler_auto=(rossler --curve 3 PD -)
measure "HP115 folds of cycles in (alpha, n3), NTST = 50, NCOL = 4, $steps steps" \
  hp115_auto hp115 hp115_curve
measure "Roessler period doublings in (a, c), NTST = 50, NCOL = 4, $steps steps each way" \
  rossler_auto rossler rossler_curve
