#!/usr/bin/env python3
"""Runs a command REPEAT times and prints the wall time of the fastest run in
seconds, measured as tests/auto07p/run_auto*.py measure AUTO-07p (perf_counter
around subprocess.call, output discarded), so both tools are timed alike.

    fastest_run.py REPEAT COMMAND [ARGS...]
"""
import subprocess
import sys
import time


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    repeat = int(argv[1])
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        status = subprocess.call(argv[2:], stdout=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
        seconds = time.perf_counter() - start
        if status != 0:
            sys.stderr.write("%s failed (exit %d)\n" % (argv[2], status))
            return 1
        best = min(best, seconds)
    print("%.6f" % best)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
