#!/usr/bin/env python3
"""ctest Dist.MpiLiveFleet: `uabs live` over 2 ranks, each flying its own fleet of 2 UABS.

    python3 tests/dist/test_mpi_live_fleet.py UABS MPIRUN ON|OFF        (exit 77: skipped)

Two live simulations of the bundled scenario (rank r: seed 7 + r), 3 windows of 60 s,
fleet.size = 2, synchronous learners, under a real mpirun and in serial mode (--ranks 2):
- every window line of both ranks carries two UABS and an exchange over ranks [0, 1];
- independent learning: every UABS's initialisation travels on its own
  ("comps/uabs_0", "comps/uabs_1", the same for transfer), and every hash is the same on
  both ranks at every window (changing from window to window); pooled learning: one
  initialisation per method ("comps", "transfer");
- the bytes each rank sent per window are (K - 1) x (8 + 8 x (3 + the parameters shared));
- the checkpointed comps theta0_<u>.vec of each rank hashes to the last window's hash;
- mpirun equals the serial mode: per rank and window the packets (each UABS's), every
  method's replayed packets and the hashes.
"""
import glob
import json
import os
import sys
import tempfile

import test_mpi_live as base

WINDOWS = 3


def args(state, mode):
    s = base.live_args(state, WINDOWS)
    return s + ["--set", "fleet.size=2", "--set", "fleet.min_separation=150", "--set", "fleet.learning=" + mode,
                "--set", "live.shadows=[\"transfer\", \"greedy\"]"]


def shared_names(mode):
    if mode == "pooled":
        return ["comps", "transfer"]
    return ["comps/uabs_0", "comps/uabs_1", "transfer/uabs_0", "transfer/uabs_1"]


def check(state, name, mode):
    logs = [base.rank_logs(state, r) for r in (0, 1)]
    names = shared_names(mode)
    for r, log in enumerate(logs):
        if [w["window"] for w in log["windows"]] != list(range(WINDOWS)):
            base.fail("%s rank %d: windows %s" % (name, r, [w["window"] for w in log["windows"]]))
        for w in log["windows"]:
            x = w.get("exchange")
            if len(w.get("uabs", [])) != 2 or abs(sum(u["packets"] for u in w["uabs"]) - w["packets"]) > 1e-9:
                base.fail("%s rank %d window %d: not a fleet of 2: %s" % (name, r, w["window"], w.get("uabs")))
            if not x or x["ranks"] != [0, 1] or sorted(x["theta0"]) != sorted(names):
                base.fail("%s rank %d window %d: exchange %s" % (name, r, w["window"], x))
    for w in range(WINDOWS):
        if logs[0]["windows"][w]["exchange"]["theta0"] != logs[1]["windows"][w]["exchange"]["theta0"]:
            base.fail("%s window %d: the ranks' theta0 differ" % (name, w))
    for n in names:
        if len({w["exchange"]["theta0"][n] for w in logs[0]["windows"]}) != WINDOWS:
            base.fail("%s: the %s hash does not change every window" % (name, n))
    for r, log in enumerate(logs):
        ck = json.load(open(os.path.join(log["folder"], "checkpoint.json")))
        files = sorted(glob.glob(os.path.join(log["folder"], ck["folder"], "method", "comps", "theta0_*.vec")))
        if len(files) != (1 if mode == "pooled" else 2):
            base.fail("%s rank %d: the checkpoint's comps theta0 files: %s" % (name, r, files))
        params = 0
        for k, f in enumerate(files):
            params, doubles = base.read_vector(f)
            key = "comps" if mode == "pooled" else "comps/uabs_%d" % k
            if base.fnv1a64(doubles) != log["windows"][-1]["exchange"]["theta0"][key]:
                base.fail("%s rank %d: %s hashes to %s, logged %s" % (name, r, f, base.fnv1a64(doubles),
                                                                      log["windows"][-1]["exchange"]["theta0"][key]))
        want = 8 + 8 * (3 + len(names) * params)
        if log["windows"][0]["exchange"]["bytes_sent"] != want:
            base.fail("%s rank %d: %s bytes sent, expected %d" % (name, r, log["windows"][0]["exchange"]["bytes_sent"], want))
    return logs


def numbers(logs):
    out = base.numbers(logs)
    for r, log in enumerate(logs):
        out += [(r, w["window"], json.dumps([u["packets"] for u in w["uabs"]])) for w in log["windows"]]
    return out


def main(uabs, mpirun, flag):
    mpi = base.mpirun_prefix(mpirun, flag)
    if mpi is None:
        return 77
    with tempfile.TemporaryDirectory() as tmp:
        for mode in ("independent", "pooled"):
            a, b = os.path.join(tmp, "mpi-" + mode), os.path.join(tmp, "serial-" + mode)
            base.run(mpi + [uabs] + args(a, mode) + ["--sumocfg", base.CFG + "," + base.CFG], "mpirun -np 2 (%s)" % mode)
            base.run([uabs] + args(b, mode) + ["--ranks", "2", "--sumocfg", base.CFG], "--ranks 2 (%s)" % mode)
            la, lb = check(a, "mpirun " + mode, mode), check(b, "serial " + mode, mode)
            if numbers(la) != numbers(lb):
                base.fail("%s: mpirun and the serial mode differ" % mode)
            print("%s: %d initialisations shared per window, equal on both ranks; mpirun == serial" %
                  (mode, len(shared_names(mode))))
    print("PASS: uabs live over 2 ranks with a fleet of 2 each")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
