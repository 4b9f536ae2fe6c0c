#!/usr/bin/env python3
"""ctest Dist.MpiLive: `uabs live` over 2 ranks, under a real mpirun and in serial mode.

    python3 tests/dist/test_mpi_live.py UABS MPIRUN ON|OFF        (exit 77: skipped)
    python3 tests/dist/test_mpi_live.py --compare STATE_A STATE_B WINDOWS   (the Slurm test's check)

Two live simulations of the bundled scenario (rank r: seed 7 + r, so its own SUMO seed and
ground users), 4 windows of 60 s each, synchronous learners:
1. `mpirun --oversubscribe -np 2 uabs live ... --sumocfg cfg,cfg` (one per rank; embedded SUMO)
   and `uabs live --ranks 2 ... --sumocfg cfg` (one for all; 2 threads, SUMO over TraCI):
   - every window line of both ranks carries an exchange of that window with ranks [0, 1],
     and the theta^0 hash of comps and transfer is the same on both ranks at every window
     (and changes from window to window);
   - the ranks flew different traffic (their packets differ in some window): the hash is
     a shared result, not two equal runs;
   - the bytes each rank sent per window are (K - 1) x (8 + 8 x (3 + the parameters shared));
   - the hash of each rank's checkpointed comps theta0.vec (FNV-1a 64 over its doubles,
     computed here) is the last window's logged hash;
   - the mpirun run equals the serial one: per rank and window the packets, every method's
     packets on the replayed window, the hashes; live.json records rank r of 2, seed 7 + r.
2. A rank that leaves: rank 1's simulation ends after 2 windows (its .sumocfg ends at
   warm-up + 120 s): its run ends with simulation_end, rank 0 flies all 4 windows, its
   windows 2 and 3 are averaged over rank 0 alone with rank 1 in "left", mpirun exits 0; the
   serial mode gives the same numbers.
"""
import glob
import json
import os
import re
import struct
import subprocess
import sys
import tempfile

from mpi_util import mpirun_prefix

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CFG = os.path.join(ROOT, "sumo_scenarios", "default", "default.sumocfg")
WINDOWS = 4
SHARED = ("comps", "transfer")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def lines(path):
    return [json.loads(l) for l in open(path) if l.strip()] if os.path.exists(path) else []


def live_args(state, windows=WINDOWS):
    s = ["live", "urban", "--state", state, "--seed", "7", "--windows", str(windows)]
    for kv in ("live.window_steps=60", "live.episodes=3", "live.min_window_steps=30", "live.abrupt_factor=1000000",
               "live.penetration_rate=0.3", "live.synchronous=true"):
        s += ["--set", kv]
    return s


def run(cmd, what, timeout=900):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        fail("%s exited %d:\n%s\n%s" % (what, p.returncode, p.stdout[-2000:], p.stderr[-4000:]))
    return p


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def read_vector(path):
    """(count, the doubles' bytes) of a uabs vector file: "UABSVEC1", u32 version, u64 count, doubles."""
    data = open(path, "rb").read()
    if data[:8] != b"UABSVEC1":
        fail("%s: not a uabs vector file" % path)
    (count,) = struct.unpack_from("<Q", data, 12)
    if 20 + 8 * count != len(data):
        fail("%s: %d doubles in the header, %d bytes" % (path, count, len(data)))
    return count, data[20:]


def rank_logs(state, rank):
    folder = os.path.join(state, "rank_%d" % rank)
    return {"windows": lines(os.path.join(folder, "live", "windows.jsonl")),
            "tasks": lines(os.path.join(folder, "live", "tasks.jsonl")),
            "run": lines(os.path.join(folder, "live", "run.jsonl")),
            "settings": json.load(open(os.path.join(folder, "live.json"))),
            "folder": folder}


