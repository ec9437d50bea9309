#!/usr/bin/env python3
"""Run AUTO-07p on one of the cross-check models and print what it found.

Usage:
  run_auto.py MODEL [--uzr V1,V2,...] [--stop VALUE] [--jac 0|1] [--keep DIR]
  run_auto.py --check

MODEL is the name of a pair MODEL.f90 (equations) and c.MODEL (constants)
in this directory (ab, hp115). The script compiles MODEL.f90 with gfortran
against AUTO-07p's library objects, runs the executable in a temporary
directory with c.MODEL as fort.2 (what AUTO's `@r MODEL` and the Python
`run(e='MODEL', c='MODEL')` do) and reads the bifurcation diagram (fort.7,
the b. file) and the labelled solutions (fort.8, the s. file).

Options:
  --uzr V1,...  also output (UZ) points where the continuation parameter
                takes these values (AUTO's UZR); they are located to EPSS
  --stop VALUE  end the continuation at this parameter value instead of the
                UZSTOP of c.MODEL
  --jac 0|1     override JAC of c.MODEL (0: finite-difference Jacobian)
  --keep DIR    run in DIR (created) and keep AUTO's files there
  --check       exit 0 if AUTO-07p and gfortran are usable, else print why
                and exit 77

Output, one record a line, fields separated by spaces:
  # ...                          comments (AUTO directory, constants)
  columns type pt stable PAR U1 .. UN period
                                 names: PAR the continuation parameter,
                                 U1 .. UN the states (c.MODEL's unames)
  TYPE PT STABLE PAR U1 .. UN PERIOD
                                 one line per point of the b. file, in the
                                 order of the branch: TYPE is AUTO's type
                                 name (EP, LP, BP, HB, UZ, MX) or - for a
                                 regular point, PT AUTO's point number,
                                 STABLE 1 or 0 (AUTO's sign of PT), PERIOD
                                 2 pi/omega at an HB (PAR(11) of the s.
                                 file), else -
Exit status: 0 on success, 77 if AUTO-07p is not available, 1 on failure.
"""

import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
UNAVAILABLE = 77

# AUTO's type codes in the b. and s. files (the sign of UZ is AUTO's
# distinction between UZR and UZSTOP points).
TYPE_NAMES = {0: "-", 1: "BP", 2: "LP", 3: "HB", 4: "UZ", -4: "UZ", 9: "EP",
              -9: "MX"}


def auto_dir():
    return os.environ.get("AUTO_DIR") or "/usr/lib/auto-07p"


def make_variables(directory):
    """FC and FFLAGS as AUTO's own cmds.make sets them (fallback: gfortran)."""
    variables = {"FC": "gfortran", "FFLAGS": "-O2 -fopenmp"}
    path = os.path.join(directory, "cmds", "cmds.make")
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                m = re.match(r"^(FC|FFLAGS)\s*=\s*(.*)$", line.strip())
                if m:
                    variables[m.group(1)] = m.group(2)
    return variables


def availability():
    """None if AUTO-07p can be used, else the reason it cannot."""
    directory = auto_dir()
    objects = glob.glob(os.path.join(directory, "lib", "*.o"))
    if not any(os.path.basename(o) == "main.o" for o in objects):
        return ("AUTO-07p is not installed (no %s/lib/main.o; on Debian: "
                "apt-get install auto-07p)" % directory)
    fc = make_variables(directory)["FC"].split()[0]
    if shutil.which(fc) is None:
        return ("the Fortran compiler '%s' that AUTO-07p needs is not "
                "installed (on Debian: apt-get install gfortran)" % fc)
    return None


def fail(message, log=None):
    sys.stderr.write("%s: %s\n" % (os.path.basename(sys.argv[0]), message))
    if log and os.path.exists(log):
        with open(log) as f:
            sys.stderr.write(f.read()[-4000:])
    sys.exit(1)


def compile_equations(work, equations, log):
    """Compiles the equations file `equations` (in the directory `work`)
    against AUTO-07p's library objects, as AUTO's own `@r` does; returns the
    path of the executable. The compiler's output goes to `log`."""
    directory = auto_dir()
    variables = make_variables(directory)
    objects = sorted(glob.glob(os.path.join(directory, "lib", "*.o")))
    executable = os.path.join(work, os.path.splitext(equations)[0] + ".exe")
    command = (variables["FC"].split() + variables["FFLAGS"].split() +
               [equations, "-o", executable] + objects)
    with open(log, "a") as out:
        if subprocess.call(command, cwd=work, stdout=out,
                           stderr=subprocess.STDOUT, timeout=120) != 0:
            fail("compiling %s failed" % equations, log)
    return executable


