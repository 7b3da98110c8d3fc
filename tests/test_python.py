"""The Python package against the CLI: the same scenario flown by `mambosim run` and by
mambosim.run gives the same numbers, value for value (bit for bit), the same metrics.json and
resolved.yaml; a sweep gives the same summary.csv byte for byte; bad input raises ConfigError with
file, line and key. Run by ctest (tests/CMakeLists.txt) with PYTHONPATH=<build dir>/python and
MAMBOSIM=<the executable>, MAMBOSIM_SOURCE_DIR=<the source tree>."""

import csv
import json
import os
import shutil
import struct
import subprocess
import tempfile
import unittest

import numpy as np

import mambosim

EXE = os.environ["MAMBOSIM"]
SRC = os.environ["MAMBOSIM_SOURCE_DIR"]


def scenario(name):
    return os.path.join(SRC, "scenarios", name + ".yaml")


def cli(*args):
    """Runs the executable; returns its exit code."""
    return subprocess.run([EXE, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True).returncode


def read_csv(path):
    """timeseries.csv as {column: float64 array}: Python's float() of shortest round-trip text is
    the exact double that was written."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header, {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}


def bits(a):
    """The IEEE bit patterns: equality of these is identity (−0.0 ≠ 0.0, NaN = the same NaN)."""
    return np.asarray(a, dtype=np.float64).view(np.uint64)


def without_wall_time(metrics):
    m = dict(metrics)
    m.pop("wall_time_s")  # the one value that is measured, not computed
    return m


class PythonMatchesCli(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mambosim_python_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def assert_run_matches_cli(self, name, controller, overrides, expect_rc=0):
        # GIVEN the CLI's run of a scenario
        cli_dir = os.path.join(self.dir, f"cli-{name}-{controller}")
        sets = [a for k, v in overrides.items() for a in ("--set", f"{k}={mambosim._yaml_value(v)}")]
        self.assertEqual(cli("run", scenario(name), "--controller", controller, "--out", cli_dir, "--quiet", *sets),
                         expect_rc)
        header, cli_ts = read_csv(os.path.join(cli_dir, "timeseries.csv"))
        with open(os.path.join(cli_dir, "metrics.json")) as f:
            cli_metrics = json.load(f)
        with open(os.path.join(cli_dir, "resolved.yaml")) as f:
            cli_resolved = f.read()
        # WHEN Python flies it
        r = mambosim.run(scenario(name), controller=controller, overrides=overrides)
        # THEN every column, every value, every metric and the resolved configuration are the CLI's
        self.assertEqual(list(r.timeseries), header)
        self.assertEqual(header, list(mambosim.TIMESERIES_COLUMNS))
        for col in header:
            self.assertEqual(r.timeseries[col].dtype, np.float64)
            np.testing.assert_array_equal(bits(r.timeseries[col]), bits(cli_ts[col]), err_msg=col)
        self.assertEqual(without_wall_time(r.metrics), without_wall_time(cli_metrics))
        self.assertEqual(list(r.metrics), list(cli_metrics))  # same keys, same order
        self.assertEqual(r.resolved_yaml, cli_resolved)
        self.assertEqual(r.status, cli_metrics["status"])
        return r

    def test_paper_lemniscate_both_controllers(self):
        for controller in ("pid", "tgelqr"):
            with self.subTest(controller=controller):
                r = self.assert_run_matches_cli("paper_lemniscate", controller, {})
                self.assertTrue(r.completed)
                self.assertEqual(len(r.timeseries["t"]), 5001)  # 25 s at 200 Hz, both ends

    def test_overrides_decimation_noise_and_integral_action(self):
        overrides = {"duration": 4, "output.decimation": 7, "sensor.position_noise": 0.001, "sensor.seed": 3,
                     "integrator.method": "bdf", "initial_state.position_offset": [0.1, -0.05, 0.0]}
        r = self.assert_run_matches_cli("waypoints_minsnap", "tgelqr_integral", overrides)
        # 801 control instants, every 7th and the last: 0, 7, ..., 798, 800
        self.assertEqual(len(r.timeseries["t"]), 116)
        self.assertEqual(r.timeseries["t"][-1], 4.0)

    def test_a_run_that_ends_early_is_a_status(self):
        r = self.assert_run_matches_cli("step_x", "pid", {"termination.max_speed": 0.2}, expect_rc=1)
        self.assertEqual(r.status, "diverged")
        self.assertIn("|v|", r.message)

    def test_out_writes_the_cli_files(self):
        cli_dir, py_dir = os.path.join(self.dir, "cli"), os.path.join(self.dir, "py")
        self.assertEqual(cli("run", scenario("circle_yaw"), "--controller", "tgelqr", "--out", cli_dir, "--quiet"), 0)
        r = mambosim.run(scenario("circle_yaw"), controller="tgelqr", out=py_dir)
        self.assertEqual(r.out, py_dir)
        for f in ("timeseries.csv", "resolved.yaml"):
            with open(os.path.join(cli_dir, f), "rb") as a, open(os.path.join(py_dir, f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)
        with open(os.path.join(cli_dir, "metrics.json")) as a, open(os.path.join(py_dir, "metrics.json")) as b:
            self.assertEqual(without_wall_time(json.load(a)), without_wall_time(json.load(b)))
        _, ts = read_csv(os.path.join(py_dir, "timeseries.csv"))
        np.testing.assert_array_equal(bits(r.timeseries["yaw"]), bits(ts["yaw"]))

    def test_read_timeseries_reads_csv_and_npy_with_the_same_doubles(self):
        csv_dir, npy_dir = os.path.join(self.dir, "csv"), os.path.join(self.dir, "npy")
        r = mambosim.run(scenario("waypoints_minsnap"), controller="tgelqr", overrides={"output.decimation": 3}, out=csv_dir)
        cli_npy_dir = os.path.join(self.dir, "cli-npy")
        self.assertEqual(cli("run", scenario("waypoints_minsnap"), "--controller", "tgelqr", "--set", "output.decimation=3",
                             "--set", "output.format=npy", "--out", cli_npy_dir, "--quiet"), 0)
        # The module writes the CLI's timeseries.npy, and its result carries the same doubles.
        r_npy = mambosim.run(scenario("waypoints_minsnap"), controller="tgelqr",
                             overrides={"output.decimation": 3, "output.format": "npy"}, out=npy_dir)
        with open(os.path.join(cli_npy_dir, "timeseries.npy"), "rb") as a, open(os.path.join(npy_dir, "timeseries.npy"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        self.assertEqual(list(r_npy.timeseries), list(r.timeseries))
        for col in r.timeseries:
            np.testing.assert_array_equal(bits(r_npy.timeseries[col]), bits(r.timeseries[col]), err_msg=col)
        self.assertTrue(os.path.exists(os.path.join(npy_dir, "timeseries.npy")))
        self.assertFalse(os.path.exists(os.path.join(npy_dir, "timeseries.csv")))
        for source in (csv_dir, os.path.join(csv_dir, "timeseries.csv"), npy_dir, os.path.join(npy_dir, "timeseries.npy")):
            ts = mambosim.read_timeseries(source)
            self.assertEqual(list(ts), list(r.timeseries), source)
            for col in ts:
                self.assertEqual(ts[col].dtype, np.float64)
                np.testing.assert_array_equal(bits(ts[col]), bits(r.timeseries[col]), err_msg=f"{source} {col}")

    def test_sweep_summary_is_the_clis_byte_for_byte(self):
        sweep_file = os.path.join(SRC, "scenarios", "sweeps", "lqr_weights.yaml")
        cli_dir, py_dir = os.path.join(self.dir, "cli-sweep"), os.path.join(self.dir, "py-sweep")
        self.assertEqual(cli("sweep", sweep_file, "--out", cli_dir, "--jobs", "2", "--quiet"), 0)
        s = mambosim.sweep(sweep_file, out=py_dir, jobs=2)
        self.assertEqual((s.total, s.ran, s.completed, s.all_completed), (16, 16, 16, True))
        self.assertEqual(s.out, py_dir)
        with open(os.path.join(cli_dir, "summary.csv"), "rb") as a, open(os.path.join(py_dir, "summary.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        self.assertEqual(s.summary["controller"], ["pid"] * 8 + ["tgelqr"] * 8)
        self.assertEqual(s.summary["rmse_position_3d_m"].dtype, np.float64)
        self.assertTrue(np.all(s.summary["rmse_position_3d_m"] > 0))


class ConfigErrors(unittest.TestCase):
    def test_unknown_key_in_a_file_names_file_line_and_key(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.yaml")
            with open(path, "w") as f:
                f.write(f"name: bad\n"
                        f"duration: 1.0\n"
                        f"vehicle: {SRC}/configs/vehicles/mambo.yaml\n"
                        f"controller: {SRC}/configs/controllers/pid.yaml\n"
                        f"reference: {{type: hover, position: [0, 0, -1]}}\n"
                        f"initial_state: {{mode: level_hover, positon_offset: [0, 0, 0]}}\n")
            with self.assertRaises(mambosim.ConfigError) as cm:
                mambosim.load(path)
            e = cm.exception
            self.assertIsInstance(e, ValueError)
            self.assertEqual((e.file, e.line, e.key), (path, 6, "initial_state.positon_offset"))
            self.assertIn("unknown key", e.message)
            self.assertTrue(str(e).startswith(f"{path}:6: initial_state.positon_offset"), str(e))

    def test_bad_override_names_the_set_argument_and_key(self):
        with self.assertRaises(mambosim.ConfigError) as cm:
            mambosim.run(scenario("hover"), overrides={"duration": "abc"})
        e = cm.exception
        self.assertEqual(e.file, "--set duration=abc")
        self.assertEqual(e.key, "duration")
        self.assertEqual(e.line, 0)
        self.assertIn("expected a number", e.message)

    def test_unknown_controller(self):
        with self.assertRaises(mambosim.ConfigError) as cm:
            mambosim.validate(scenario("hover"), controller="no_such_controller")
        # Named as given, like --set KEY=VALUE, and with the controllers there are.
        self.assertEqual(cm.exception.file, "--controller no_such_controller")
        self.assertIn("available: indi, mellinger, pid, se3, tgelqr", cm.exception.message)

    def test_bad_sweep_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.yaml")
            with open(path, "w") as f:
                f.write(f"scenario: {scenario('hover')}\ngrid:\n  duration: [1, 2]\nrandon: {{}}\n")
            with self.assertRaises(mambosim.ConfigError) as cm:
                mambosim.sweep(path, out=os.path.join(d, "out"))
            self.assertEqual((cm.exception.file, cm.exception.line, cm.exception.key), (path, 4, "randon"))


class InputChecks(unittest.TestCase):
    """What the CLI refuses, the Python calls refuse too (ConfigError, a ValueError), instead of
    acting on a cut or reinterpreted value."""

    def test_a_nul_in_a_path_is_refused_not_cut_short(self):
        with self.assertRaises(ValueError) as cm:
            mambosim.validate(scenario("hover") + "\0ignored")
        self.assertIn("NUL", str(cm.exception))
        with tempfile.TemporaryDirectory() as d, self.assertRaises(ValueError):
            mambosim.run(scenario("hover"), overrides={"duration": 0.1}, out=os.path.join(d, "a\0b"))

    def test_empty_controller_and_out_are_refused_as_the_cli_refuses_them(self):
        with self.assertRaises(ValueError) as cm:
            mambosim.validate(scenario("hover"), controller="")
        self.assertEqual(cm.exception.file, "--controller")
        with self.assertRaises(ValueError) as cm:
            mambosim.run(scenario("hover"), overrides={"duration": 0.1}, out="")
        self.assertEqual(cm.exception.file, "--out")
        self.assertEqual(cli("run", scenario("hover"), "--controller", ""), 2)
        self.assertEqual(cli("run", scenario("hover"), "--out", ""), 2)

    def test_jobs_out_of_range_is_refused(self):
        sweep = os.path.join(SRC, "scenarios", "sweeps", "lqr_weights.yaml")
        with tempfile.TemporaryDirectory() as d:
            for jobs in (-1, 1025, 1.5, True, "2"):
                with self.assertRaises(ValueError, msg=repr(jobs)):
                    mambosim.sweep(sweep, out=os.path.join(d, "s"), jobs=jobs)
            self.assertFalse(os.path.exists(os.path.join(d, "s")))
        self.assertEqual(cli("sweep", sweep, "--jobs", "-1", "--dry-run"), 2)

    def test_an_override_key_with_an_equals_sign_is_refused(self):
        # {"duration=0.5": 1} would be --set duration=0.5=1: another key's value.
        with self.assertRaises(ValueError) as cm:
            mambosim.validate(scenario("hover"), overrides={"name=x": 1})
        self.assertIn("'='", str(cm.exception))
        with self.assertRaises(ValueError):
            mambosim.validate(scenario("hover"), overrides={"name": "a\0b"})


class LoadAndValidate(unittest.TestCase):
    def test_load_resolves_composition_and_overrides(self):
        s = mambosim.load(scenario("paper_lemniscate"), controller="tgelqr", overrides={"duration": 5.5})
        self.assertEqual((s.name, s.controller, s.vehicle, s.duration, s.control_period),
                         ("paper_lemniscate", "tgelqr", "mambo", 5.5, 0.005))
        self.assertIn("duration: 5.5", s.resolved_yaml())
        self.assertIsNone(mambosim.validate(scenario("paper_lemniscate")))

    def test_a_loaded_scenario_flies_as_its_path_does(self):
        s = mambosim.load(scenario("step_y"), controller="tgelqr", overrides={"duration": 2})
        a = mambosim.run(s)
        b = mambosim.run(scenario("step_y"), controller="tgelqr", overrides={"duration": 2})
        np.testing.assert_array_equal(bits(a.timeseries["y"]), bits(b.timeseries["y"]))
        with self.assertRaises(ValueError):
            mambosim.run(s, controller="pid")

    def test_override_values_become_yaml(self):
        self.assertEqual(mambosim._yaml_value([0.1, 2, True, None, "adams"]), "[0.1, 2, true, null, adams]")
        self.assertEqual(mambosim._yaml_value(np.array([1.5, -2.0])), "[1.5, -2.0]")
        # repr of a float is its shortest round-trip text: the same double when read back
        v = 0.1 + 0.2
        self.assertEqual(struct.pack("d", float(mambosim._yaml_value(v))), struct.pack("d", v))


if __name__ == "__main__":
    unittest.main(verbosity=2)