def check_shared(state, name, windows=WINDOWS):
    """Both ranks: an exchange at every window over ranks [0, 1], the same hashes; returns the logs."""
    logs = [rank_logs(state, r) for r in (0, 1)]
    for r, log in enumerate(logs):
        got = [w["window"] for w in log["windows"]]
        if got != list(range(windows)):
            fail("%s rank %d: windows %s" % (name, r, got))
        ranks = log["settings"].get("ranks", {})
        if (ranks.get("rank"), ranks.get("ranks"), log["settings"].get("seed")) != (r, 2, 7 + r):
            fail("%s rank %d: live.json ranks %s seed %s" % (name, r, ranks, log["settings"].get("seed")))
        for w in log["windows"]:
            x = w.get("exchange")
            if not x or x["window"] != w["window"] or x["ranks"] != [0, 1] or sorted(x["theta0"]) != sorted(SHARED):
                fail("%s rank %d window %d: exchange %s" % (name, r, w["window"], x))
        for t in (t for t in log["tasks"] if "learner_s" in t):  # the exchange's wall time, within the learner's
            s = t.get("exchange", {}).get("seconds")
            if s is None or not 0 <= s <= t["learner_s"] + 0.0005:
                fail("%s rank %d window %d: exchange seconds %s, learner_s %s" % (name, r, t["window"], s, t["learner_s"]))
    for w in range(windows):
        a, b = logs[0]["windows"][w]["exchange"], logs[1]["windows"][w]["exchange"]
        if a["theta0"] != b["theta0"]:
            fail("%s window %d: rank 0 theta0 %s, rank 1 %s" % (name, w, a["theta0"], b["theta0"]))
        if a["bytes_sent"] != b["bytes_sent"] or a["bytes_sent"] != logs[0]["windows"][0]["exchange"]["bytes_sent"]:
            fail("%s window %d: bytes sent %s / %s" % (name, w, a["bytes_sent"], b["bytes_sent"]))
    for m in SHARED:
        if len({w["exchange"]["theta0"][m] for w in logs[0]["windows"]}) != windows:
            fail("%s: the %s hash does not change every window" % (name, m))
    if all(logs[0]["windows"][w]["packets"] == logs[1]["windows"][w]["packets"] for w in range(windows)):
        fail("%s: both ranks collected the same packets in every window (the same traffic?)" % name)
    return logs


def check_bytes_and_checkpoint(logs, name):
    for r, log in enumerate(logs):
        ck = json.load(open(os.path.join(log["folder"], "checkpoint.json")))
        files = glob.glob(os.path.join(log["folder"], ck["folder"], "**", "comps", "theta0.vec"), recursive=True)
        if len(files) != 1:
            fail("%s rank %d: the checkpoint's comps/theta0.vec: %s" % (name, r, files))
        params, doubles = read_vector(files[0])
        if fnv1a64(doubles) != log["windows"][-1]["exchange"]["theta0"]["comps"]:
            fail("%s rank %d: checkpointed theta0 hash %s, logged %s" %
                 (name, r, fnv1a64(doubles), log["windows"][-1]["exchange"]["theta0"]["comps"]))
        want = (2 - 1) * (8 + 8 * (3 + len(SHARED) * params))
        if log["windows"][0]["exchange"]["bytes_sent"] != want:
            fail("%s rank %d: %s bytes sent per window, expected %d (%d parameters x %d methods + 3)" %
                 (name, r, log["windows"][0]["exchange"]["bytes_sent"], want, params, len(SHARED)))


def numbers(logs):
    out = []
    for r, log in enumerate(logs):
        for w in log["windows"]:
            out.append((r, w["window"], w["packets"], w["cut"], json.dumps(w.get("exchange", {}).get("theta0"), sort_keys=True),
                        json.dumps(w.get("exchange", {}).get("ranks"))))
        for t in log["tasks"]:
            out.append((r, t["window"], json.dumps({m: v["packets"] for m, v in t["methods"].items()}, sort_keys=True)))
    return out


def compare(a_logs, b_logs, what):
    a, b = numbers(a_logs), numbers(b_logs)
    if a != b:
        diff = [(x, y) for x, y in zip(a, b) if x != y][:3]
        fail("%s differ: %s" % (what, diff or "%d vs %d entries" % (len(a), len(b))))


def short_cfg(tmp):
    """The bundled scenario ending at warm-up (300 s) + 2 windows of 60 s."""
    text = open(CFG).read()
    folder = os.path.dirname(CFG)
    text = re.sub(r'value="(default\.net\.xml\.gz|background\.rou\.xml\.gz)"',
                  lambda m: 'value="%s"' % os.path.join(folder, m.group(1)), text)
    text = re.sub(r'<end value="\d+"/>', '<end value="420"/>', text)
    path = os.path.join(tmp, "short.sumocfg")
    open(path, "w").write(text)
    return path


