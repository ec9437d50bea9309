#!/usr/bin/env python3
"""Run AUTO-07p's periodic-orbit continuation on a cross-check model.

Usage:
  run_auto_cycles.py MODEL [--uzr V1,V2,...] [--pd-switch] [--ntst N]
                     [--curve PAR2 TYPE V1,V2,...] [--curve-nmx N]
                     [--set "KEY = VALUE"] [--keep DIR]
  run_auto_cycles.py --check

The same approach as run_auto.py (compile MODEL.f90 with gfortran against
AUTO-07p's library objects, write the constants as fort.2, run the
executable in a temporary directory, read fort.7 and fort.8), with two or
three runs chained by restart files:
  1. IPS = 1: the equilibrium branch from STPNT, to its Hopf point (HB);
  2. IPS = 2: the periodic orbits from that HB (IRS = its label), with UZ
     points at the --uzr values;
  3. with --pd-switch, IPS = 2, ISW = -1 from the first period doubling of
     run 2 (the doubled branch, with twice the NTST);
  4-6. with --curve PAR2 TYPE V1,V2,..., IPS = 2, ISW = 2 from the first
     TYPE (LP or PD) point of run 2: the curve of that cycle bifurcation in
     (PAR(1), PAR(PAR2)) (see run_curve), with UZ points where PAR(PAR2)
     takes the values, within their range ("-": none).
--set adds AUTO constants to every run (after the defaults below, so they
override them). MODEL is hp115 (the equations of run_auto.py's hp115.f90), hopf_quintic,
rossler or ab; the constants of each run are in MODELS below.

Output, one record a line, fields separated by spaces:
  # ...                               comments
  special RUN TYPE PAR PERIOD         each labelled point of the runs in
                                      order: TYPE is AUTO's name (HB, LP,
                                      BP, PD, TR, UZ, EP, MX), PERIOD
                                      PAR(11)
  orbit RUN TYPE PAR PERIOD NTST NCOL NTPL
  node T U1 .. UN                     each UZ solution of runs 2 and 3 with
                                      its NTPL = NTST NCOL + 1 mesh nodes
                                      (T in [0, 1], scaled time)
  curve RUN TYPE PAR1 PAR2 PERIOD     each labelled point of runs 5 and 6
  points RUN N                        the steps of runs 5 and 6
  time RUN SECONDS                    wall time of each AUTO run
Exit status: 0 on success, 77 if AUTO-07p is not available, 1 on failure.
"""

import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

# The AUTO installation, compiler and number parsing are those of the
# equilibrium driver.
from run_auto import auto_dir, availability, fail, make_variables, parse_float

HERE = os.path.dirname(os.path.abspath(__file__))
UNAVAILABLE = 77
OVERRIDES = []  # --set "KEY = VALUE": constants for every run
CURVE_NMX = [150]  # --curve-nmx N: the steps of each way of a curve

# AUTO's type codes for periodic solutions (b. and s. files).
TYPE_NAMES = {1: "BP", 2: "LP", 3: "HB", 4: "UZ", -4: "UZ", 5: "LP", 6: "BP",
              7: "PD", 8: "TR", 9: "EP", -9: "MX"}

COMMON = ("NCOL = 4, IAD = 3, IPLT = 0, NBC = 0, NINT = 0, NPR = 100000, "
          "MXBF = 10, IID = 2, ITMX = 15, ITNW = 7, NWTN = 3, JAC = 1, "
          "EPSL = 1e-10, EPSU = 1e-10, EPSS = 1e-8, DSMIN = 1e-6, IADS = 1")

MODELS = {
    "hp115": {
        "equations": "hp115.f90", "ndim": 4, "ntst": 50,
        "equilibria": "ICP = [1], DS = 0.01, DSMAX = 0.05, NMX = 200, "
                      "UZSTOP = {1: 0.6}",
        "cycles": "ICP = [1, 11], DS = 0.01, DSMAX = 0.05, NMX = 500, "
                  "UZSTOP = {1: 0.1}",
    },
    "hopf_quintic": {
        "equations": "hopf_quintic.f90", "ndim": 2, "ntst": 30,
        "equilibria": "ICP = [1], DS = -0.01, DSMAX = 0.05, NMX = 200, "
                      "UZSTOP = {1: -0.2}",
        "cycles": "ICP = [1, 11], DS = 0.01, DSMAX = 0.1, NMX = 500, "
                  "UZSTOP = {1: 0.6}, RL0 = -0.6",
    },
    # ab (run_auto.py's) near its generalised Hopf point in (p1, p2), p2 set
    # with --set "PAR = {2: VALUE}": the subcritical orbits of its first
    # Hopf point turn back at a fold of cycles (LP) a few 1e-6 below it in
    # p1, which tests the second Lyapunov coefficient
    # (tests/auto07p_twoparam_test.cpp).
    "ab": {
        "equations": "ab.f90", "ndim": 2, "ntst": 50,
        "equilibria": "ICP = [1], DS = 0.01, DSMAX = 0.05, NMX = 200, "
                      "UZSTOP = {1: 0.25}",
        "cycles": "ICP = [1, 11], DS = 0.0001, DSMAX = 0.005, NMX = 100, "
                  "UZSTOP = {1: 0.19}",
    },
    "rossler": {
        "equations": "rossler.f90", "ndim": 3, "ntst": 50,
        "equilibria": "ICP = [1], DS = -0.001, DSMAX = 0.01, NMX = 200, "
                      "UZSTOP = {1: 0.1}",
        "cycles": "ICP = [1, 11], DS = 0.01, DSMAX = 0.1, NMX = 500, "
                  "UZSTOP = {1: 0.4}",
    },
}


