"""The Python stepping API against the CLI: mambosim.Simulator flown at the position level with the
reference as setpoint is the built-in PID's run (the CLI's timeseries.csv, bit for bit); the
Gymnasium-style environment works without Gymnasium; VecSimulator's vehicles are lone Simulators;
the column table is the one the files are written with. Run by ctest with PYTHONPATH=<build>/python,
MAMBOSIM=<the executable>, MAMBOSIM_SOURCE_DIR=<the source tree>."""

import csv
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

import mambosim
import mambosim.envs

EXE = os.environ["MAMBOSIM"]
SRC = os.environ["MAMBOSIM_SOURCE_DIR"]


def scenario(name):
    return os.path.join(SRC, "scenarios", name + ".yaml")


def bits(a):
    return np.asarray(a, dtype=np.float64).view(np.uint64)


class SteppingMatchesCli(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mambosim_stepping_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_position_level_on_the_reference_is_the_pid_run(self):
        for name in ("step_x", "hardware_like"):
            with self.subTest(scenario=name):
                # GIVEN the CLI's PID run
                out = os.path.join(self.dir, name)
                subprocess.run([EXE, "run", scenario(name), "--controller", "pid", "--set", "duration=3", "--out", out,
                                "--quiet"], check=True)
                want = mambosim.read_timeseries(out)
                # WHEN the same scenario is stepped with the reference position and yaw as setpoints
                sim = mambosim.Simulator(scenario(name), level="position", controller="pid",
                                         overrides={"duration": 3})
                # (a command at each logged instant t_0 ... t_N: the last is logged, not flown)
                obs = sim.reset()
                xs = []
                while not obs["done"]:
                    xs.append(obs["state"][:3])
                    ref = obs["reference"]
                    obs = sim.step([ref[0], ref[1], ref[2], ref[9]])
                # THEN every position is the CLI's to the bit
                self.assertEqual(obs["status"], "completed")
                xs = np.array(xs)
                self.assertEqual(len(xs), len(want["x"]))
                for i, c in enumerate(("x", "y", "z")):
                    np.testing.assert_array_equal(bits(xs[:, i]), bits(want[c]), err_msg=c)

    def test_step_after_the_end_is_an_error(self):
        sim = mambosim.Simulator(scenario("hover"), level="wrench", overrides={"duration": 0.01})
        obs = sim.reset()
        hover = [0.063 * 9.81, 0.0, 0.0, 0.0]
        while not obs["done"]:
            obs = sim.step(hover)
        with self.assertRaises(RuntimeError):
            sim.step(hover)
        with self.assertRaises(ValueError):
            sim.reset() and sim.step([1.0, 2.0])
        with self.assertRaises(ValueError):
            mambosim.Simulator(scenario("hover"), level="jetpack")

    def test_reset_with_a_seed_reseeds_the_noise(self):
        sim = mambosim.Simulator(scenario("hardware_like"), level="position", overrides={"duration": 0.2})

        def fly(seed):
            obs = sim.reset(seed)
            est = []
            while not obs["done"]:
                r = obs["reference"]
                obs = sim.step([r[0], r[1], r[2], r[9]])
                est.append(obs["estimate"])
            return np.array(est)

        a, b, c = fly(1), fly(2), fly(1)
        np.testing.assert_array_equal(bits(a), bits(c))
        self.assertFalse(np.array_equal(a, b))


class Environment(unittest.TestCase):
    def test_gymnasium_conventions_without_gymnasium(self):
        env = mambosim.envs.MamboEnv(scenario("hover"), level="attitude", overrides={"duration": 0.5})
        obs, info = env.reset(seed=3)
        self.assertEqual(obs.shape, env.observation_space.shape)
        self.assertEqual(env.action_space.shape, (4,))
        self.assertTrue(env.observation_space.contains(obs))
        hover = np.array([0.063 * 9.81, 0.0, 0.0, 0.0])
        steps, total = 0, 0.0
        terminated = truncated = False
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(hover)
            total += reward
            steps += 1
        self.assertTrue(truncated and not terminated)
        self.assertEqual(steps, 101)  # 0.5 s at 200 Hz: a command at each of t_0 ... t_100
        self.assertLess(-total / steps, 0.05)  # an open-loop hover thrust stays near the setpoint for 0.5 s
        a = env.action_space.sample()
        self.assertTrue(env.action_space.contains(a))

    def test_a_crash_terminates(self):
        env = mambosim.envs.MamboEnv(scenario("hover"), level="wrench")
        env.reset()
        terminated = truncated = False
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step([0.0, 0.0, 0.0, 0.0])  # motors off: it falls
        self.assertTrue(terminated)
        self.assertEqual(info["status"], "crashed")


    def test_a_landing_at_the_end_truncates(self):
        # GIVEN the take-off scenario (ground contact on) with its motors off: it rests on the ground
        env = mambosim.envs.MamboEnv(scenario("takeoff_lemniscate"), level="wrench", overrides={"duration": 4})
        env.reset()
        terminated = truncated = False
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step([0.0, 0.0, 0.0, 0.0])
        # THEN the episode ran to its end, landed: truncated, as mambosim.ran_to_end says
        self.assertEqual(info["status"], "landed")
        self.assertTrue(truncated and not terminated)

    def test_ran_to_end_is_the_libraries_rule(self):
        # The full duration: completed, or landed (sim/status.h RanToEnd); every other status, and
        # a name that is none, did not.
        self.assertTrue(mambosim.ran_to_end("completed"))
        self.assertTrue(mambosim.ran_to_end("landed"))
        for status in ("diverged", "crashed", "integrator_failed", "controller_failed", "config_error", "io_error",
                       "error", "", "Completed", "completed ", "bogus"):
            self.assertFalse(mambosim.ran_to_end(status), status)
        with self.assertRaises(TypeError):
            mambosim.ran_to_end(None)


class Vectorised(unittest.TestCase):
    def test_each_vehicle_is_a_lone_simulator(self):
        n = 6
        vec = mambosim.VecSimulator(scenario("hardware_like"), n, seed=40, level="position", threads=2,
                                    overrides={"duration": 0.1})
        obs = vec.reset()
        self.assertEqual(obs.shape, (n, mambosim.OBSERVATION_SIZE))
        lone = [mambosim.Simulator(scenario("hardware_like"), seed=None, level="position",
                                   overrides={"duration": 0.1}) for _ in range(n)]
        # Lone simulators seeded as VecSimulator seeds vehicle i: seed + i.
        lone_obs = [s.reset(40 + i) for i, s in enumerate(lone)]
        for i in range(n):
            np.testing.assert_array_equal(bits(obs[i, :13]), bits(lone_obs[i]["estimate"]))
        done = np.zeros(n, bool)
        while not done.all():
            actions = np.column_stack([obs[:, 13:16], obs[:, 22]])
            obs, reward, terminated, truncated = vec.step(actions)
            for i in range(n):
                if not lone_obs[i]["done"]:
                    lone_obs[i] = lone[i].step(actions[i])
                np.testing.assert_array_equal(bits(obs[i, :13]), bits(lone_obs[i]["estimate"]))
                np.testing.assert_array_equal(bits(obs[i, 13:]), bits(lone_obs[i]["reference"]))
            done = terminated | truncated
        self.assertTrue(truncated.all())
        self.assertEqual(vec.states().shape, (n, mambosim.STATE_SIZE))
        with self.assertRaises(ValueError):
            vec.step(np.zeros((n + 1, 4)))


class Batched(unittest.TestCase):
    """VecSimulator(integrator="rk4"): the batched nominal plant (C++ tests pin its accuracy)."""

    def test_rk4_flies_the_lemniscate_as_cvode_does(self):
        n = 4
        runs = {}
        for integrator in ("cvode", "rk4"):
            vec = mambosim.VecSimulator(scenario("paper_lemniscate"), n, level="position", threads=2,
                                        integrator=integrator, overrides={"duration": 2.0})
            self.assertEqual(vec.integrator, integrator)
            obs = vec.reset()
            done = np.zeros(n, bool)
            while not done.all():
                obs, reward, terminated, truncated = vec.step(np.column_stack([obs[:, 13:16], obs[:, 22]]))
                done = terminated | truncated
            self.assertTrue(truncated.all())
            self.assertFalse(terminated.any())
            runs[integrator] = vec.states()
        # Within 0.1 mm of CVODE at the shipped tolerances after 2 s (CVODE's own error dominates).
        self.assertLess(np.abs(runs["rk4"][:, :3] - runs["cvode"][:, :3]).max(), 1e-4)
        self.assertNotEqual(runs["rk4"][0, 0], runs["cvode"][0, 0])  # a different integrator

    def test_what_it_cannot_fly_is_refused(self):
        with self.assertRaises(ValueError) as e:
            mambosim.VecSimulator(scenario("hardware_like"), 4, integrator="rk4")
        self.assertIn("estimator.type", str(e.exception))
        with self.assertRaises(ValueError) as e:
            mambosim.VecSimulator(scenario("hover"), 4, integrator="euler")
        self.assertIn("cvode, rk4", str(e.exception))
        with self.assertRaises(ValueError):
            mambosim.VecSimulator(scenario("hover"), 4, integrator="rk4", substeps=0)
        with self.assertRaises(ValueError):
            mambosim.VecSimulator(scenario("hover"), 4, substeps=2)  # CVODE chooses its own steps
        vec = mambosim.VecSimulator(scenario("hover"), 4, integrator="rk4", substeps=2)
        self.assertEqual(vec.reset().shape, (4, mambosim.OBSERVATION_SIZE))


class ColumnTable(unittest.TestCase):
    def test_the_table_names_every_written_column(self):
        self.assertEqual(list(mambosim.TIMESERIES_TABLE)[:len(mambosim.TIMESERIES_COLUMNS)],
                         list(mambosim.TIMESERIES_COLUMNS))
        self.assertEqual(mambosim.TIMESERIES_TABLE["z"][0], "m")
        self.assertEqual(mambosim.TIMESERIES_TABLE["wind_x"][2], "wind")
        self.assertEqual(mambosim.TIMESERIES_TABLE["baro_alt"][2], "estimation")

    def test_reader_refuses_a_column_of_another_version(self):
        path = os.path.join(tempfile.mkdtemp(prefix="mambosim_cols_"), "timeseries.csv")
        with open(path, "w", newline="") as f:
            csv.writer(f).writerows([["t", "w1"], [0.0, 1.0]])
        with self.assertRaises(ValueError) as e:
            mambosim.read_timeseries(path)
        self.assertIn("w1", str(e.exception))
        shutil.rmtree(os.path.dirname(path))


if __name__ == "__main__":
    unittest.main()
