#!/usr/bin/env python3
"""ctest LiveTools.LiveRuns: tools/live_runs.sh's live_run_kept prunes a finished run's learner
state (no SUMO: a stand-in for `uabs live` that appends its --windows window lines and
writes a learner state, as the real one does).

- a run not kept yet: flown (2 windows), its small logs copied to KEPT, then its
  checkpoint.json, checkpoints/ and store/ removed; its logs stay;
- LIVE_KEEP_STATE=1: a finished run keeps its learner state;
- a run already kept: not flown again, and its learner state is pruned then;
- a run that fails: nothing kept, nothing pruned;
- live_eta_archive: kind A kept twice (wall 60 s + learner 60 s, and 240 s) and kind B once
  (600 s), a run of A with fewer windows left out: an A and a B to fly take
  (120 + 240) / 2 + 600 = 780 s = 13 min, "from 3 finished runs".
"""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
STANDIN = """#!/bin/bash
# live urban-bologna --state S ... --windows N ...
state=$4; n=0
while [ $# -gt 0 ]; do [ "$1" = --windows ] && n=$2; shift; done
mkdir -p "$state/live" "$state/checkpoints/000001" "$state/store"
echo '{}' > "$state/live.json"; echo '{}' > "$state/checkpoint.json"
for i in $(seq "$n"); do echo '{"window":0}' >> "$state/live/windows.jsonl"; done
[ -z "$FAIL" ] || exit 3
"""
LEARNER_STATE = ("checkpoint.json", "checkpoints", "store")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run_kept(tmp, name, env=None):
    state, kept = os.path.join(tmp, name, "state"), os.path.join(tmp, name, "kept")
    script = 'source "$1/tools/live_runs.sh"; live_run_kept t "$2" "$3" "$2.log" 2 "$4" 0'
    r = subprocess.run(["bash", "-c", script, "bash", ROOT, state, kept, os.path.join(tmp, "uabs")],
                       env=dict(os.environ, **(env or {})), capture_output=True, text=True)
    return r.returncode, state, kept


def learner_state(state):
    return [f for f in LEARNER_STATE if os.path.exists(os.path.join(state, f))]


def eta_archive(tmp):
    archive = os.path.join(tmp, "archive")
    for kind, seed, walls, learner in (("A", 0, [30, 30], 60), ("A", 1, [120, 120], 0), ("B", 0, [300, 300], 0),
                                       ("A", 2, [1000], 0)):
        live = os.path.join(archive, kind, "seed_%d" % seed, "live")
        os.makedirs(live)
        with open(os.path.join(live, "windows.jsonl"), "w") as f:
            f.writelines('{"window": %d, "wall_s": %d}\n' % (w, x) for w, x in enumerate(walls))
        with open(os.path.join(live, "tasks.jsonl"), "w") as f:
            f.write('{"window": 0, "learner_s": %d}\n' % learner)
    script = 'source "$1/tools/live_runs.sh"; live_eta_archive "$2" 2; live_eta A B'
    r = subprocess.run(["bash", "-c", script, "bash", ROOT, archive], capture_output=True, text=True)
    if r.stdout.strip() != "13 min, from 3 finished runs":
        fail("live_eta_archive: %r %s" % (r.stdout, r.stderr))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, "uabs"), "w") as f:
            f.write(STANDIN)
        os.chmod(os.path.join(tmp, "uabs"), 0o755)
        rc, state, kept = run_kept(tmp, "fresh")
        if rc != 0 or not os.path.exists(os.path.join(kept, "live", "windows.jsonl")):
            fail("a fresh run was not kept (rc %d)" % rc)
        if learner_state(state):
            fail("a kept run keeps its learner state: %s" % learner_state(state))
        if not os.path.exists(os.path.join(state, "live", "windows.jsonl")):
            fail("pruning removed the run's logs")
        rc, state, _ = run_kept(tmp, "keep", {"LIVE_KEEP_STATE": "1"})
        if rc != 0 or learner_state(state) != list(LEARNER_STATE):
            fail("LIVE_KEEP_STATE=1 pruned: %s (rc %d)" % (learner_state(state), rc))
        rc, state, _ = run_kept(tmp, "keep")  # kept already: pruned without flying
        if rc != 0 or learner_state(state) or sum(1 for _ in open(os.path.join(state, "live", "windows.jsonl"))) != 2:
            fail("an already kept run: rc %d, learner state %s" % (rc, learner_state(state)))
        rc, state, kept = run_kept(tmp, "failed", {"FAIL": "1"})
        if rc == 0 or os.path.exists(kept) or learner_state(state) != list(LEARNER_STATE):
            fail("a failing run: rc %d, kept %s, learner state %s" % (rc, os.path.exists(kept), learner_state(state)))
        eta_archive(tmp)
    print("PASS: live_run_kept keeps, then prunes, a finished run; live_eta_archive")
    return 0


if __name__ == "__main__":
    sys.exit(main())
