#!/usr/bin/env python3
"""Run AUTO-07p's two-parameter continuation of folds and Hopf points.

Usage:
  run_auto_twoparam.py MODEL --second NAME --range NAME=LOW:HIGH
                       --range NAME=LOW:HIGH [--start LABEL,...]
                       [--uzr NAME=V1,V2,...] [--monitor K] [--ds DS]
                       [--set "KEY = VALUE"] [--keep DIR]
  run_auto_twoparam.py --check

MODEL names a pair MODEL.f90 and c.MODEL in this directory (as for
run_auto.py, whose helpers this script uses); c.MODEL continues equilibria
in the first parameter (its ICP). The runs, chained by AUTO's restart file:
  1. the equilibrium branch of c.MODEL (IPS = 1), to the end of the range of
     the first parameter; its folds (LP) and Hopf points (HB) are labelled
     LP1, LP2, .., HB1, .. in the order of the branch (as `bifctl curve`
     names them);
  2. from each of them (or those --start names), twice, with DS > 0 and
     DS < 0 (AUTO starts with the first parameter increasing, then
     decreasing): IRS = its label, ISW = 2 and ICP = [first, second], AUTO's
     continuation of the fold curve (from an LP) or of the Hopf curve (from
     an HB, with PAR(11), the period, as a further output column), inside
     the box of the two ranges (UZSTOP on both). ILP = 0 (no turning points
     of the curve in the first parameter); ISP = 1 as in c.MODEL, so AUTO
     detects BT, CP and ZH on fold curves and BT, GH and ZH on Hopf curves.

What AUTO-07p 0.9.x detects on these curves (src/equilibrium.f90,
src/toolboxae.f90, and its manual's table of solution types):
  fold curve (ITPST = 2)   BT (-21) w^T v, v the null vector of the defining
                           system, w that of the transpose;
                           CP (-22) w^T D2f(v, v) by a central second
                           difference (step eps^(1/3) (1 + max |u|));
                           ZH (-23) the real part of the eigenvalue second
                           nearest the imaginary axis, kept only where two
                           eigenvalues change side (a pair, not the BT).
  Hopf curve (ITPST = 3)   BT (-31) kappa = omega^2 (always stops the curve);
                           GH (-32) the first Lyapunov coefficient by finite
                           differences (steps eps^(1/3), eps^(1/4));
                           ZH (-33) the real part of the eigenvalue third
                           nearest the imaginary axis. A double Hopf point
                           is also ZH: AUTO-07p has no HH type.
  Both: UZ (-24, -34) user zeros and the box (UZSTOP), EP (29, 39) the end
  after NMX steps, MX (-29, -39) no convergence.

Options:
  --second NAME      the second parameter (a name of parnames, or an index)
  --range NAME=A:B   the box of the two parameters (both needed)
  --start L1,L2      only the curves from these points of run 1 (LP1, HB1..)
  --uzr NAME=V1,...  UZ points on every curve where the parameter NAME (a
                     name or an index, e.g. 1 or 4) takes these values
  --monitor K        also print PAR(K) at every point (for instance a
                     quantity the model's PVLS computes)
  --ds DS            the initial step of the curves (default: c.MODEL's DS)
  --set "K = V"      an AUTO constant for the curve runs (after the others)
  --keep DIR         run in DIR (created) and keep AUTO's files there
  --check            exit 0 if AUTO-07p and gfortran are usable, else print
                     why and exit 77

Output, one record a line, fields separated by spaces:
  # ...                                comments
  columns FIRST SECOND U1 .. UN period gh [PAR(K) ..]
                                       the names of the numbers below
  sweep TYPE LABEL FIRST U1 .. UN PERIOD
                                       each LP and HB of run 1 (PERIOD
                                       PAR(11) at an HB, else -)
  curve NAME KIND DIRECTION POINTS END one line before the points of each
                                       curve run: NAME LP1.., KIND LP or HB,
                                       DIRECTION + or -, END the type of its
                                       last point (UZ: the box, BT, EP, MX)
  point NAME DIRECTION TYPE PT FIRST SECOND U1 .. UN PERIOD GH [PAR(K) ..]
                                       every point of the b. file in order:
                                       TYPE BT, CP, GH, ZH, UZ, EP, MX or -
                                       (regular), PT AUTO's point number,
                                       PERIOD PAR(11) on Hopf curves, GH
                                       AUTO's GH test function at that point
                                       (fort.9, 6 digits; Hopf curves, - where
                                       AUTO printed none or several), '-'
                                       for what does not apply
  time NAME DIRECTION SECONDS          wall time of each AUTO run
Exit status: 0 on success, 77 if AUTO-07p is not available, 1 on failure,
2 on bad arguments.
"""

import math
import os
import re
import shutil
import sys
import tempfile
import time

from run_auto import (HERE, UNAVAILABLE, auto_dir, availability,
                      compile_equations, fail, read_b_table, read_constants,
                      read_s_file, run_executable)

