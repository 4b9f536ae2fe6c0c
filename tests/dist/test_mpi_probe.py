#!/usr/bin/env python3
"""ctest dist_mpi_probe: mpi_reduce_probe under a real `mpirun -np 2` and in serial mode.

Both MPI ranks must print the same theta hash at every one of the 30 windows, equal to the
hash the serial mode (2 virtual ranks in one process, the same reduction) prints; the
hashes must change from window to window (the probe is not stuck), one rank's serial run
must differ (K matters), and each rank's bytes must be (w + 1) x (8 + 8 x 1001).

    python3 tests/dist/test_mpi_probe.py PROBE MPIRUN ON|OFF     (exit 77: skipped)
"""
import os
import re
import subprocess
import sys

from mpi_util import mpirun_prefix

WINDOWS = 30
LENGTH = 1001
LINE = re.compile(r"^window (\d+) rank (\d+) hash ([0-9a-f]{16}) bytes (\d+)$")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=150)
    if p.returncode != 0:
        sys.exit("FAIL: %s exited %d:\n%s%s" % (" ".join(cmd), p.returncode, p.stdout, p.stderr))
    table = {}
    for line in p.stdout.splitlines():
        m = LINE.match(line)
        if m:
            table[(int(m.group(1)), int(m.group(2)))] = (m.group(3), int(m.group(4)))
    return table


def main(probe, mpirun, flag):
    cmd = mpirun_prefix(mpirun, flag, bind_none=False)
    if cmd is None:
        return 77
    mpi = run(cmd + [probe, "--windows", str(WINDOWS)])
    serial = run([probe, "--serial", "2", "--windows", str(WINDOWS)])
    alone = run([probe, "--serial", "1", "--windows", str(WINDOWS)])
    problems = []
    for name, table in (("mpirun", mpi), ("serial", serial)):
        if sorted(table) != [(w, r) for w in range(WINDOWS) for r in range(2)]:
            problems.append("%s: expected one line per window and rank, got %d lines" % (name, len(table)))
    for w in range(WINDOWS):
        h0, h1, hs = mpi.get((w, 0)), mpi.get((w, 1)), serial.get((w, 0))
        if h0 is None or h1 is None or hs is None:
            continue
        if h0[0] != h1[0]:
            problems.append("window %d: rank 0 hash %s, rank 1 hash %s" % (w, h0[0], h1[0]))
        if h0[0] != hs[0]:
            problems.append("window %d: mpirun hash %s, serial mode %s" % (w, h0[0], hs[0]))
        for r in (0, 1):
            if mpi[(w, r)][1] != (w + 1) * (8 + 8 * LENGTH):
                problems.append("window %d rank %d: %d bytes sent, expected %d" %
                                (w, r, mpi[(w, r)][1], (w + 1) * (8 + 8 * LENGTH)))
    if len({mpi[(w, 0)][0] for w in range(WINDOWS) if (w, 0) in mpi}) != WINDOWS:
        problems.append("the hash did not change at every window")
    if alone.get((WINDOWS - 1, 0), ("",))[0] == serial.get((WINDOWS - 1, 0), ("",))[0]:
        problems.append("one rank alone ends with the same theta as two ranks")
    for p in problems[:20]:
        print("FAIL: " + p)
    if problems:
        return 1
    print("PASS: %d windows, both ranks and the serial mode end at hash %s, %d bytes sent per rank" %
          (WINDOWS, mpi[(WINDOWS - 1, 0)][0], mpi[(WINDOWS - 1, 0)][1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