def run_executable(work, executable, log):
    """Runs AUTO (the compiled executable) in `work` on the constants in
    its fort.2 (and the restart file fort.3, if any); AUTO writes fort.7,
    fort.8 and fort.9 there. Its terminal output goes to `log`."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with open(log, "a") as out:
        if subprocess.call([executable], cwd=work, stdout=out,
                           stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                           env=env, timeout=120) != 0:
            fail("AUTO-07p failed (%s)" % os.path.basename(executable), log)


def read_constants(model):
    path = os.path.join(HERE, "c." + model)
    if not os.path.exists(path):
        fail("no constants file %s" % path)
    with open(path) as f:
        return f.read()


def continuation_key(constants):
    """The continuation parameter as written in ICP (a number or a name)."""
    m = re.search(r"\bICP\s*=\s*\[\s*([^,\]\s]+)", constants)
    if not m:
        fail("c. file has no ICP")
    return m.group(1)


def parse_float(text):
    # Fortran may drop the E of a three-digit exponent (1.0-100).
    text = text.strip()
    if re.match(r"^[-+]?[0-9.]+[-+][0-9]+$", text):
        text = re.sub(r"([0-9.])([-+][0-9]+)$", r"\1E\2", text)
    return float(text)


def read_b_table(path):
    """The columns and rows of a b. file (fort.7).

    The header line `0 PT TY LAB NAME ...` names the columns after LAB:
    PAR(ICP(1)), L2-NORM, the states, then the other parameters of ICP.
    Each row: BR, PT (negative where stable), TY (the type code), LAB, and
    the values of the columns."""
    columns = None
    rows = []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if len(fields) < 4:
                continue
            if fields[0] == "0":
                if len(fields) > 4 and fields[1] == "PT" and fields[2] == "TY":
                    columns = fields[4:]
                continue
            pt = int(fields[1])
            rows.append({"pt": abs(pt), "stable": pt < 0,
                         "type": int(fields[2]), "label": int(fields[3]),
                         "values": [parse_float(v) for v in fields[4:]]})
    if columns is None:
        fail("no column header in %s" % path)
    return columns, rows


def read_b_file(path, ndim):
    """Names (parameter, states) and rows of a one-parameter b. file."""
    columns, table = read_b_table(path)
    # PAR L2-NORM U1 .. UN
    names = [columns[0]] + columns[2:2 + ndim]
    rows = [{"pt": r["pt"], "stable": r["stable"], "type": r["type"],
             "label": r["label"], "par": r["values"][0],
             "u": r["values"][2:2 + ndim]} for r in table]
    return names, rows


def read_s_file(path):
    """Parameters (PAR(1..NPAR)) of each labelled solution, by label."""
    params = {}
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        header = lines[i].split()
        i += 1
        if len(header) < 12:
            continue
        label = int(header[3])
        nrowpr = int(header[8])
        npar = int(header[11])
        numbers = []
        for line in lines[i:i + nrowpr]:
            numbers.extend(parse_float(v) for v in line.split())
        i += nrowpr
        params[label] = numbers[-npar:]
    return params


def run(model, uzr, stop, jac, keep):
    reason = availability()
    if reason:
        print("# AUTO-07p unavailable: " + reason)
        sys.exit(UNAVAILABLE)
    directory = auto_dir()
    equations = os.path.join(HERE, model + ".f90")
    if not os.path.exists(equations):
        fail("no equations file %s" % equations)
    constants = read_constants(model)
    key = continuation_key(constants)
    extra = []
    if uzr:
        extra.append("UZR = {%s: [%s]}" % (key, ", ".join(
            "%.17g" % v for v in uzr)))
    if stop is not None:
        extra.append("UZSTOP = {%s: %.17g}" % (key, stop))
    if jac is not None:
        extra.append("JAC = %d" % jac)
    ndim = int(re.search(r"\bNDIM\s*=\s*(\d+)", constants).group(1))

    work = keep or tempfile.mkdtemp(prefix="bifctl_auto07p_")
    os.makedirs(work, exist_ok=True)
    try:
        shutil.copy(equations, work)
        with open(os.path.join(work, "fort.2"), "w") as f:
            # Later keys override earlier ones in AUTO's constants files.
            f.write(constants.rstrip("\n") + "\n" + "\n".join(extra) + "\n")
        log = os.path.join(work, "auto.log")
        executable = compile_equations(work, model + ".f90", log)
        run_executable(work, executable, log)
        b_file = os.path.join(work, "fort.7")
        s_file = os.path.join(work, "fort.8")
        if not os.path.exists(b_file) or not os.path.exists(s_file):
            fail("AUTO-07p wrote no fort.7/fort.8", log)
        names, rows = read_b_file(b_file, ndim)
        params = read_s_file(s_file)

        print("# AUTO-07p (%s), model %s, continuation in %s" %
              (directory, model, names[0]))
        for line in constants.splitlines() + extra:
            if line.strip() and not line.lstrip().startswith("#"):
                print("#   " + line.strip())
        print("columns type pt stable " + " ".join(names) + " period")
        for row in rows:
            name = TYPE_NAMES.get(row["type"], str(row["type"]))
            period = "-"
            if name == "HB" and row["label"] in params:
                period = repr(params[row["label"]][10])
            print(" ".join([name, str(row["pt"]), "1" if row["stable"] else "0"]
                           + [repr(row["par"])] + [repr(u) for u in row["u"]]
                           + [period]))
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)


def main(argv):
    args = list(argv)
    if args == ["--check"]:
        reason = availability()
        if reason:
            print(reason)
            return UNAVAILABLE
        print("AUTO-07p in %s" % auto_dir())
        return 0
    model = None
    uzr = []
    stop = None
    jac = None
    keep = None
    i = 0
    try:
        while i < len(args):
            a = args[i]
            if a in ("--uzr", "--stop", "--jac", "--keep"):
                if i + 1 >= len(args):
                    raise ValueError("%s needs a value" % a)
                value = args[i + 1]
                i += 2
                if a == "--uzr":
                    uzr.extend(float(v) for v in value.split(",") if v)
                elif a == "--stop":
                    stop = float(value)
                elif a == "--jac":
                    jac = int(value)
                else:
                    keep = value
            elif a.startswith("-") or model is not None:
                raise ValueError("unexpected argument '%s'" % a)
            else:
                model = a
                i += 1
        if model is None:
            raise ValueError("no MODEL")
    except ValueError as e:
        sys.stderr.write("run_auto.py: %s\n%s" % (e, __doc__))
        return 2
    run(model, uzr, stop, jac, keep)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
