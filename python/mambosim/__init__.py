"""mambosim from Python: load, validate and fly Parrot Mambo scenarios, run parameter sweeps.

The same library calls as the command line (`mambosim run`, `validate`, `sweep`), so every number
is the CLI's:

    import mambosim
    r = mambosim.run("scenarios/paper_lemniscate.yaml", controller="tgelqr",
                     overrides={"duration": 10, "sensor.position_noise": 0.001})
    r.metrics["rmse_position_3d_m"]         # metrics.json, as a dict
    r.timeseries["x"], r.timeseries["ref_x"]  # timeseries.csv, one NumPy array per column

Overrides are `--set KEY=VALUE`: dotted keys, values as Python numbers, booleans, strings (YAML
text), lists or None. Bad input raises `ConfigError`, which names the file, line and key.
"""

import csv
import json
import math
import os

from . import _mambosim

__all__ = ["ConfigError", "Scenario", "RunResult", "SweepResult", "load", "validate", "run", "sweep",
           "read_timeseries", "TIMESERIES_COLUMNS", "TIMESERIES_TABLE",
           "Simulator", "VecSimulator", "COMMAND_LEVELS"]


class ConfigError(ValueError):
    """Bad configuration or option: `file` (a path, or "--set KEY=VALUE", "--controller", ...),
    `line` (1-based; 0 when there is none), `key` (the dotted key path; "" when there is none)."""

    def __init__(self, message, file="", line=0, key=""):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.key = key


TIMESERIES_COLUMNS = tuple(_mambosim.timeseries_columns())
# The column table (docs/timeseries-columns.md): {column: (unit, meaning, group)}, every group's columns.
TIMESERIES_TABLE = {c: (f["unit"], f["meaning"], f["group"])
                    for f in _mambosim.timeseries_fields() for c in f["columns"]}


def _yaml_value(value):
    """A Python value as the YAML text `--set KEY=VALUE` takes."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)  # shortest round-trip: the same double when read back
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    if hasattr(value, "tolist"):  # NumPy scalars and arrays
        return _yaml_value(value.tolist())
    raise TypeError(f"override value {value!r}: expected a number, bool, str, list or None")


def _override_list(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    return [str(o) for o in overrides]  # already "KEY=VALUE" strings


class Scenario:
    """A loaded, validated scenario (after composition, overrides and defaults)."""

    def __init__(self, config):
        self._config = config

    name = property(lambda self: self._config.name)
    source_file = property(lambda self: self._config.source_file)
    controller = property(lambda self: self._config.controller)
    vehicle = property(lambda self: self._config.vehicle)
    duration = property(lambda self: self._config.duration, doc="s")
    control_period = property(lambda self: self._config.control_period, doc="s")

    def resolved_yaml(self):
        """resolved.yaml's text: running it reproduces this scenario bit for bit."""
        return self._config.resolved_yaml()

    def __repr__(self):
        return f"Scenario({self.name!r}, controller={self.controller!r}, duration={self.duration})"


def load(scenario, controller=None, overrides=None):
    """Load and validate a scenario file, as `mambosim validate`; raises ConfigError."""
    return Scenario(_mambosim.load(os.fspath(scenario), controller or "", _override_list(overrides)))


def validate(scenario, controller=None, overrides=None):
    """Check a scenario without flying it; returns None or raises ConfigError."""
    load(scenario, controller, overrides)


class RunResult:
    """One flight: `status`, `message`, `metrics` (metrics.json as a dict), `timeseries`
    (timeseries.csv as {column: NumPy array}), `resolved_yaml`, and `out` (the directory, if any)."""

    def __init__(self, raw, out):
        self.status = raw["status"]
        self.message = raw["message"]
        self.metrics = json.loads(raw["metrics_json"])
        # None when the run wrote timeseries.npy (output.format: npy): the same doubles, read back.
        self.timeseries = dict(raw["timeseries"]) if raw["timeseries"] is not None else read_timeseries(out)
        self.resolved_yaml = raw["resolved_yaml"]
        self.out = out

    @property
    def completed(self):
        return self.status == "completed"

    def __repr__(self):
        rmse = self.metrics.get("rmse_position_3d_m")
        return f"RunResult(status={self.status!r}, rmse_position_3d_m={rmse})"


def run(scenario, controller=None, overrides=None, out=None):
    """Fly a scenario (a path, or a Scenario from load()). With `out`, write the files
    `mambosim run --out OUT` writes. A run that ends early is a status, not an exception."""
    if isinstance(scenario, Scenario):
        if controller is not None or overrides:
            raise ValueError("pass controller and overrides to load(), not to run(Scenario)")
        s = scenario
    else:
        s = load(scenario, controller, overrides)
    raw = _mambosim.run(s._config, os.fspath(out) if out is not None else "")
    return RunResult(raw, os.fspath(out) if out is not None else None)


def read_timeseries(path):
    """A written time series as {column: NumPy float64 array}, like RunResult.timeseries: `path` is
    a timeseries.csv, a timeseries.npy (output.format: npy) or a run directory holding one of them.
    Both formats give the same doubles (the CSV's numbers are shortest round-trip text). Every
    column must be one of TIMESERIES_TABLE's (docs/timeseries-columns.md): a file of another
    version says so."""
    import numpy as np
    p = os.fspath(path)
    if os.path.isdir(p):
        npy = os.path.join(p, "timeseries.npy")
        p = npy if os.path.exists(npy) else os.path.join(p, "timeseries.csv")
    if p.endswith(".npy"):
        data = np.load(p, allow_pickle=False)
        if data.dtype.names is None:
            raise ValueError(f"{p}: not a mambosim time series (no named columns)")
        _check_columns(p, data.dtype.names)
        return {name: np.ascontiguousarray(data[name], dtype=np.float64) for name in data.dtype.names}
    with open(p, newline="") as f:
        header = next(csv.reader(f))
        _check_columns(p, header)
        rows = np.array([[float(v) for v in r] for r in csv.reader(f)], dtype=np.float64).reshape(-1, len(header))
    return {name: rows[:, i].copy() for i, name in enumerate(header)}