# AUTO's short names of the type codes, ATYPES(-9:14) of src/support.f90;
# a code is ITP + 10 ITPST (ITPST = 2 on fold curves, 3 on Hopf curves) and
# AUTO names it by MOD(ITP, 10) (Fortran's sign convention), except -32.
ATYPES = {-9: "MX", -8: "R4", -7: "R3", -6: "R2", -5: "R1", -4: "UZ",
          -3: "ZH", -2: "CP", -1: "BT", 0: "-", 1: "BP", 2: "LP", 3: "HB",
          5: "LP", 6: "BP", 7: "PD", 8: "TR", 9: "EP"}


def type_name(code):
    """AUTO's name of a type code (LBTYPE in src/support.f90)."""
    if code == -32:
        return "GH"
    return ATYPES.get(int(math.fmod(code, 10)), str(code))


def parameter_index(key, names):
    """The index of a parameter given by name (parnames) or number."""
    if re.match(r"^\d+$", key):
        return int(key)
    for index, name in names.items():
        if name == key:
            return index
    raise ValueError("no parameter '%s' (parnames: %s)" %
                     (key, ", ".join(names.values())))


def parameter_names(constants):
    """parnames of the constants file, {index: name}."""
    m = re.search(r"\bparnames\s*=\s*\{([^}]*)\}", constants)
    names = {}
    if m:
        for index, name in re.findall(r"(\d+)\s*:\s*'([^']*)'", m.group(1)):
            names[int(index)] = name
    return names


def read_gh_functions(path):
    """AUTO's GH test function at each point, from fort.9 (IID >= 2): {PT:
    value} where it was printed exactly once for that point (a point where
    a special point was located has several)."""
    values = {}
    if not os.path.exists(path):
        return {}
    pattern = re.compile(r"^\s*\d+\s+(\d+)\s+GH\s+Function:\s+(\S+)")
    with open(path) as f:
        for line in f:
            m = pattern.match(line)
            if m:
                values.setdefault(int(m.group(1)), []).append(float(m.group(2)))
    return {pt: v[0] for pt, v in values.items() if len(v) == 1}


def fmt(v):
    return "-" if v is None else repr(v)


