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

Your own controller in Python (docs/plugins.md): an object with step(t, estimate, reference)
returning (thrust, tau_x, tau_y, tau_z), called at the control rate from the C++ loop:

    r = mambosim.run("scenarios/paper_lemniscate.yaml", controller=MyController)   # a class or factory
    s = mambosim.sweep("scenarios/sweeps/hardware_like_indoor_seeds.yaml", controller=MyController, jobs=2)
"""

import csv
import json
import math
import os
import shutil

from . import _mambosim
from . import _controllers
from ._controllers import Allocation, Estimate, Reference, SensorSuite, Sensors, VehicleModel, register_controller

__all__ = ["ConfigError", "Scenario", "RunResult", "SweepResult", "load", "validate", "run", "sweep",
           "read_timeseries", "ran_to_end", "TIMESERIES_COLUMNS", "TIMESERIES_TABLE",
           "Simulator", "VecSimulator", "COMMAND_LEVELS", "regress", "tune", "register_controller",
           "Estimate", "Reference", "Allocation", "VehicleModel", "Sensors", "SensorSuite"]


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


def ran_to_end(status):
    """Whether a run whose status is `status` (metrics.json's, summary.csv's, a Simulator's) went
    its full duration: completed, or landed. An unknown name did not. The C++ rule (RanToEnd)."""
    if not isinstance(status, str):
        raise TypeError(f"status: expected a str, got {type(status).__name__}")
    return _mambosim.ran_to_end(status)


_MAX_JOBS = 1024  # as the CLI's --jobs (apps/mambosim/commands.h: kMaxJobs)


def _text(value, what):
    """A path or string argument as the C++ side takes it: a str (or os.PathLike), never with a NUL
    byte, which would cut it short there (the CLI cannot even be given one)."""
    text = os.fspath(value)
    if isinstance(text, bytes):
        text = os.fsdecode(text)
    if "\0" in text:
        raise ConfigError(f"{what}: {text!r} contains a NUL byte", file=what)
    return text


def _option(value, what):
    """An optional string argument: None means not given; "" is refused, as the CLI refuses
    `--controller ""` and `--out ""`, instead of silently meaning None."""
    if value is None:
        return ""
    text = _text(value, what)
    if text == "":
        raise ConfigError(f"{what}: must not be empty (pass None for the default)", file=what)
    return text


def _check_jobs(jobs):
    """jobs as the CLI's --jobs takes it: an integer in [0, _MAX_JOBS], 0 meaning every core."""
    if isinstance(jobs, bool) or not isinstance(jobs, (int, float)) or int(jobs) != jobs or not 0 <= int(jobs) <= _MAX_JOBS:
        raise ConfigError(f"--jobs: expected an integer in [0, {_MAX_JOBS}] (0: every core), got {jobs!r}",
                          file="--jobs")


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
        out = []
        for k, v in overrides.items():
            key = _text(k, "overrides")
            # "a=b": 1 would become --set a=b=1 and set key a to "b=1".
            if "=" in key:
                raise ConfigError(f"override key {key!r} contains '=': keys are dotted names", file="overrides")
            out.append(_text(f"{key}={_yaml_value(v)}", f"--set {key}"))
        return out
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a dict or a list of 'KEY=VALUE' strings, got a str")
    return [_text(o, "--set") for o in overrides]  # already "KEY=VALUE" strings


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


def _controller_options(controller, overrides, controller_params):
    """(controller NAME or file, overrides) for load: a Python controller (a class, factory or
    instance) becomes the section `controller: {type: NAME, params: {...}}` (register_controller),
    set before the caller's own overrides."""
    if _controllers.is_python_controller(controller):
        _, section = _controllers.resolve(controller, controller_params)
        return None, ["controller=" + section] + _override_list(overrides)
    if controller_params:
        raise ValueError("controller_params are for a Python controller (a class or factory)")
    return controller, _override_list(overrides)


def load(scenario, controller=None, overrides=None, controller_params=None):
    """Load and validate a scenario file, as `mambosim validate`; raises ConfigError. `controller`:
    a controller NAME or file (`--controller`), or a Python controller (a class or factory called
    as factory(model, control_period, **controller_params), or an instance)."""
    controller, overrides = _controller_options(controller, overrides, controller_params)
    return Scenario(_mambosim.load(_text(scenario, "scenario"), _option(controller, "--controller"), overrides))


def validate(scenario, controller=None, overrides=None, controller_params=None):
    """Check a scenario without flying it; returns None or raises ConfigError."""
    load(scenario, controller, overrides, controller_params)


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


def run(scenario, controller=None, overrides=None, out=None, controller_params=None):
    """Fly a scenario (a path, or a Scenario from load()). With `out`, write the files
    `mambosim run --out OUT` writes. A run that ends early is a status, not an exception: a
    Python controller that raises ends it `controller_failed`, its traceback in `message`."""
    if isinstance(scenario, Scenario):
        if controller is not None or overrides or controller_params:
            raise ValueError("pass controller and overrides to load(), not to run(Scenario)")
        s = scenario
    else:
        s = load(scenario, controller, overrides, controller_params)
    out_dir = _option(out, "--out")
    raw = _mambosim.run(s._config, out_dir)
    return RunResult(raw, out_dir if out is not None else None)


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


def sweep(sweep_file, out=None, jobs=0, shard=None, resume=False, save_runs=False, progress=False,
          controller=None, controller_params=None):
    """Run a sweep file, as `mambosim sweep` (same directory layout and files; default directory
    sweeps/<name>). jobs=0 uses every core; shard="K/N". Raises ConfigError for a bad sweep file.

    `controller`: a Python controller (a class or factory, with `controller_params`, or an
    instance) flying every run instead of the sweep's controller (whose `controller.*` overrides
    and grid keys then apply to it). It flies in `jobs` worker processes (forked: the controller
    need not be importable), shard k of `jobs` each, merged into `out`: summary.csv is
    byte-identical to the serial run's (jobs=1, in this process)."""
    _check_jobs(jobs)
    sweep_file, out_dir, shard = _text(sweep_file, "sweep_file"), _option(out, "--out"), _option(shard, "--shard")
    section = ""
    if controller is not None:
        if not _controllers.is_python_controller(controller):
            raise ValueError("sweep(controller=): a Python controller (a class, factory or instance); a "
                             "controller NAME or file goes in the sweep file's controller: key")
        _, section = _controllers.resolve(controller, controller_params)
    elif controller_params:
        raise ValueError("controller_params are for a Python controller (a class or factory)")
    workers = int(jobs) if int(jobs) > 0 else (os.cpu_count() or 1)
    if not section or workers == 1 or shard:
        # A Python controller in this process flies on one thread: its steps take the GIL in turn.
        raw = _mambosim.sweep(sweep_file, out_dir, 1 if section else int(jobs), shard, bool(resume), bool(save_runs),
                              bool(progress), section)
        return SweepResult(raw, os.path.dirname(raw["summary_path"]))
    if resume:
        raise ValueError("resume with a Python controller in several processes: resume with jobs=1")
    return _sweep_in_processes(sweep_file, out_dir or None, workers, save_runs, section)


def _sweep_worker(args):
    sweep_file, shard_out, shard, save_runs, section = args
    try:
        _mambosim.sweep(sweep_file, shard_out, 1, shard, False, save_runs, False, section)
        return None
    except BaseException as e:  # noqa: BLE001 (reported by the parent)
        return f"{type(e).__name__}: {e}"


def _sweep_in_processes(sweep_file, out, workers, save_runs, section):
    """The sweep in `workers` forked processes (the registered Python controllers are inherited),
    shard k of `workers` each, then merged into the sweep's directory."""
    import multiprocessing
    import tempfile
    name = _mambosim.sweep_name(sweep_file)
    out_dir = out if out is not None else os.path.join("sweeps", name)
    parent = os.path.dirname(os.path.abspath(out_dir))
    os.makedirs(parent, exist_ok=True)
    work = tempfile.mkdtemp(prefix=f".{os.path.basename(out_dir)}-shards-", dir=parent)
    try:
        shards = [os.path.join(work, f"shard-{k}-of-{workers}") for k in range(1, workers + 1)]
        tasks = [(sweep_file, d, f"{k}/{workers}", bool(save_runs), section) for k, d in enumerate(shards, 1)]
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            errors = [e for e in pool.map(_sweep_worker, tasks) if e]
        if errors:
            raise RuntimeError("a sweep worker failed: " + "; ".join(errors))
        raw = _mambosim.merge([d for d in shards if os.path.isdir(d)], out_dir)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return SweepResult(raw, out_dir)


def regress(paths, update=False):
    """Check regression baselines (files, or directories of *.yaml), as `mambosim regress`.
    Returns [{file, name, pass, status, message, updated, metrics: [{metric, baseline, now,
    allowed, pass, improved}]}]; a baseline's controller may be a Python one (a controller file
    `type: NAME`, its factory registered with register_controller). Raises ConfigError for a bad
    baseline, before anything flies."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    return _mambosim.regress([_text(p, "paths") for p in paths], bool(update))


def tune(tune_file, out=None, jobs=0, resume=False):
    """Run a tune file, as `mambosim tune` (its directory: history, best.yaml, held-out
    evaluation); returns its outcome as a dict (history, best, held_out_initial, held_out_best).
    Python controllers named by its sweep's scenario or controller file (register_controller)
    fly on the tune's threads, one step at a time under the GIL."""
    _check_jobs(jobs)
    return _mambosim.tune(_text(tune_file, "tune_file"), _option(out, "--out"), int(jobs), bool(resume))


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
    failed); truncated: it went its full duration. An ended vehicle stays as it is until reset().

    integrator="cvode" (the default): every vehicle its own Simulator, CVODE at the scenario's
    tolerances, every scenario. integrator="rk4": all plants in one structure-of-arrays batch,
    classical RK4 with `substeps` fixed steps per control period (default 1), the nominal plant
    only (no onboard estimator, sensor noise or delay, wind field, aerodynamics or ground contact:
    a ValueError says which); docs/stepping.md gives its accuracy against CVODE."""

    def __init__(self, scenario, n, seed=0, level="wrench", threads=0, controller=None, overrides=None,
                 integrator="cvode", substeps=None):
        self.scenario = _scenario(scenario, controller, overrides)
        self._vec = _mambosim.VecSimulator(self.scenario._config, int(n), int(seed), level, int(threads),
                                           integrator, None if substeps is None else int(substeps))
        self.level = level
        self.integrator = self._vec.integrator

    def reset(self):
        return self._vec.reset()

    def step(self, actions):
        return self._vec.step(actions)

    def states(self):
        """The true states, (n, STATE_SIZE)."""
        return self._vec.states()

    def __len__(self):
        return len(self._vec)
