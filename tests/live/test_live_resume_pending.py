"""ctest Live.ResumePending: `kill -9` while windows wait for the learner, then a restart.

    python3 tests/live/test_live_resume_pending.py UABS [default|bologna]

On the bundled scenario, windows of T = 20 steps at --realtime 20 (1 s each) with a learner
4 s slower per window (live.learner_delay_s) and live.max_backlog = 2, so that flown
windows pile up in <state>/windows/ unlearned. uabs is killed with SIGKILL while at least
one window is pending. The restart flies 4 more windows with the same slow learner (so new
windows overflow the backlog) and must:
- learn every window that was pending at the kill, none of them skipped;
- learn them before any window of the new run (docs/live.md: "windows saved but not
  learned are learned first");
- learn nothing twice, and resume from the window after the last flown one.
"""
import glob
import os
import signal
import sys
import tempfile
import time

import live_test_util as t

lu = t.lu


def pending_windows(state, learned):
    done = {k["window"] for k in learned}
    found = []
    for f in glob.glob(os.path.join(state, "windows", "window-*.json")):
        w = int(os.path.basename(f)[len("window-"):-len(".json")])
        if w not in done:
            found.append(w)
    return sorted(found)


def main():
    uabs, _, cfg, rate = t.launch_args(sys.argv)
    with tempfile.TemporaryDirectory() as tmp:
        state = os.path.join(tmp, "state")
        extra = ["live.learner_delay_s=4", "live.max_backlog=2", "live.min_window_steps=10"]
        args = ["--sumocfg", cfg, "--realtime", "20", *t.quick(20, 2, rate, extra)]
        tasks_file = os.path.join(state, "live", "tasks.jsonl")
        windows_file = os.path.join(state, "live", "windows.jsonl")
        procs = lu.Procs()
        try:
            live = procs.start(t.live_cmd(uabs, state, *args), os.path.join(tmp, "a.log"))
            # window 0 learned (about 5 s) and two more flown behind it
            if not lu.wait_for_lines(tasks_file, 1, 300) or not lu.wait_for_lines(windows_file, 3, 300):
                t.fail("no window learned and flown:\n" + open(os.path.join(tmp, "a.log")).read()[-3000:])
            os.kill(live.pid, signal.SIGKILL)
            live.wait()
        finally:
            procs.stop()
        time.sleep(0.5)  # the worker process dies with its parent
        before = t.lines(tasks_file)
        flown_before = t.lines(windows_file)
        pending = pending_windows(state, [k for k in before if not k.get("skipped")])
        if not pending:
            t.fail("no window was pending at the kill: tasks %s, flown %d" % (before, len(flown_before)))
        t.run_live(uabs, state, "--windows", "4", *args)
        after = t.lines(tasks_file)
        new_lines = after[len(before):]
        skipped = [k["window"] for k in new_lines if k.get("skipped")]
        learned = [k["window"] for k in new_lines if not k.get("skipped")]
        all_learned = [k["window"] for k in after if not k.get("skipped")]
        if set(pending) & set(skipped):
            t.fail("pending windows %s were skipped after the restart (skipped: %s)" % (pending, skipped))
        if learned[:len(pending)] != pending:
            t.fail("the pending windows %s were not learned first: learned %s" % (pending, learned))
        if len(all_learned) != len(set(all_learned)):
            t.fail("a window was learned twice: %s" % all_learned)
        flown = t.lines(windows_file)
        first_new = flown[len(flown_before)]["window"]
        if first_new != flown_before[-1]["window"] + 1:
            t.fail("the restart flew window %d after window %d" % (first_new, flown_before[-1]["window"]))
        print("pending at the kill %s; after the restart learned %s, skipped %s" % (pending, learned, skipped))
    print("PASS: pending windows learned first after kill -9")
    return 0


if __name__ == "__main__":
    sys.exit(main())