def _check_columns(path, names):
    unknown = [n for n in names if n not in TIMESERIES_TABLE]
    if unknown:
        raise ValueError(f"{path}: not a time series of this version: unknown column(s) {', '.join(unknown)} "
                         f"(known: {', '.join(TIMESERIES_TABLE)}; docs/timeseries-columns.md)")


def _column(values):
    """A summary.csv column: floats (NaN for empty) when every cell is a number, else strings."""
    try:
        return [float(v) if v != "" else math.nan for v in values]
    except ValueError:
        return list(values)


class SweepResult:
    """A sweep's outcome: counts (`total`, `ran`, `completed`, ...), `statuses`, `missing` run ids,
    `out` (the directory) and `summary` (summary.csv as {column: list}, numeric columns as NumPy
    arrays)."""

    def __init__(self, raw, out):
        for k, v in raw.items():
            setattr(self, k, v)
        self.out = out
        self.summary = {}
        with open(raw["summary_path"], newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        import numpy as np
        for i, name in enumerate(header):
            col = _column([r[i] for r in body])
            self.summary[name] = np.array(col) if col and isinstance(col[0], float) else col

    def __repr__(self):
        return f"SweepResult({self.name!r}, total={self.total}, completed={self.completed})"


def sweep(sweep_file, out=None, jobs=0, shard=None, resume=False, save_runs=False, progress=False):
    """Run a sweep file, as `mambosim sweep` (same directory layout and files; default directory
    sweeps/<name>). jobs=0 uses every core; shard="K/N". Raises ConfigError for a bad sweep file."""
    raw = _mambosim.sweep(os.fspath(sweep_file), os.fspath(out) if out is not None else "", int(jobs),
                          shard or "", bool(resume), bool(save_runs), bool(progress))
    return SweepResult(raw, os.path.dirname(raw["summary_path"]))


# The stepping API (docs/stepping.md). Command levels, from the motors up; each takes 4 numbers:
# motors (cmd1..cmd4), rotor_speeds (rad/s), wrench (F N, tau_B N m), thrust_rates (F, p q r
# rad/s), attitude (F, roll pitch yaw rad), velocity (v_I m/s NED, yaw), position (p_I m NED, yaw).
COMMAND_LEVELS = tuple(_mambosim.COMMAND_LEVELS)
OBSERVATION_SIZE = _mambosim.OBSERVATION_SIZE  # estimate p v q(wxyz) w (13), reference p v a yaw (10)
STATE_SIZE = _mambosim.STATE_SIZE  # true p v q(wxyz) w rotor_speed (17)


def _scenario(scenario, controller=None, overrides=None):
    if isinstance(scenario, Scenario):
        if controller is not None or overrides:
            raise ValueError("pass controller and overrides to load(), not with a Scenario")
        return scenario
    return load(scenario, controller, overrides)


class Simulator:
    """One vehicle of a scenario stepped at its control rate: obs = sim.reset(), then
    obs = sim.step(action) with the 4 numbers of `level` (COMMAND_LEVELS). An observation is a
    dict: t (s), state (the true state, 17), estimate (what a controller sees, 13), reference (10),
    motor_cmd, done, status ("running", or how the run ended) and message. `seed` reseeds every
    noise source (sensors, turbulence); None keeps the scenario's seeds. The same commands give
    the same flight as `run` bit for bit (the batch engine steps this same loop). The
    controller named by the scenario is not used: the mixing model is its `model`."""

    def __init__(self, scenario, seed=None, level="wrench", controller=None, overrides=None):
        self.scenario = _scenario(scenario, controller, overrides)
        self._sim = _mambosim.Simulator(self.scenario._config, seed, level)

    def reset(self, seed=None):
        """Back to t = 0 (reseeded if `seed` is given); returns the first observation."""
        return self._sim.reset(seed)

    def step(self, action):
        """Apply `action` (4 numbers at the level) over one control period; the next observation."""
        return self._sim.step(action)

    level = property(lambda self: self._sim.level)
    control_period = property(lambda self: self._sim.control_period, doc="s")
    duration = property(lambda self: self._sim.duration, doc="s")


class VecSimulator:
    """n vehicles of one scenario stepped together on C++ threads (the GIL released): obs =
    vec.reset() is an (n, OBSERVATION_SIZE) array; obs, reward, terminated, truncated =
    vec.step(actions) with actions (n, 4) at `level`. Vehicle i is seeded with seed + i. reward is
    -|p - p_ref| (m) of the true position; terminated: the run ended early (crashed, diverged,
    failed); truncated: it went its full duration. An ended vehicle stays as it is until reset()."""

    def __init__(self, scenario, n, seed=0, level="wrench", threads=0, controller=None, overrides=None):
        self.scenario = _scenario(scenario, controller, overrides)
        self._vec = _mambosim.VecSimulator(self.scenario._config, int(n), int(seed), level, int(threads))
        self.level = level

    def reset(self):
        return self._vec.reset()

    def step(self, actions):
        return self._vec.step(actions)

    def states(self):
        """The true states, (n, STATE_SIZE)."""
        return self._vec.states()

    def __len__(self):
        return len(self._vec)
