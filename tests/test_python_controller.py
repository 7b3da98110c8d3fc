"""Controllers written in Python (docs/plugins.md): the geometric controller of
examples/python_controller flies the same runs, bit for bit, as the C and C++ plugins flown by the
CLI and the Python API;
parameters reach it; a sweep in worker processes gives the serial run's summary.csv byte for byte;
regress and tune take it; a controller that raises or returns garbage ends its run
controller_failed with the traceback, the interpreter and the other runs intact. Run by ctest with
PYTHONPATH=<build dir>/python, MAMBOSIM=<the executable>, MAMBOSIM_SOURCE_DIR, MAMBOSIM_PLUGIN_DIR."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

import mambosim

EXE = os.environ["MAMBOSIM"]
SRC = os.environ["MAMBOSIM_SOURCE_DIR"]
PLUGINS = os.environ["MAMBOSIM_PLUGIN_DIR"]
sys.path.insert(0, os.path.join(SRC, "examples", "python_controller"))
from geometric import Geometric  # noqa: E402


def scenario(name):
    return os.path.join(SRC, "scenarios", name + ".yaml")


def plugin_controller_file(folder, params=None, which="c"):
    """A controller file naming the C (or C++) plugin built by the tests (libgeometric_c.so)."""
    path = os.path.join(folder, f"geometric_{which}.yaml")
    gains = {"position_omega": 2.0, "position_zeta": 0.9, "attitude_omega": 20.0, "attitude_zeta": 0.8}
    gains.update(params or {})
    with open(path, "w") as f:
        f.write(f"type: plugin\nlibrary: {os.path.join(PLUGINS, f'libgeometric_{which}.so')}\nname: geometric_{which}\n")
        f.write("params: {" + ", ".join(f"{k}: {v!r}" for k, v in gains.items()) + "}\n")
    return path


def cli(*args):
    r = subprocess.run([EXE, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return r.returncode, r.stdout + r.stderr


class Raising:
    """Raises from step after 0.5 s."""

    def __init__(self, model, control_period):
        self.weight = model.mass * model.gravity

    def step(self, t, estimate, reference):
        if t >= 0.5:
            return self.helper(t)
        return (self.weight, 0.0, 0.0, 0.0)

    def helper(self, t):
        raise ZeroDivisionError(f"the observer's gain matrix is singular at t = {t}")


class Garbage:
    """Returns three numbers instead of four."""

    def __init__(self, model, control_period):
        pass

    def step(self, t, estimate, reference):
        return (1.0, 2.0, 3.0)


class NotANumber:
    def __init__(self, model, control_period):
        self.weight = model.mass * model.gravity

    def step(self, t, estimate, reference):
        return (float("nan") if t >= 0.5 else self.weight, 0.0, 0.0, 0.0)


class Hostile:
    """Geometric until t = 0.5 s, then by `mode`: 0 flies on, 1 raises, 2 NaN, 3 three numbers, 4 a str."""

    def __init__(self, model, control_period, mode=0.0):
        self.mode = int(mode)
        self.geometric = Geometric(model, control_period)

    def step(self, t, estimate, reference):
        u = self.geometric.step(t, estimate, reference)
        if t < 0.5 or self.mode == 0:
            return u
        if self.mode == 1:
            raise ZeroDivisionError(f"mode 1 at t = {t}")
        if self.mode == 2:
            return (float("nan"), 0.0, 0.0, 0.0)
        if self.mode == 3:
            return (1.0, 2.0, 3.0)
        return ("1", "2", "3", "4")


class Recording:
    """Keeps what it was given: views (read-only, refilled in place), reset and allocation calls."""

    def __init__(self, model, control_period, gain=1.0):
        self.model, self.control_period, self.gain = model, control_period, gain
        self.resets, self.allocations, self.steps = 0, 0, 0
        self.first_estimate = None
        self.saturated = False
        self.geometric = Geometric(model, control_period)

    def reset(self):
        self.resets += 1

    def step(self, t, estimate, reference):
        if self.first_estimate is None:
            self.first_estimate = estimate.p_I
            self.first_copy = estimate.p_I.copy()
        self.steps += 1
        return self.geometric.step(t, estimate, reference)

    def allocated(self, allocation):
        self.allocations += 1
        self.saturated = self.saturated or allocation.saturated
        assert allocation.motor_cmd.shape == (4,)


class SensorRecording:
    """A flight code in name only (inputs = "sensors"): copies every reading it is given and flies
    the geometric controller on the built-in estimate, as the estimate controller would."""

    inputs = "sensors"
    name = "sensor_recording"

    def __init__(self, model, control_period, attitude_omega=20.0):
        self.suite = model.sensors
        self.geometric = Geometric(model, control_period, attitude_omega=attitude_omega)
        self.rows = []
        self.view = None

    def step(self, t, estimate, reference, sensors):
        if self.view is None:
            self.view = sensors.gyro_B
        self.rows.append(np.concatenate([sensors.gyro_B, sensors.accel_B, [float(sensors.sonar_range)],
                                         [float(bool(sensors.sonar_valid))], sensors.flow_B,
                                         [float(bool(sensors.flow_valid))], [float(sensors.baro_altitude)],
                                         [float(bool(sensors.gyro_fresh)), float(bool(sensors.sonar_fresh))]]))
        return self.geometric.step(t, estimate, reference)


class PythonControllerTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mambosim_pyctl_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_the_c_and_cpp_plugins_and_python_fly_the_same_run_bit_for_bit(self):
        for name in ("paper_lemniscate", "hardware_like_indoor"):
            # GIVEN the C and C++ plugins flown by the CLI, the C plugin by the Python API, and the
            # same controller in Python by mambosim.run
            outs = {}
            for which in ("c", "cpp"):
                outs[which] = os.path.join(self.dir, f"{name}-{which}")
                rc, text = cli("run", scenario(name), "--controller", plugin_controller_file(self.dir, which=which),
                               "--out", outs[which])
                self.assertEqual(rc, 0, text)
            api = mambosim.run(scenario(name), controller=plugin_controller_file(self.dir),
                               out=os.path.join(self.dir, name + "-api"))
            r = mambosim.run(scenario(name), controller=Geometric, out=os.path.join(self.dir, name + "-py"))
            # THEN the four time series are byte-identical, the metrics equal
            self.assertEqual(r.status, "completed", r.message)
            with open(os.path.join(outs["c"], "timeseries.csv"), "rb") as f:
                expected = f.read()
            for out in (outs["cpp"], api.out, r.out):
                with open(os.path.join(out, "timeseries.csv"), "rb") as f:
                    self.assertEqual(f.read(), expected, f"{name}: {out}")
            with open(os.path.join(outs["c"], "metrics.json")) as f:
                c_metrics = json.load(f)
            self.assertEqual(r.metrics["rmse_position_3d_m"], c_metrics["rmse_position_3d_m"])
            self.assertEqual(api.metrics["rmse_position_3d_m"], c_metrics["rmse_position_3d_m"])
            self.assertEqual(r.metrics["controller"], "geometric_py")  # Geometric.name
            self.assertIn("type: geometric_py", r.resolved_yaml)

    def test_the_altitude_integrator_is_the_c_plugins_bit_for_bit(self):
        # GIVEN hardware_like_indoor (a heavier plant, weaker rotors) and the integrator on
        over = {"duration": 8}
        rc, text = cli("run", scenario("hardware_like_indoor"), "--controller",
                       plugin_controller_file(self.dir, {"altitude_ki": 4.0}), "--set", "duration=8",
                       "--out", os.path.join(self.dir, "ki-c"))
        self.assertEqual(rc, 0, text)
        r = mambosim.run(scenario("hardware_like_indoor"), controller=Geometric,
                         controller_params={"altitude_ki": 4.0}, overrides=over, out=os.path.join(self.dir, "ki-py"))
        # THEN the Python class and the C plugin write the same time series
        with open(os.path.join(self.dir, "ki-c", "timeseries.csv"), "rb") as f, \
                open(os.path.join(r.out, "timeseries.csv"), "rb") as g:
            self.assertEqual(f.read(), g.read())

    def test_parameters_reach_the_factory_and_change_the_flight(self):
        slow = mambosim.run(scenario("paper_lemniscate"), controller=Geometric,
                            controller_params={"position_omega": 1.0}, overrides={"duration": 5})
        rc, text = cli("run", scenario("paper_lemniscate"), "--controller",
                       plugin_controller_file(self.dir, {"position_omega": 1.0}), "--set", "duration=5",
                       "--out", os.path.join(self.dir, "slow-c"))
        self.assertEqual(rc, 0, text)
        with open(os.path.join(self.dir, "slow-c", "metrics.json")) as f:
            self.assertEqual(slow.metrics["rmse_position_3d_m"], json.load(f)["rmse_position_3d_m"])
        fast = mambosim.run(scenario("paper_lemniscate"), controller=Geometric, overrides={"duration": 5})
        self.assertNotEqual(slow.metrics["rmse_position_3d_m"], fast.metrics["rmse_position_3d_m"])
        # An override of a parameter, as for any controller
        again = mambosim.run(scenario("paper_lemniscate"), controller=Geometric,
                             overrides={"duration": 5, "controller.params.position_omega": 1.0})
        self.assertEqual(again.metrics["rmse_position_3d_m"], slow.metrics["rmse_position_3d_m"])

    def test_a_flight_code_gets_the_readings_the_estimator_consumed_and_flies_the_estimate_run(self):
        # GIVEN hardware_like_indoor (onboard sensors and the Simulink estimator) and a Python
        # controller on the raw sensors that records them and forwards the built-in estimate into
        # the geometric controller
        holder = {}

        def factory(model, control_period, **params):
            holder["c"] = SensorRecording(model, control_period, **params)
            return holder["c"]
        over = {"duration": 6}
        r = mambosim.run(scenario("hardware_like_indoor"), controller=factory, overrides=over,
                         out=os.path.join(self.dir, "sensors"))
        self.assertEqual(r.status, "completed", r.message)
        c = holder["c"]
        # THEN it was told of the suite
        self.assertEqual((c.suite.gyro_rate, c.suite.sonar_rate, c.suite.flow_rate, c.suite.baro_rate,
                          c.suite.mocap_rate), (200.0, 25.0, 60.0, 50.0, 0.0))
        # AND it got, at every instant, the bits of the readings the engine logged as consumed
        ts = mambosim.read_timeseries(r.out)
        got = np.array(c.rows)
        logged = np.column_stack([ts[k] for k in ("gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z",
                                                  "sonar_range", "sonar_valid", "flow_x", "flow_y", "flow_valid",
                                                  "baro_alt")])
        self.assertEqual(got.shape[0], logged.shape[0])
        self.assertTrue(np.array_equal(got[:, :12].view(np.uint64), logged.view(np.uint64)))
        self.assertGreater(got[:, 12].sum(), 1000)          # the gyro, fresh at 200 Hz
        self.assertLess(abs(got[:, 13].sum() - 150), 3)     # the sonar, fresh at 25 Hz
        self.assertGreater((got[:, 7] == 0).sum(), 0)       # a lost echo among them
        # AND its views are read-only and refilled in place
        self.assertFalse(c.view.flags.writeable)
        self.assertTrue(np.array_equal(c.view, got[-1, :3]))
        # AND forwarding the estimate, it flew the estimate controller's run, byte for byte
        e = mambosim.run(scenario("hardware_like_indoor"), controller=Geometric, overrides=over,
                         out=os.path.join(self.dir, "estimate"))
        with open(os.path.join(r.out, "timeseries.csv"), "rb") as f, \
                open(os.path.join(e.out, "timeseries.csv"), "rb") as g:
            self.assertEqual(f.read(), g.read())

    def test_a_flight_code_without_onboard_sensors_is_refused_naming_the_key(self):
        # GIVEN step_x, which flies on the truth THEN a controller on the raw sensors is refused
        with self.assertRaises(mambosim.ConfigError) as e:
            mambosim.run(scenario("step_x"), controller=SensorRecording)
        self.assertIn("controller", str(e.exception))
        self.assertIn("estimator.type is truth", str(e.exception))

        class Bogus:
            inputs = "raw"

            def __init__(self, model, control_period):
                pass

            def step(self, t, estimate, reference):
                return (0.0, 0.0, 0.0, 0.0)
        with self.assertRaises(mambosim.ConfigError) as e:
            mambosim.run(scenario("hardware_like_indoor"), controller=Bogus)
        self.assertIn('inputs: expected "estimate" or "sensors"', str(e.exception))

    def test_inputs_are_read_only_views_and_reset_allocated_are_called(self):
        holder = {}

        def factory(model, control_period, **params):
            holder["c"] = Recording(model, control_period, **params)
            return holder["c"]
        r = mambosim.run(scenario("step_x"), controller=factory, overrides={"duration": 2})
        self.assertEqual(r.status, "completed", r.message)
        c = holder["c"]
        self.assertEqual(c.steps, 401)
        self.assertEqual(c.allocations, 401)
        self.assertGreaterEqual(c.resets, 1)
        self.assertEqual(c.control_period, 0.005)
        self.assertAlmostEqual(c.model.mass, 0.063, places=12)
        self.assertEqual(c.model.inertia.shape, (3, 3))
        # The estimate is one view refilled in place: what was seen at t = 0 is gone, not copied
        self.assertFalse(c.first_estimate.flags.writeable)
        self.assertFalse(np.array_equal(c.first_estimate, c.first_copy))
        with self.assertRaises(ValueError):
            c.first_estimate[0] = 1.0

    def test_an_instance_flies_and_is_reset_each_run(self):
        model = None

        def capture(m, ts):
            nonlocal model
            model = m
            return Geometric(m, ts)
        mambosim.run(scenario("hover"), controller=capture, overrides={"duration": 1})
        inst = Recording(model, 0.005)
        a = mambosim.run(scenario("hover"), controller=inst, overrides={"duration": 1})
        b = mambosim.run(scenario("hover"), controller=inst, overrides={"duration": 1})
        self.assertEqual(a.metrics["rmse_position_3d_m"], b.metrics["rmse_position_3d_m"])
        self.assertEqual(inst.resets, 2)

    def test_a_raising_controller_ends_its_run_with_the_traceback(self):
        r = mambosim.run(scenario("step_x"), controller=Raising, overrides={"duration": 2},
                         out=os.path.join(self.dir, "raising"))
        self.assertEqual(r.status, "controller_failed")
        self.assertIn("t = 0.5000 s", r.message)
        self.assertIn("Traceback (most recent call last)", r.message)
        self.assertIn("in helper", r.message)
        self.assertIn("ZeroDivisionError: the observer's gain matrix is singular at t = 0.5", r.message)
        with open(os.path.join(self.dir, "raising", "metrics.json")) as f:
            self.assertEqual(json.load(f)["message"], r.message)
        self.assertEqual(len(r.timeseries["t"]), 100)  # 0 … 0.495 s, then the failure
        # The interpreter carries on: the next run flies
        self.assertEqual(mambosim.run(scenario("hover"), controller=Geometric, overrides={"duration": 1}).status,
                         "completed")

    def test_garbage_and_nan_commands_end_the_run(self):
        g = mambosim.run(scenario("hover"), controller=Garbage, overrides={"duration": 1})
        self.assertEqual(g.status, "controller_failed")
        self.assertIn("step() must return 4 numbers", g.message)
        self.assertIn("(1.0, 2.0, 3.0)", g.message)
        n = mambosim.run(scenario("hover"), controller=NotANumber, overrides={"duration": 1})
        self.assertEqual(n.status, "controller_failed")
        self.assertIn("non-finite controller output", n.message)

    def test_a_controller_at_the_attitude_level_flies_on_the_inner_loops(self):
        class LevelHover:
            command_level = "attitude"

            def __init__(self, model, control_period):
                self.weight = model.mass * model.gravity

            def step(self, t, estimate, reference):
                return (self.weight, 0.0, 0.0, 0.0)  # thrust m g, level, yaw 0
        r = mambosim.run(scenario("hover"), controller=LevelHover, overrides={"duration": 3})
        self.assertEqual(r.status, "completed", r.message)
        drift = np.hypot(np.hypot(r.timeseries["x"][-1] - r.timeseries["x"][0],
                                  r.timeseries["y"][-1] - r.timeseries["y"][0]),
                         r.timeseries["z"][-1] - r.timeseries["z"][0])
        self.assertLess(drift, 1e-6)  # m: on the reference, thrust = weight, level: nothing moves it

        class BadLevel(LevelHover):
            command_level = "sideways"
        with self.assertRaises(mambosim.ConfigError) as e:
            mambosim.run(scenario("hover"), controller=BadLevel)
        self.assertIn("command_level", str(e.exception))

    def test_a_step_past_the_controller_timeout_ends_the_run(self):
        class Sleeper:
            def __init__(self, model, control_period):
                self.weight, self.slept = model.mass * model.gravity, False

            def reset(self):
                self.slept = False

            def step(self, t, estimate, reference):
                if t >= 0.5 and not self.slept:
                    time.sleep(0.3)
                    self.slept = True
                return (self.weight, 0.0, 0.0, 0.0)
        r = mambosim.run(scenario("hover"), controller=Sleeper, overrides={"duration": 1, "controller.timeout": 0.1})
        self.assertEqual(r.status, "controller_failed")
        self.assertIn("over the timeout of 0.1 s", r.message)
        self.assertEqual(mambosim.run(scenario("hover"), controller=Sleeper, overrides={"duration": 1}).status,
                         "completed")

    def test_a_factory_that_fails_is_a_configuration_error(self):
        def broken(model, control_period):
            raise ValueError("kp must be positive")
        with self.assertRaises(mambosim.ConfigError) as e:
            mambosim.run(scenario("hover"), controller=broken)
        self.assertIn("kp must be positive", str(e.exception))
        with self.assertRaises(mambosim.ConfigError) as e:
            mambosim.run(scenario("hover"), controller=Geometric, controller_params={"position_omgea": 1.0})
        self.assertIn("position_omgea", str(e.exception))

    def test_a_class_without_model_and_control_period_is_refused_before_it_flies(self):
        # GIVEN a controller class whose constructor takes no (model, control_period)
        class NoArguments:
            def step(self, t, estimate, reference):
                return (0.0, 0.0, 0.0, 0.0)
        out = os.path.join(self.dir, "no_arguments")
        # WHEN it is flown as a factory THEN the error says how it is called and what to do
        with self.assertRaisesRegex(TypeError, r"NoArguments\(\): mambosim calls it once per run as "
                                    r"NoArguments\(model, control_period, \*\*params\).*controller=NoArguments\(\)"):
            mambosim.run(scenario("hover"), controller=NoArguments, out=out)
        self.assertFalse(os.path.exists(out), "a refused controller left an output directory")
        # AND an instance of it flies (a zero wrench: the vehicle falls, but the run is flown)
        r = mambosim.run(scenario("hover"), controller=NoArguments(), out=out)
        self.assertGreater(r.metrics["simulated_time_s"], 0.0)

    def test_hostile_controllers_in_a_sweep_end_their_runs_and_spare_the_others(self):
        # GIVEN a sweep over a controller that flies well (mode 0), raises (1), returns NaN (2),
        # returns three numbers (3), or a string (4), flown in two worker processes
        path = os.path.join(self.dir, "hostile.yaml")
        with open(path, "w") as f:
            f.write(f"name: hostile\nscenario: {scenario('step_x')}\noverrides: {{duration: 2}}\n"
                    "grid:\n  controller.params.mode: [0, 1, 2, 3, 4, 0]\n")
        s = mambosim.sweep(path, out=os.path.join(self.dir, "hostile"), jobs=2, controller=Hostile)
        # THEN each hostile run is controller_failed with what went wrong, the good ones complete
        self.assertEqual(list(s.summary["status"]), ["completed", "controller_failed", "controller_failed",
                                                     "controller_failed", "controller_failed", "completed"])
        messages = s.summary["message"]
        self.assertIn("ZeroDivisionError: mode 1 at t = 0.5", messages[1])
        self.assertIn("Traceback (most recent call last)", messages[1])
        self.assertIn("non-finite controller output", messages[2])
        self.assertIn("step() must return 4 numbers", messages[3])
        self.assertIn("(1.0, 2.0, 3.0)", messages[3])
        self.assertIn("step() must return 4 numbers", messages[4])
        self.assertEqual(s.summary["rmse_position_3d_m"][0], s.summary["rmse_position_3d_m"][5])
        # AND the same sweep serially, in this process, gives the same summary.csv byte for byte
        serial = mambosim.sweep(path, out=os.path.join(self.dir, "hostile-serial"), jobs=1, controller=Hostile)
        with open(os.path.join(s.out, "summary.csv"), "rb") as a, open(os.path.join(serial.out, "summary.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def seeds_sweep(self, controller_file):
        seeds = ", ".join(str(i) for i in range(1, 21))
        path = os.path.join(self.dir, "seeds.yaml")
        with open(path, "w") as f:
            f.write(f"name: seeds\nscenario: {scenario('hardware_like_indoor')}\ncontroller: {controller_file}\n"
                    f"grid:\n  zip:\n    estimator.seed: [{seeds}]\n    wind.dryden.seed: [{seeds}]\n")
        return path

    def test_a_sweep_in_worker_processes_is_the_serial_sweep_and_the_c_plugins(self):
        # GIVEN a 20-seed sweep flown by the C plugin through the CLI
        # (attitude_omega 10: the estimator's noise needs a softer attitude loop than the default 20)
        sweep = self.seeds_sweep(plugin_controller_file(self.dir, {"attitude_omega": 10.0}))
        rc, text = cli("sweep", sweep, "--out", os.path.join(self.dir, "c"), "--jobs", "2")
        self.assertEqual(rc, 0, text)
        # WHEN the Python controller flies it serially and in two worker processes
        gains = {"attitude_omega": 10.0}
        serial = mambosim.sweep(sweep, out=os.path.join(self.dir, "serial"), jobs=1, controller=Geometric,
                                controller_params=gains)
        parallel = mambosim.sweep(sweep, out=os.path.join(self.dir, "parallel"), jobs=2, controller=Geometric,
                                  controller_params=gains)
        # THEN the two summaries are the same bytes, and every metric is the C plugin's
        self.assertEqual(serial.completed, 20)
        self.assertEqual(parallel.completed, 20)
        with open(os.path.join(self.dir, "serial", "summary.csv"), "rb") as a, \
                open(os.path.join(self.dir, "parallel", "summary.csv"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        with open(os.path.join(self.dir, "c", "summary.csv")) as f:
            header = f.readline().strip().split(",")
            rows = [line.strip().split(",") for line in f]
        col = header.index("rmse_position_3d_m")
        np.testing.assert_array_equal(serial.summary["rmse_position_3d_m"], np.array([float(r[col]) for r in rows]))
        self.assertFalse([d for d in os.listdir(self.dir) if "-shards-" in d], "shard directories left behind")

    def test_regress_and_tune_take_a_python_controller(self):
        name = mambosim.register_controller(Geometric)
        self.assertEqual(name, "geometric_py")
        controller = os.path.join(self.dir, "geometric_py.yaml")
        with open(controller, "w") as f:
            f.write("type: geometric_py\nparams: {position_omega: 2.0}\n")
        os.makedirs(os.path.join(self.dir, "baselines"))
        baseline = os.path.join(self.dir, "baselines", "geometric_py.yaml")
        with open(baseline, "w") as f:
            f.write(f"scenario: {scenario('step_x')}\ncontroller: {controller}\noverrides: {{duration: 3}}\n"
                    "metrics:\n  rmse_position_3d_m: {value: 0.0, rel_tol: 1.0e-3}\n")
        self.assertTrue(mambosim.regress(baseline, update=True)[0]["updated"])
        self.assertTrue(mambosim.regress(baseline)[0]["pass"])
        with open(controller, "w") as f:
            f.write("type: geometric_py\nparams: {position_omega: 3.0}\n")
        result = mambosim.regress(baseline)[0]
        self.assertFalse(result["pass"])
        # tune: one parameter of the Python controller over a 2-run random sweep
        sweep = os.path.join(self.dir, "tune_sweep.yaml")
        with open(sweep, "w") as f:
            f.write(f"name: pysweep\nscenario: {scenario('step_x')}\ncontroller: {controller}\n"
                    "overrides: {duration: 3}\n"
                    "random:\n  samples: 2\n  seed: 1\n  parameters:\n"
                    "    vehicle.mass: {scale: {normal: [1, 0.05]}}\n")
        tune = os.path.join(self.dir, "tune.yaml")
        with open(tune, "w") as f:
            f.write(f"name: py\nsweep: {sweep}\n"
                    "parameters:\n  controller.params.position_omega: {min: 1.0, max: 4.0, initial: 3.0}\n"
                    "objective: {metric: rmse_position_3d_m, statistic: mean, failure_value: 10}\n"
                    "optimizer: {algorithm: neldermead, max_evaluations: 6}\n"
                    "held_out: {seed: 5, samples: 2}\n")
        t = mambosim.tune(tune, out=os.path.join(self.dir, "tune"), jobs=1)
        values = [e["value"]["objective"] for e in t["history"]]
        self.assertEqual(len(values), 6)
        self.assertLess(min(values), values[0])


if __name__ == "__main__":
    unittest.main(verbosity=2)