def check_leaving(state, name):
    logs = [rank_logs(state, r) for r in (0, 1)]
    w0, w1 = logs[0]["windows"], logs[1]["windows"]
    if [w["window"] for w in w0] != list(range(WINDOWS)) or len(w1) < 1 or len(w1) > 3:
        fail("%s: windows %s / %s" % (name, [w["window"] for w in w0], [w["window"] for w in w1]))
    if logs[1]["run"][-1].get("cause") != "simulation_end" or w1[-1]["cut"] != "end":
        fail("%s: rank 1 ended %s, last cut %s" % (name, logs[1]["run"][-1], w1[-1]["cut"]))
    shared = [w for w in w1 if w.get("exchange")]
    for w in shared:
        if w["exchange"]["ranks"] != [0, 1] or w0[w["window"]]["exchange"]["theta0"] != w["exchange"]["theta0"]:
            fail("%s window %d: %s / %s" % (name, w["window"], w0[w["window"]]["exchange"], w["exchange"]))
    alone = [w for w in w0 if w["window"] > w1[-1]["window"]]
    if not alone or any(w["exchange"]["ranks"] != [0] for w in alone):
        fail("%s: rank 0's windows after rank 1 left: %s" % (name, [w.get("exchange") for w in alone]))
    if 1 not in sum((w["exchange"]["left"] for w in w0), []):
        fail("%s: rank 0 never logged rank 1 leaving" % name)
    return logs


def main(uabs, mpirun, flag):
    mpi = mpirun_prefix(mpirun, flag)
    if mpi is None:
        return 77
    if subprocess.run(["sh", "-c", "command -v sumo"], capture_output=True).returncode != 0:
        print("SKIP: sumo not found")
        return 77
    with tempfile.TemporaryDirectory() as tmp:
        # learners that lag the flight are refused over ranks, naming the key
        args = live_args(os.path.join(tmp, "async"))
        assert args[-2:] == ["--set", "live.synchronous=true"]
        p = subprocess.run([uabs] + args[:-2] + ["--ranks", "2", "--sumocfg", CFG], capture_output=True, text=True,
                           timeout=120)
        if p.returncode != 1 or "live.synchronous" not in p.stderr:
            fail("--ranks 2 without live.synchronous: exit %d, %s" % (p.returncode, p.stderr[-500:]))
        a, b = os.path.join(tmp, "mpi"), os.path.join(tmp, "serial")
        run(mpi + [uabs] + live_args(a) + ["--sumocfg", CFG + "," + CFG], "mpirun -np 2 uabs live")
        run([uabs] + live_args(b) + ["--ranks", "2", "--sumocfg", CFG], "uabs live --ranks 2")
        la, lb = check_shared(a, "mpirun"), check_shared(b, "serial")
        check_bytes_and_checkpoint(la, "mpirun")
        compare(la, lb, "mpirun -np 2 and --ranks 2")
        print("shared theta0 on both ranks at %d windows, mpirun == serial (last comps hash %s)" %
              (WINDOWS, la[0]["windows"][-1]["exchange"]["theta0"]["comps"]))
        short = short_cfg(tmp)
        c, d = os.path.join(tmp, "mpi-leave"), os.path.join(tmp, "serial-leave")
        run(mpi + [uabs] + live_args(c) + ["--sumocfg", CFG + "," + short], "mpirun -np 2 (rank 1 ends early)")
        run([uabs] + live_args(d) + ["--ranks", "2", "--sumocfg", CFG + "," + short], "--ranks 2 (rank 1 ends early)")
        lc, ld = check_leaving(c, "mpirun, rank 1 leaves"), check_leaving(d, "serial, rank 1 leaves")
        compare(lc, ld, "mpirun and serial with rank 1 leaving")
        print("rank 1 left after window %d; rank 0 went on alone to window %d; mpirun == serial" %
              (lc[1]["windows"][-1]["window"], WINDOWS - 1))
    print("PASS: uabs live over 2 ranks")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--compare":
        la = check_shared(sys.argv[2], "job", int(sys.argv[4]))
        lb = check_shared(sys.argv[3], "serial", int(sys.argv[4]))
        compare(la, lb, "the job and the serial mode")
        print("job == serial, the same theta0 on both ranks at every window")
        sys.exit(0)
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
