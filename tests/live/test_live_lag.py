"""ctest Live.Lag: a learner slower than the window does not slow the live loop.

    python3 tests/live/test_live_lag.py UABS default|bologna

On the bundled scenario or Bologna joined, windows of T = 20 steps at --realtime 20 (1 s each) with a learner that takes 4 s more per
window (live.learner_delay_s) and live.max_backlog = 1:
- all 8 windows are flown: the loop never waits for the learner;
- windows fly policies older than the previous window (windows_behind > 1 in the lag
  fields), some are queued, and windows beyond the backlog are skipped and logged as such;
- the windows that were learned are each learned once, in order.
"""
import os
import sys
import tempfile

import live_test_util as t


def main():
    uabs, _, cfg, rate = t.launch_args(sys.argv)
    with tempfile.TemporaryDirectory() as tmp:
        state = os.path.join(tmp, "state")
        t.run_live(uabs, state, "--sumocfg", cfg, "--windows", "8", "--realtime", "20",
                   *t.quick(20, 2, rate, ["live.learner_delay_s=4", "live.max_backlog=1", "live.min_window_steps=10"]))
        windows = t.lines(os.path.join(state, "live", "windows.jsonl"))
        tasks = t.lines(os.path.join(state, "live", "tasks.jsonl"))
        if len(windows) != 8:
            t.fail("%d windows flown of 8" % len(windows))
        behind = [w["lag"]["windows_behind"] for w in windows]
        queued = [w["lag"]["queued"] for w in windows]
        skipped = [k["window"] for k in tasks if k.get("skipped")]
        learned = [k["window"] for k in tasks if not k.get("skipped")]
        if max(behind) <= 1 or max(queued) < 1:
            t.fail("no lag logged: windows_behind %s, queued %s" % (behind, queued))
        if not skipped or windows[-1]["lag"]["skipped_total"] < 1:
            t.fail("no window skipped with a learner 4x slower than the windows: tasks %s" % tasks)
        if learned != sorted(set(learned)) or set(learned) & set(skipped):
            t.fail("learned %s, skipped %s" % (learned, skipped))
        if any(w["policy"]["version"] > k for k, w in enumerate(windows)):
            t.fail("a policy newer than the windows before it")
        print("8 windows flown; windows_behind %s; queued %s; learned %s; skipped %s" % (behind, queued, learned, skipped))
    print("PASS: the live loop keeps its pace and logs the lag")
    return 0


if __name__ == "__main__":
    sys.exit(main())