def read_s_file(path):
    """Every labelled solution: header fields, orbit nodes, PAR."""
    solutions = []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        header = lines[i].split()
        i += 1
        if len(header) < 12:
            continue
        h = [int(v) for v in header]
        itp, label, ntpl, nar, nrowpr, ntst, ncol, npar = (
            h[2], h[3], h[6], h[7], h[8], h[9], h[10], h[11])
        numbers = []
        for line in lines[i:i + nrowpr]:
            numbers.extend(parse_float(v) for v in line.split())
        i += nrowpr
        nodes = [numbers[k * nar:(k + 1) * nar] for k in range(ntpl)]
        solutions.append({"type": itp, "label": label, "ntst": ntst,
                          "ncol": ncol, "nodes": nodes,
                          "par": numbers[-npar:]})
    return solutions


def run_once(work, executable, constants, name):
    # Later keys override earlier ones: --set comes last.
    with open(os.path.join(work, "fort.2"), "w") as f:
        f.write(constants + "\n" + "\n".join(OVERRIDES) + "\n")
    log = os.path.join(work, "auto_%s.log" % name)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    start = time.perf_counter()
    with open(log, "w") as out:
        status = subprocess.call([executable], cwd=work, stdout=out,
                                 stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, env=env)
    seconds = time.perf_counter() - start
    if status != 0:
        fail("AUTO run %s failed (exit %d)" % (name, status), log)
    return read_s_file(os.path.join(work, "fort.8")), seconds


def main(argv):
    if "--check" in argv:
        reason = availability()
        if reason:
            print(reason)
            return UNAVAILABLE
        return 0
    if not argv or argv[0] not in MODELS:
        fail("usage: run_auto_cycles.py MODEL [--uzr V,..] [--pd-switch] "
             "[--ntst N] [--keep DIR]; MODEL one of %s" % ", ".join(MODELS))
    model = MODELS[argv[0]]
    uzr, keep, pd_switch, ntst = [], None, False, model["ntst"]
    curve = None
    k = 1
    while k < len(argv):
        if argv[k] == "--uzr":
            uzr = [float(v) for v in argv[k + 1].split(",") if v]
            k += 2
        elif argv[k] == "--keep":
            keep = argv[k + 1]
            k += 2
        elif argv[k] == "--ntst":
            ntst = int(argv[k + 1])
            k += 2
        elif argv[k] == "--set":
            OVERRIDES.append(argv[k + 1])
            k += 2
        elif argv[k] == "--curve":
            curve = (int(argv[k + 1]), argv[k + 2],
                     [float(v) for v in argv[k + 3].split(",") if v and v != "-"])
            k += 4
        elif argv[k] == "--curve-nmx":
            CURVE_NMX[0] = int(argv[k + 1])
            k += 2
        elif argv[k] == "--pd-switch":
            pd_switch = True
            k += 1
        else:
            fail("unknown option %s" % argv[k])
    reason = availability()
    if reason:
        print("# AUTO-07p unavailable: " + reason)
        return UNAVAILABLE
    directory = auto_dir()
    work = keep or tempfile.mkdtemp(prefix="bifctl_auto07p_cycles_")
    os.makedirs(work, exist_ok=True)
    try:
        equations = os.path.join(HERE, model["equations"])
        shutil.copy(equations, work)
        variables = make_variables(directory)
        objects = sorted(glob.glob(os.path.join(directory, "lib", "*.o")))
        executable = os.path.join(work, "model.exe")
        log = os.path.join(work, "compile.log")
        with open(log, "w") as out:
            status = subprocess.call(
                [variables["FC"]] + variables["FFLAGS"].split() +
                [os.path.basename(equations), "-o", executable] + objects,
                cwd=work, stdout=out, stderr=subprocess.STDOUT)
        if status != 0:
            fail("compiling %s failed" % equations, log)
        base = "NDIM = %d, ILP = 1, ISW = 1, %s" % (model["ndim"], COMMON)
        print("# AUTO-07p in %s, work directory %s" % (directory, work))
        # Run 1: equilibria to the Hopf point.
        solutions, seconds = run_once(
            work, executable, "%s, IPS = 1, IRS = 0, ISP = 1, NTST = %d, %s"
            % (base, ntst, model["equilibria"]), "1")
        print("time 1 %.6f" % seconds)
        hopf = [s for s in solutions if s["type"] == 3]
        if not hopf:
            fail("no Hopf point on the equilibrium branch")
        print("special 1 HB %.17g %.17g" % (hopf[0]["par"][0], hopf[0]["par"][10]))
        shutil.copy(os.path.join(work, "fort.8"), os.path.join(work, "fort.3"))
        uz = ""
        if uzr:
            uz = ", UZR = {1: [%s]}" % ", ".join("%.17g" % v for v in uzr)
        runs = [("2", "%s, IPS = 2, IRS = %d, ISP = 2, NTST = %d, %s%s"
                 % (base, hopf[0]["label"], ntst, model["cycles"], uz))]
        for name, constants in runs:
            solutions, seconds = run_once(work, executable, constants, name)
            print("time %s %.6f" % (name, seconds))
            report(name, solutions)
            if pd_switch and name == "2":
                pd = [s for s in solutions if s["type"] == 7]
                if not pd:
                    fail("no period doubling to switch at")
                shutil.copy(os.path.join(work, "fort.8"),
                            os.path.join(work, "fort.3"))
                constants = ("%s, IPS = 2, IRS = %d, ISP = 2, NTST = %d, %s%s"
                             % (base, pd[0]["label"], 2 * ntst,
                                model["cycles"], uz)).replace(
                                    "ISW = 1", "ISW = -1")
                runs.append(("3", constants))
            if curve and name == "2":
                run_curve(work, executable, base, ntst, solutions, curve)
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)
    return 0


