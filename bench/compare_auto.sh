#!/usr/bin/env bash
# Times bifctl and AUTO-07p on the same periodic-orbit continuation, in one
# run on the same machine: the HP115 wing-rock branch from its Hopf point
# (alpha = 0.2753) down to alpha = 0.10, NTST = 50, NCOL = 4, the same
# tolerances (Newton: relative change 1e-7, AUTO's EPSU = EPSL = 1e-7;
# special points to 1e-5 of the step, AUTO's EPSS = 1e-5), the same steps
# (DS = 0.01, DSMIN = 1e-5, DSMAX = 0.05), mesh adaptation every 3 steps,
# Floquet multipliers and bifurcation detection at every point. Both run as
# single-threaded processes (OMP_NUM_THREADS=1 for AUTO), timed the same way
# (wall time of the whole process from Python's perf_counter around
# subprocess.call, bench/fastest_run.py); each is run REPEAT times, the
# three alternating, and the fastest run of each counts.
#
#   bash bench/compare_auto.sh [BUILD_DIR] [REPEAT]
#
# AUTO runs with its analytic Jacobian (JAC = 1, tests/auto07p/hp115.f90)
# and, for comparison, with finite differences (JAC = 0, its default).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
repeat="${2:-10}"
bifctl="$build/bifctl"
driver="tests/auto07p/run_auto_cycles.py"
python=/usr/bin/python3
[ -x "$python" ] || python=python3
if ! "$python" "$driver" --check > /dev/null; then
  echo "AUTO-07p unavailable: $("$python" "$driver" --check)" >&2
  exit 77
fi
[ -x "$bifctl" ] || { echo "no $bifctl: build first" >&2; exit 2; }

tolerances='EPSL = 1e-7, EPSU = 1e-7, EPSS = 1e-5, ITMX = 8, ITNW = 5, DSMIN = 1e-5'
fastest() { sort -g | head -1; }

auto_time() {  # $1: JAC; one run
  "$python" "$driver" hp115 --set "$tolerances, JAC = $1" | awk '$1 == "time" && $2 == "2" {print $3}'
}

bifctl_time() {  # one run
  "$python" bench/fastest_run.py 1 "$bifctl" cycles hp115 --param alpha --at 0.2753 \
    --from 0.1 --to 0.6 --ntst 50 --ncol 4 --cycle-ds 0.01 --cycle-ds-min 1e-5 \
    --cycle-ds-max 0.05 --cycle-tol 1e-7 --locate-tol 1e-5 --quiet
}

auto_steps=$("$python" "$driver" hp115 --set "$tolerances, JAC = 1" --keep /tmp/bifctl_compare_auto > /dev/null;
             awk '($1 == 2 || $1 == -2) && $2 != 0' /tmp/bifctl_compare_auto/fort.7 | wc -l;
             rm -rf /tmp/bifctl_compare_auto)
bifctl_steps=$("$bifctl" cycles hp115 --param alpha --at 0.2753 --from 0.1 --to 0.6 --ntst 50 \
  --cycle-ds 0.01 --cycle-ds-min 1e-5 --cycle-ds-max 0.05 --cycle-tol 1e-7 --locate-tol 1e-5 |
  sed -n 's/.*: \([0-9]*\) points;.*/\1/p')
# The runs of the three alternate, so that a change of the machine's speed
# during the measurement (common on a shared virtual machine) affects all
# three alike.
runs_auto1=() runs_auto0=() runs_bifctl=()
for _ in $(seq "$repeat"); do
  runs_auto1+=("$(auto_time 1)")
  runs_auto0+=("$(auto_time 0)")
  runs_bifctl+=("$(bifctl_time)")
done
t_auto1=$(printf '%s\n' "${runs_auto1[@]}" | fastest)
t_auto0=$(printf '%s\n' "${runs_auto0[@]}" | fastest)
t_bifctl=$(printf '%s\n' "${runs_bifctl[@]}" | fastest)
printf 'HP115 wing rock, Hopf point -> alpha = 0.10, NTST = 50, NCOL = 4 (fastest of %d runs)\n' "$repeat"
printf '  AUTO-07p, analytic Jacobian (JAC = 1)  %8.1f ms  (%s points)\n' "$(echo "$t_auto1 * 1000" | bc -l)" "$auto_steps"
printf '  AUTO-07p, finite differences (JAC = 0) %8.1f ms\n' "$(echo "$t_auto0 * 1000" | bc -l)"
printf '  bifctl cycles (whole process)          %8.1f ms  (%s points)\n' "$(echo "$t_bifctl * 1000" | bc -l)" "$bifctl_steps"
printf '  ratio AUTO (JAC = 1) / bifctl           %8.2f\n' "$(echo "$t_auto1 / $t_bifctl" | bc -l)"
printf '  ratio AUTO (JAC = 0) / bifctl           %8.2f\n' "$(echo "$t_auto0 / $t_bifctl" | bc -l)"
