"""The Python package on several threads and under Ctrl-C: two threads' first calls do not deadlock,
runs flown concurrently are the runs flown alone (bit for bit), and SIGINT under Python's default
handler stops a long run or sweep as it stops the CLI's (KeyboardInterrupt, no half-written output,
a resumable sweep). Each case that could hang runs in a fresh interpreter with a timeout, so a
regression fails instead of blocking the suite. Run by ctest (tests/CMakeLists.txt) like
test_python.py, and by scripts/test-tsan under ThreadSanitizer."""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import threading
import time
import unittest

SRC = os.environ["MAMBOSIM_SOURCE_DIR"]
HOVER = os.path.join(SRC, "scenarios", "hover.yaml")
# Generous: the work itself takes about a second; only a hang (or a run left to its end) exceeds it.
HANG_TIMEOUT_S = 300


def python(code, **popen):
    """A fresh interpreter running `code` (mambosim importable as in this one), with Python's default
    SIGINT handler: a child of a shell's background job starts with SIGINT ignored, and Python then
    keeps it ignored."""
    prologue = "import signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
    return subprocess.Popen([sys.executable, "-c", prologue + textwrap.dedent(code)], env=dict(os.environ), text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **popen)


def wait_for(predicate, what):
    for _ in range(HANG_TIMEOUT_S * 20):
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


class Threads(unittest.TestCase):
    def test_two_threads_first_runs_do_not_deadlock(self):
        # GIVEN a fresh interpreter that has not imported NumPy (the first py::array_t looks
        # NumPy's C API up) WHEN two threads make their first mambosim.run at once
        p = python(f"""
            import threading, mambosim
            results = []
            def fly():
                results.append(mambosim.run({HOVER!r}, overrides={{"duration": 0.5}}).status)
            threads = [threading.Thread(target=fly) for _ in range(2)]
            for t in threads: t.start()
            for t in threads: t.join()
            print(" ".join(results))
            """)
        try:
            out, err = p.communicate(timeout=HANG_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            self.fail("two threads' first mambosim.run calls deadlocked")
        # THEN both complete
        self.assertEqual(p.returncode, 0, err)
        self.assertEqual(out.split(), ["completed", "completed"])

    def test_concurrent_runs_are_the_runs_flown_alone(self):
        import numpy as np
        import mambosim
        overrides = [{"duration": 1.0, "sensor.seed": s, "sensor.position_noise": 0.001} for s in (1, 2, 3, 4)]
        alone = [mambosim.run(HOVER, controller="tgelqr", overrides=o) for o in overrides]
        together = [None] * len(overrides)

        def fly(i):
            together[i] = mambosim.run(HOVER, controller="tgelqr", overrides=overrides[i])

        threads = [threading.Thread(target=fly, args=(i,)) for i in range(len(overrides))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for a, b in zip(alone, together):
            self.assertEqual(set(a.timeseries), set(b.timeseries))
            for name in a.timeseries:
                np.testing.assert_array_equal(a.timeseries[name].view(np.uint64), b.timeseries[name].view(np.uint64))
            self.assertEqual({k: v for k, v in a.metrics.items() if k != "wall_time_s"},
                             {k: v for k, v in b.metrics.items() if k != "wall_time_s"})


class CtrlC(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mambosim_ctrlc_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def interrupt(self, p, ready, what):
        """SIGINT to `p` once `ready()`; returns its stderr after it ended."""
        try:
            wait_for(lambda: ready() or p.poll() is not None, what)
            if p.poll() is not None:
                self.fail(f"ended before it was interrupted: {p.communicate()}")
            p.send_signal(signal.SIGINT)
            out, err = p.communicate(timeout=HANG_TIMEOUT_S)
        except BaseException:
            p.kill()
            p.communicate()
            raise
        return out + err

    def test_ctrl_c_stops_a_long_run(self):
        # GIVEN an hour-long run writing into DIR, under Python's default SIGINT handler
        out = os.path.join(self.dir, "run")
        p = python(f"""
            import mambosim
            mambosim.run({HOVER!r}, overrides={{"duration": 3600}}, out={out!r})
            print("the run went to its end")
            """)
        # WHEN Ctrl-C arrives while it flies (its time series is being written)
        err = self.interrupt(p, lambda: os.path.isdir(out) and any(".mambosim-tmp." in f for f in os.listdir(out)),
                             "the run to start writing")
        # THEN KeyboardInterrupt ends it there: no output set, no temporaries (before: the run flew
        # its whole hour and wrote metrics.json, and only then came the KeyboardInterrupt)
        self.assertNotEqual(p.returncode, 0, err)
        self.assertIn("KeyboardInterrupt", err)
        self.assertEqual(sorted(os.listdir(out)), [])

    def test_ctrl_c_stops_a_sweep_which_then_resumes(self):
        sweep = os.path.join(self.dir, "s.yaml")
        with open(sweep, "w") as f:
            f.write(f"name: s\nscenario: {HOVER}\ncontroller: pid\noverrides: {{duration: 100, output.decimation: 50}}\n"
                    f"grid:\n  sensor.seed: [{', '.join(str(i) for i in range(1, 41))}]\n")
        out = os.path.join(self.dir, "sweep")
        p = python(f"""
            import mambosim
            mambosim.sweep({sweep!r}, out={out!r}, jobs=1, save_runs=True)
            print("the sweep went to its end")
            """)
        # WHEN Ctrl-C arrives after its second run
        err = self.interrupt(p, lambda: os.path.exists(os.path.join(out, "runs", "0001", "metrics.json")),
                             "the sweep's second run")
        # THEN it stops there, its finished runs in the journal, and --resume completes it
        self.assertIn("KeyboardInterrupt", err)
        with open(os.path.join(out, "journal.csv")) as f:
            done = len(f.read().splitlines()) - 1
        self.assertGreaterEqual(done, 2)
        self.assertLess(done, 40)
        import mambosim
        r = mambosim.sweep(sweep, out=out, jobs=1, resume=True)
        self.assertEqual((r.total, r.skipped, r.completed), (40, done, 40))


if __name__ == "__main__":
    unittest.main(verbosity=2)