def main(argv):
    if argv == ["--check"]:
        reason = availability()
        if reason:
            print(reason)
            return UNAVAILABLE
        print("AUTO-07p in %s" % auto_dir())
        return 0
    model, second, ranges, starts, uzr, monitors = None, None, {}, None, [], []
    ds, overrides, keep = None, [], None
    try:
        k = 0
        while k < len(argv):
            a = argv[k]
            if a in ("--second", "--range", "--start", "--uzr", "--monitor",
                     "--ds", "--set", "--keep"):
                if k + 1 >= len(argv):
                    raise ValueError("%s needs a value" % a)
                value = argv[k + 1]
                k += 2
                if a == "--second":
                    second = value
                elif a == "--range":
                    m = re.match(r"^([^=]+)=([^:]+):(.+)$", value)
                    if not m:
                        raise ValueError("--range %s: expected NAME=LOW:HIGH" % value)
                    ranges[m.group(1)] = (float(m.group(2)), float(m.group(3)))
                elif a == "--start":
                    starts = [s for s in value.split(",") if s]
                elif a == "--uzr":
                    name, _, values = value.partition("=")
                    uzr.append((name, [float(v) for v in values.split(",") if v]))
                elif a == "--monitor":
                    monitors.append(int(value))
                elif a == "--ds":
                    ds = float(value)
                elif a == "--set":
                    overrides.append(value)
                else:
                    keep = value
            elif a.startswith("-") or model is not None:
                raise ValueError("unexpected argument '%s'" % a)
            else:
                model = a
                k += 1
        if model is None or second is None:
            raise ValueError("MODEL and --second are needed")
    except ValueError as e:
        sys.stderr.write("run_auto_twoparam.py: %s\n%s" % (e, __doc__))
        return 2

    reason = availability()
    if reason:
        print("# AUTO-07p unavailable: " + reason)
        return UNAVAILABLE
    constants = read_constants(model)
    names = parameter_names(constants)
    first_key = re.search(r"\bICP\s*=\s*\[\s*'?([^,'\]\s]+)", constants).group(1)
    try:
        first = parameter_index(first_key, names)
        second_index = parameter_index(second, names)
        box = {}
        for key, bounds in ranges.items():
            box[parameter_index(key, names)] = bounds
        if set(box) != {first, second_index} or first == second_index:
            raise ValueError("--range is needed for both parameters, %s and %s"
                             % (names.get(first, first), second))
        uzr_indices = [(parameter_index(name, names), values)
                       for name, values in uzr]
    except ValueError as e:
        sys.stderr.write("run_auto_twoparam.py: %s\n" % e)
        return 2
    ndim = int(re.search(r"\bNDIM\s*=\s*(\d+)", constants).group(1))
    if ds is None:
        ds = abs(float(re.search(r"\bDS\s*=\s*([-+0-9.eE]+)", constants).group(1)))

    work = keep or tempfile.mkdtemp(prefix="bifctl_auto07p_twoparam_")
    os.makedirs(work, exist_ok=True)
    try:
        shutil.copy(os.path.join(HERE, model + ".f90"), work)
        log = os.path.join(work, "auto.log")
        executable = compile_equations(work, model + ".f90", log)

        def run(extra):
            # Later keys override earlier ones in AUTO's constants files.
            with open(os.path.join(work, "fort.2"), "w") as f:
                f.write(constants.rstrip("\n") + "\n" + "\n".join(extra) + "\n")
            start = time.perf_counter()
            run_executable(work, executable, log)
            return time.perf_counter() - start

        print("# AUTO-07p (%s), model %s, curves in (%s, %s), work directory %s"
              % (auto_dir(), model, names.get(first, first),
                 names.get(second_index, second_index), work))
        # Run 1: the equilibrium branch over the range of the first parameter.
        run(["UZSTOP = {%d: %.17g}" % (first, box[first][1]), "UZR = {}"])
        _, sweep_rows = read_b_table(os.path.join(work, "fort.7"))
        sweep_params = read_s_file(os.path.join(work, "fort.8"))
        shutil.copy(os.path.join(work, "fort.8"), os.path.join(work, "fort.3"))
        state_names = ["U(%d)" % (i + 1) for i in range(ndim)]
        m = re.search(r"\bunames\s*=\s*\{([^}]*)\}", constants)
        if m:
            for index, name in re.findall(r"(\d+)\s*:\s*'([^']*)'", m.group(1)):
                state_names[int(index) - 1] = name
        print("columns %s %s %s period gh%s" % (
            names.get(first, "PAR(%d)" % first),
            names.get(second_index, "PAR(%d)" % second_index),
            " ".join(state_names),
            "".join(" PAR(%d)" % k for k in monitors)))
        labelled = []
        counts = {"LP": 0, "HB": 0}
        for row in sweep_rows:
            name = type_name(row["type"])
            if name not in counts:
                continue
            counts[name] += 1
            label = "%s%d" % (name, counts[name])
            period = sweep_params[row["label"]][10] if name == "HB" else None
            values = row["values"]
            print("sweep %s %s %r %s %s" % (
                name, label, values[0],
                " ".join(repr(u) for u in values[2:2 + ndim]), fmt(period)))
            labelled.append((label, name, row["label"]))

        box_stop = "UZSTOP = {%d: [%.17g, %.17g], %d: [%.17g, %.17g]}" % (
            first, box[first][0], box[first][1], second_index,
            box[second_index][0], box[second_index][1])
        uzr_text = "UZR = {%s}" % ", ".join(
            "%d: [%s]" % (index, ", ".join("%.17g" % v for v in values))
            for index, values in uzr_indices)
        for label, kind, auto_label in labelled:
            if starts is not None and label not in starts:
                continue
            icp = [first, second_index] + ([11] if kind == "HB" else []) + monitors
            for direction, sign in (("+", 1), ("-", -1)):
                # ITMX = 30: AUTO's CP and GH test functions are finite
                # differences, rough at 1e-6 (CP) and 3e-5 (GH) about their
                # zeros; locating them to EPSS = 1e-11 can take more than 15
                # iterations (with 15, AUTO dropped the cusp of ab in (p1,
                # p2) on one of the two runs through it as a "possible
                # special point").
                seconds = run([
                    "IRS = %d, ISW = 2, ILP = 0, NMX = 5000, ITMX = 30" % auto_label,
                    "ICP = [%s]" % ", ".join(str(i) for i in icp),
                    "DS = %.17g" % (sign * ds), box_stop, uzr_text] + overrides)
                columns, rows = read_b_table(os.path.join(work, "fort.7"))
                gh = read_gh_functions(os.path.join(work, "fort.9"))
                # p1, L2-NORM, U1 .. UN, then ICP(2..) in order.
                extra = {icp[j]: 2 + ndim + j - 1 for j in range(1, len(icp))}
                end = type_name(rows[-1]["type"]) if rows else "-"
                print("curve %s %s %s %d %s" % (label, kind, direction,
                                                len(rows), end))
                for row in rows:
                    v = row["values"]
                    period = v[extra[11]] if kind == "HB" else None
                    print("point %s %s %s %d %r %r %s %s %s%s" % (
                        label, direction, type_name(row["type"]), row["pt"],
                        v[0], v[extra[second_index]],
                        " ".join(repr(u) for u in v[2:2 + ndim]), fmt(period),
                        fmt(gh.get(row["pt"])) if kind == "HB" else "-",
                        "".join(" %r" % v[extra[k]] for k in monitors)))
                print("time %s %s %.6f" % (label, direction, seconds))
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
