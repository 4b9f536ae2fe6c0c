"""ctest Live.Gui: `uabs live --gui` shows the UABS over the live traffic, window after window.

    python3 tests/live/test_live_gui.py UABS

sumo-gui under Xvfb (xvfb-run; skipped when absent), 3 windows of T = 20 with a screenshot
every 10 steps: one continuous view (one sumo-gui episode, never reloaded) with the 7
screenshots t = 0, 10, ..., 60 across the three windows, and the 3 windows learned.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import live_test_util as t


def main():
    xvfb = shutil.which("xvfb-run")
    if xvfb is None or shutil.which("sumo-gui") is None:
        print("SKIP: xvfb-run or sumo-gui is not installed")
        return 77
    uabs, _, cfg, rate = t.launch_args(sys.argv)
    with tempfile.TemporaryDirectory() as tmp:
        shots = os.path.join(tmp, "shots")
        p = subprocess.run([xvfb, "-a"] + t.live_cmd(uabs, os.path.join(tmp, "state"), "--sumocfg", cfg, "--gui",
                                                      "--windows", "3", *t.quick(20, 2, rate, [
                                                          "live.min_window_steps=10",
                                                          "scenario.sumo.traffic.sumo.gui.screenshot_dir=" + shots,
                                                          "scenario.sumo.traffic.sumo.gui.screenshot_every=10"])),
                           capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            t.fail("uabs live --gui exited %d:\n%s" % (p.returncode, p.stderr[-3000:]))
        got = sorted(os.listdir(shots)) if os.path.isdir(shots) else []
        want = ["uabs_e000_t%05d.png" % k for k in range(0, 61, 10)]
        if got != want:
            t.fail("screenshots %s, expected %s" % (got, want))
        if len(t.lines(os.path.join(tmp, "state", "live", "tasks.jsonl"))) != 3:
            t.fail("the 3 windows were not learned")
    print("PASS: one continuous sumo-gui view over 3 windows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