def run_curve(work, executable, base, ntst, solutions, curve):
    """Runs 4 to 6: the curve of the first LP or PD point of run 2.

    AUTO-07p 0.9.2 continues such a curve in two runs: ISW = 2 from the
    point generates the extended system's starting data (five steps at
    fixed parameters, ending in an EP label), and a second run from that EP
    label continues it; here twice, DS = +- (both ways), 150 steps each
    (--curve-nmx).
    """
    second, kind, values = curve
    code = {"LP": 5, "PD": 7}[kind]
    start = [s for s in solutions if s["type"] == code]
    if not start:
        fail("no %s point on the orbit branch to continue" % kind)
    shutil.copy(os.path.join(work, "fort.8"), os.path.join(work, "fort.3"))
    common = ("%s, IPS = 2, ISP = 2, NTST = %d, ICP = [1, %d, 11], DSMAX = 0.02"
              % (base.replace("ISW = 1", "ISW = 2"), ntst, second))
    generated, seconds = run_once(
        work, executable, "%s, IRS = %d, DS = 0.005" % (common, start[0]["label"]), "4")
    print("time 4 %.6f" % seconds)
    # Types on a curve of special points are 10 ITPST + ITP (59: an end
    # point of a curve of folds).
    ends = [s for s in generated if abs(s["type"]) % 10 == 9]
    if not ends:
        fail("AUTO generated no starting data for the %s curve" % kind)
    restart = os.path.join(work, "fort.3.curve")
    shutil.copy(os.path.join(work, "fort.8"), restart)
    uz = "UZR = {%d: [%s]}" % (second, ", ".join("%.17g" % v for v in values))
    for name, ds in (("5", 0.005), ("6", -0.005)):
        shutil.copy(restart, os.path.join(work, "fort.3"))
        points, seconds = run_once(
            work, executable, "%s, IRS = %d, DS = %g, NMX = %d, %s"
            % (common, ends[-1]["label"], ds, CURVE_NMX[0], uz), name)
        print("time %s %.6f" % (name, seconds))
        print("points %s %d" % (name, count_points(os.path.join(work, "fort.7"))))
        for c in points:
            t = c["type"]
            t = t % 10 if t > 0 else -((-t) % 10)
            print("curve %s %s %.17g %.17g %.17g" % (
                name, TYPE_NAMES.get(t, str(c["type"])), c["par"][0],
                c["par"][second - 1], c["par"][10]))


def count_points(path):
    """The continuation steps a run wrote into its fort.7 (rows with a
    nonzero branch and point number; the b. file of that run only)."""
    n = 0
    with open(path) as f:
        for line in f:
            fields = line.split()
            if len(fields) > 2 and fields[0].lstrip("-").isdigit() and \
                    int(fields[0]) != 0 and fields[1].lstrip("-").isdigit() and \
                    int(fields[1]) != 0:
                n += 1
    return n


def report(run, solutions):
    for s in solutions:
        name = TYPE_NAMES.get(s["type"], str(s["type"]))
        print("special %s %s %.17g %.17g" % (run, name, s["par"][0], s["par"][10]))
    for s in solutions:
        if TYPE_NAMES.get(s["type"]) != "UZ":
            continue
        print("orbit %s UZ %.17g %.17g %d %d %d" % (
            run, s["par"][0], s["par"][10], s["ntst"], s["ncol"], len(s["nodes"])))
        for node in s["nodes"]:
            print("node " + " ".join("%.17g" % v for v in node))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
