#!/usr/bin/python3
"""Figures of mambosim runs and sweeps (PNG and PDF).

Usage: scripts/plot.py DIR... --out FIG_DIR [--label TEXT]... [--metric NAME]... [--format png,pdf]

Each DIR is a run directory (timeseries.csv or .npy, metrics.json, resolved.yaml, as `mambosim run` writes
them), a sweep directory (summary.csv, stats.csv, sweep.json, as `mambosim sweep` writes them) or a
tune directory (as `mambosim tune` writes it).

Runs, drawn together (one colour per run, the reference black and dashed on top):
  path3d       3-D path (north, east, altitude) with the reference
  position     x, y and altitude against time
  error        position error p - p_ref per axis
  attitude     roll, pitch, yaw against the reference attitude (the flatness map of the reference)
  rates        body rates p, q, r
  motors       commanded thrust, and the four motor commands with their saturation limits
  error is |p - p_ref| per axis on a log axis when the runs' errors lie decades apart.
Runs with an estimator in the loop (est_ columns), and runs with wind, also:
  estimation           x, y, altitude: the estimate against the truth, and estimate - truth
  estimation_attitude  roll, pitch, yaw: the same
  sensors              gyroscope, accelerometer, sonar, optical flow, barometer readings
  wind                 the wind at the vehicle
Labels: --label, one per run, or by default what differs between the runs: the scenario when they
differ, the controller, then each differing resolved.yaml key=value; the run directories' names
when that would be long. One reference per scenario.

Sweeps, one set per sweep directory, for each --metric (default rmse_position_3d_m), from stats.csv
(statistics of the completed runs, grouped by the sweep's grid parameters) and summary.csv:
  <sweep>_<metric>_vs_<param>   mean with its 95 % confidence interval against the first grouping
                                parameter, one line per value of the others
  <sweep>_<metric>_heatmap      the mean over the first two grouping parameters
  <sweep>_<metric>_box          box plot of the completed runs per group, and their CDFs

Tunes (a `mambosim tune` output directory: tune.json, history.csv, held_out_initial/, held_out_best/):
  <tune>_convergence            the objective of every evaluation and the best so far
  <tune>_held_out               the tune's metric and saturation fraction of the initial and the best
                                parameters on the held-out samples: box plots and CDFs
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from json_file import JsonFileError, read_json_object, require  # noqa: E402


class PlotError(Exception):
    pass


_ran_to_end = None


def ran_to_end(status):
    """Whether a run with this status went its full duration: mambosim's own rule (RanToEnd, through
    the Python package: installed, on PYTHONPATH, or built in this checkout's build/release/python).
    Sweep and tune figures need it; run figures do not."""
    global _ran_to_end
    if _ran_to_end is None:
        try:
            import mambosim
        except ImportError:
            sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "release", "python"))
            try:
                import mambosim
            except ImportError as e:
                raise PlotError(f"sweep and tune figures need the mambosim Python package, for which runs went to "
                                f"their end ({e}; scripts/build builds it in build/release/python, or set PYTHONPATH)")
        _ran_to_end = mambosim.ran_to_end
    return _ran_to_end(status)


# A metric's unit is the suffix of its name (docs/outputs.md "Metrics": one vocabulary, each name ending
# in its unit); counts (samples, cvode_*) have none.
METRIC_SUFFIX_UNITS = (("_mps", "m/s"), ("_deg", "deg"), ("_nm", "N·m"), ("_n", "N"), ("_m", "m"), ("_s", "s"),
                       ("_fraction", "fraction of steps"))


def metric_unit(name):
    return next((u for suffix, u in METRIC_SUFFIX_UNITS if name.endswith(suffix)), "count")


# Names renamed in this version, old → new (CHANGELOG.md "Renamed"). Metrics: the table
# mambosim itself refuses old names with (lib/mambosim/metrics/metric_table.cpp), a key nested in
# an old metrics.json object written as its dotted path; timeseries columns: docs/outputs.md
# "timeseries.csv". tests/plot_check.py holds both against the binary and scripts/check-identical.
RENAMED_METRICS = {
    "rmse_x_m": "rmse_position_x_m", "rmse_y_m": "rmse_position_y_m", "rmse_z_m": "rmse_position_z_m",
    "rmse_3d_m": "rmse_position_3d_m", "max_error_m": "max_position_error_m",
    "final_error_m": "final_position_error_m", "rms_attitude_deg": "rms_attitude_error_deg",
    "rmse_position_m.x": "rmse_position_x_m", "rmse_position_m.y": "rmse_position_y_m",
    "rmse_position_m.z": "rmse_position_z_m", "rmse_position_m.3d": "rmse_position_3d_m",
    "estimation_rmse_position_m.x": "estimation_rmse_position_x_m",
    "estimation_rmse_position_m.y": "estimation_rmse_position_y_m",
    "estimation_rmse_position_m.z": "estimation_rmse_position_z_m",
    "estimation_rmse_position_m.3d": "estimation_rmse_position_3d_m",
    "cvode.steps": "cvode_steps", "cvode.rhs_evals": "cvode_rhs_evals",
    "cvode.error_test_failures": "cvode_error_test_failures", "cvode.nonlinear_failures": "cvode_nonlinear_failures",
    "cvode.reinits": "cvode_reinits", "cvode.fallback_reinits": "cvode_fallback_reinits",
}
RENAMED_COLUMNS = {
    "p": "wx_B", "q": "wy_B", "r": "wz_B",
    "w1": "rotor_speed1", "w2": "rotor_speed2", "w3": "rotor_speed3", "w4": "rotor_speed4",
    "est_p": "est_wx_B", "est_q": "est_wy_B", "est_r": "est_wz_B",
}


def refuse_old_names(path, names, table, what):
    """A file written before the renames: say which name is now what, as mambosim does, rather
    than draw blanks or fail on a missing key."""
    for n in names:
        if n in table:
            raise PlotError(f"{path}: written before this version's renames ({n} is now {table[n]}): fly the {what} again")


def metrics_json_names(metrics):
    """metrics.json's keys, a key inside a nested object as its dotted path (how the old files
    nested rmse_position_m, estimation_rmse_position_m and cvode)."""
    return [f"{k}.{sub}" for k, v in metrics.items() if isinstance(v, dict) for sub in v] + list(metrics)


# Units of the parameters studies sweep most (docs/configuration.md); a key ending in _deg is in
# degrees; other keys are shown by name alone.
PARAM_UNITS = {
    "vehicle.mass": "kg", "vehicle.inertia": "kg·m²", "vehicle.arm_length": "m", "vehicle.motor_time_constant": "s",
    "disturbance.wind": "m/s", "disturbance.force": "N", "disturbance.torque": "N·m",
    "disturbance.drag_coefficient": "N/(m/s)", "sensor.position_noise": "m", "sensor.velocity_noise": "m/s",
    "sensor.attitude_noise": "rad", "sensor.rate_noise": "rad/s", "sensor.delay_steps": "control periods",
    "controller.gains.xy.p": "rad/m", "controller.gains.xy.d": "rad/(m/s)", "controller.gains.altitude.p": "N/m",
    "controller.gains.altitude.d": "N/(m/s)", "controller.lqr.max_error.x": "m", "controller.lqr.max_error.y": "m",
    "controller.lqr.max_error.z": "m", "controller.lqr.max_error.u": "m/s", "controller.lqr.max_error.v": "m/s",
    "controller.lqr.max_error.w": "m/s", "controller.lqr.max_error.angle": "rad",
    "controller.lqr.max_input.thrust": "N", "controller.lqr.max_input.rate": "rad/s", "duration": "s",
    "reference.frequency": "rad/s", "reference.amplitude": "m",
}


def param_label(key):
    unit = PARAM_UNITS.get(key) or ("deg" if key.endswith("_deg") else None)
    return f"{key} [{unit}]" if unit else key


# ---------------------------------------------------------------- runs

def load_timeseries(d):
    """timeseries.npy (output.format: npy) if the run wrote one, else timeseries.csv: the same
    columns and doubles either way."""
    npy = os.path.join(d, "timeseries.npy")
    if os.path.isfile(npy):
        return np.load(npy, allow_pickle=False)
    return np.genfromtxt(os.path.join(d, "timeseries.csv"), delimiter=",", names=True)


def load_run(d):
    try:
        data = load_timeseries(d)
        metrics = read_json_object(os.path.join(d, "metrics.json"))
        with open(os.path.join(d, "resolved.yaml")) as f:
            resolved = yaml.safe_load(f)
    except JsonFileError as e:
        raise PlotError(str(e))
    except (OSError, ValueError, yaml.YAMLError) as e:
        raise PlotError(f"{d}: not a run directory ({e})")
    series = "timeseries.npy" if os.path.isfile(os.path.join(d, "timeseries.npy")) else "timeseries.csv"
    refuse_old_names(os.path.join(d, series), data.dtype.names or (), RENAMED_COLUMNS, "run")
    refuse_old_names(os.path.join(d, "metrics.json"), metrics_json_names(metrics), RENAMED_METRICS, "run")
    return {"dir": d, "data": np.atleast_1d(data), "metrics": metrics, "resolved": resolved}


def flatten(tree, prefix=""):
    out = {}
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.update(flatten(v, f"{prefix}{k}."))
    else:
        out[prefix[:-1]] = tree
    return out


def short(v):
    if isinstance(v, float):
        return repr(v)  # shortest round-trip, as resolved.yaml writes it
    if isinstance(v, list):
        return "[" + ", ".join(short(x) for x in v) + "]"
    return str(v)


MAX_LABEL_KEYS = 3     # more differing keys than this, or a longer label: the run directories' names
MAX_LABEL_LENGTH = 48  # (mambosim compare and view label their columns by the same rule)


def default_labels(runs):
    """Short labels from what differs: the scenario when the runs fly different scenarios, the
    controller, then each resolved key whose value differs between the runs (keys inside the
    controller section only when the controllers are the same; none when the scenarios differ,
    whose name says it). More than MAX_LABEL_KEYS keys, or a label longer than MAX_LABEL_LENGTH:
    the run directories' names instead. Numbered when two runs are alike."""
    flat = [flatten(r["resolved"]) for r in runs]
    controllers = [r["metrics"].get("controller", "?") for r in runs]
    scenarios = [r["metrics"].get("scenario", "?") for r in runs]
    several = len(set(scenarios)) > 1
    differ = []
    if not several:
        keys = sorted(set().union(*flat))
        differ = [k for k in keys if len({json.dumps(f.get(k), sort_keys=True) for f in flat}) > 1 and k != "name"]
        if len(set(controllers)) > 1:
            differ = [k for k in differ if not k.startswith("controller.")]
    labels = []
    for s, c, f in zip(scenarios, controllers, flat):
        parts = ([s] if several else []) + [c] + [f"{k}={short(f.get(k))}" for k in differ]
        labels.append(", ".join(parts))
    if len(differ) > MAX_LABEL_KEYS or any(len(l) > MAX_LABEL_LENGTH for l in labels):
        labels = [os.path.basename(os.path.normpath(r["dir"])) for r in runs]
    if len(set(labels)) < len(labels):  # identical configurations: number them
        labels = [f"{l} #{i + 1}" for i, l in enumerate(labels)]
    return labels


def references(runs):
    """One run per scenario, whose reference stands for every run of that scenario, with the
    reference's legend label."""
    seen = {}
    for r in runs:
        seen.setdefault(r["metrics"].get("scenario", "?"), r)
    many = len(seen) > 1
    return [(r, f"reference ({s})" if many else "reference") for s, r in seen.items()]


def reference_attitude(d, yaw, g):
    """Roll, pitch (rad) of the heading attitude of the reference: z_B = (g e3 − a)/|g e3 − a|,
    x_b ∝ y_c × z_B with y_c = (−sin ψ, cos ψ, 0) (docs/design.md §5.2), as ZYX Euler angles."""
    abar = np.stack([-d["ref_ax"], -d["ref_ay"], g - d["ref_az"]], axis=1)
    zb = abar / np.linalg.norm(abar, axis=1, keepdims=True)
    yc = np.stack([-np.sin(yaw), np.cos(yaw), np.zeros_like(yaw)], axis=1)
    xb = np.cross(yc, zb)
    xb /= np.linalg.norm(xb, axis=1, keepdims=True)
    yb = np.cross(zb, xb)
    # R = [x_b y_b z_B]; ZYX: pitch = −asin(R31), roll = atan2(R32, R33).
    pitch = -np.arcsin(np.clip(xb[:, 2], -1, 1))
    roll = np.arctan2(yb[:, 2], zb[:, 2])
    return roll, pitch


def ref_style(label="reference", k=0):
    """The reference: black, dashed, drawn above every run (zorder), so a run that sits on it still
    shows between the dashes; a second scenario's reference dotted."""
    return dict(color="k", ls=("--", ":", "-.")[k % 3], lw=1.1, zorder=10, label=label, dashes=(4, 3) if k == 0 else (1, 2))


def legend_outside(fig, axes):
    """The legend below the axes, never on the data."""
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 3), fontsize=8, frameon=False)


def log_worthy(arrays):
    """True when positive values span more than 30×: drawn on a log axis, a millimetre error is
    readable beside a half-metre one."""
    vals = np.concatenate([np.abs(np.asarray(a, dtype=float)).ravel() for a in arrays])
    vals = vals[np.isfinite(vals) & (vals > 0)]
    return vals.size > 0 and np.percentile(vals, 95) / max(np.percentile(vals, 5), 1e-300) > 30


def save(fig, out, name, formats, written):
    for ext in formats:
        p = os.path.join(out, f"{name}.{ext}")
        fig.savefig(p, dpi=110, bbox_inches="tight")
        written.append(p)
    plt.close(fig)


def time_figure(runs, labels, rows, title, ylabel_units, name, out, formats, written, reference=None, extra=None):
    """One subplot per (column, label) row: each run's column against t, the reference on top."""
    fig, axes = plt.subplots(len(rows), 1, figsize=(10, 2.4 * len(rows) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    for i, (ax, (col, lab)) in enumerate(zip(axes, rows)):
        for r, l in zip(runs, labels):
            d = r["data"]
            ax.plot(d["t"], col(d), lw=1.2, label=l)
        if reference is not None and reference[i] is not None:
            for k, (r, lab_ref) in enumerate(references(runs)):
                d = r["data"]
                ax.plot(d["t"], reference[i](d), **ref_style(lab_ref, k))
        if extra:
            extra(ax, i)
        ax.set_ylabel(f"{lab} [{ylabel_units[i]}]")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(title)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    legend_outside(fig, axes)
    save(fig, out, name, formats, written)


def plot_runs(runs, labels, out, formats, written):
    scen = ", ".join(dict.fromkeys(r["metrics"].get("scenario", "run") for r in runs))
    # 3-D path: north, east, altitude (−z).
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    for r, l in zip(runs, labels):
        d = r["data"]
        ax.plot(d["x"], d["y"], -d["z"], lw=1.2, label=l)
    for k, (r, lab_ref) in enumerate(references(runs)):
        d = r["data"]
        ax.plot(d["ref_x"], d["ref_y"], -d["ref_z"], **ref_style(lab_ref, k))
    ax.set(xlabel="north x [m]", ylabel="east y [m]", zlabel="altitude −z [m]", title=f"{scen}: path")
    ax.set_box_aspect(None, zoom=0.85)  # room for the z label inside the figure
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    handles, labs = ax.get_legend_handles_labels()
    fig.legend(handles, labs, loc="lower center", ncol=min(len(labs), 3), fontsize=8, frameon=False)
    save(fig, out, "path3d", formats, written)

    time_figure(runs, labels,
                [(lambda d: d["x"], "north x"), (lambda d: d["y"], "east y"), (lambda d: -d["z"], "altitude −z")],
                f"{scen}: position", ["m", "m", "m"], "position", out, formats, written,
                reference=[lambda d: d["ref_x"], lambda d: d["ref_y"], lambda d: -d["ref_z"]])
    if log_worthy([r["data"][c] for r in runs for c in ("ex", "ey", "ez")]):
        floor = 1e-7  # a start on the reference has zero error: drawn at the floor of the log axis
        time_figure(runs, labels,
                    [(lambda d: np.maximum(np.abs(d["ex"]), floor), "|e_x|"), (lambda d: np.maximum(np.abs(d["ey"]), floor), "|e_y|"),
                     (lambda d: np.maximum(np.abs(d["ez"]), floor), "|e_z|")],
                    f"{scen}: position error |p − p_ref| per axis (log scale)", ["m", "m", "m"], "error", out, formats,
                    written, extra=lambda ax, i: ax.set_yscale("log"))
    else:
        time_figure(runs, labels,
                    [(lambda d: d["ex"], "e_x"), (lambda d: d["ey"], "e_y"), (lambda d: d["ez"], "e_z (down)")],
                    f"{scen}: position error p − p_ref", ["m", "m", "m"], "error", out, formats, written)

    deg = 180 / math.pi
    g = runs[0]["resolved"]["vehicle"]["gravity"]

    def ref_angle(i):
        def f(d):
            roll, pitch = reference_attitude(d, d["ref_yaw"], g)
            return [roll, pitch, d["ref_yaw"]][i] * deg
        return f

    time_figure(runs, labels,
                [(lambda d: d["roll"] * deg, "roll φ"), (lambda d: d["pitch"] * deg, "pitch θ"),
                 (lambda d: d["yaw"] * deg, "yaw ψ")],
                f"{scen}: attitude (ZYX) and the reference's", ["deg", "deg", "deg"], "attitude", out, formats,
                written, reference=[ref_angle(0), ref_angle(1), ref_angle(2)])
    time_figure(runs, labels,
                [(lambda d: d["wx_B"] * deg, "roll rate p"), (lambda d: d["wy_B"] * deg, "pitch rate q"),
                 (lambda d: d["wz_B"] * deg, "yaw rate r")],
                f"{scen}: body rates", ["deg/s", "deg/s", "deg/s"], "rates", out, formats, written)

    veh = runs[0]["resolved"].get("vehicle", {})
    lo, hi = veh.get("command_min"), veh.get("command_max")
    fig, axes = plt.subplots(5, 1, figsize=(10, 12), sharex=True)
    for r, l in zip(runs, labels):
        d = r["data"]
        axes[0].plot(d["t"], d["thrust_cmd"], lw=1.2, label=l)
        for i in range(4):
            axes[i + 1].plot(d["t"], d[f"cmd{i + 1}"], lw=1.0, label=l)
    axes[0].set_ylabel("thrust command [N]")
    cmds = np.concatenate([r["data"][f"cmd{i + 1}"] for r in runs for i in range(4)])
    dlo, dhi = float(np.min(cmds)), float(np.max(cmds))
    pad = max(0.08 * (dhi - dlo), 2.0)
    for i in range(4):
        a = axes[i + 1]
        ylo, yhi = dlo - pad, dhi + pad
        shown = []
        for v, txt in ((lo, "min"), (hi, "max")):
            if v is None:
                continue
            if ylo - 2 * pad <= v <= yhi + 2 * pad:  # a limit the commands come near: drawn, and in view
                a.axhline(v, color="r", ls=":", lw=1.0, zorder=10)
                a.annotate(f"saturation {txt} {v:g}", (1.0, v), xycoords=("axes fraction", "data"), fontsize=7,
                           color="r", ha="right", va="bottom" if txt == "min" else "top")
                ylo, yhi = min(ylo, v - pad), max(yhi, v + pad)
            else:
                shown.append(f"{txt} {v:g}")
        a.set_ylim(ylo, yhi)
        if shown:
            a.annotate("saturation limits " + ", ".join(shown) + " (not reached, off the axis)", (0.99, 0.04),
                       xycoords="axes fraction", fontsize=7, color="r", ha="right", va="bottom")
        a.set_ylabel(f"motor {i + 1} command [–]")
    for a in axes:
        a.grid(True, alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"{scen}: thrust and motor commands (after saturation)")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    legend_outside(fig, axes)
    save(fig, out, "motors", formats, written)


def plot_estimation(runs, labels, out, formats, written):
    """Runs with an estimator in the loop (est_ columns): what the controller saw against the truth,
    per axis with the difference; the sensor readings it was made from; and the wind."""
    est = [(r, l) for r, l in zip(runs, labels) if "est_x" in (r["data"].dtype.names or ())]
    scen = ", ".join(dict.fromkeys(r["metrics"].get("scenario", "run") for r, _ in est))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    deg = 180 / math.pi
    if est:
        for name, rows, unit, title in (
                ("estimation", [("x", 1, "north x"), ("y", 1, "east y"), ("z", -1, "altitude −z")], "m", "position"),
                ("estimation_attitude", [("roll", deg, "roll φ"), ("pitch", deg, "pitch θ"), ("yaw", deg, "yaw ψ")],
                 "deg", "attitude")):
            fig, axes = plt.subplots(len(rows), 2, figsize=(13, 2.5 * len(rows) + 0.9), sharex=True,
                                     gridspec_kw={"width_ratios": [3, 2]})
            for i, (col, scale, lab) in enumerate(rows):
                for k, (r, l) in enumerate(est):
                    d, c = r["data"], colours[k % len(colours)]
                    truth, seen = scale * d[col], scale * d[f"est_{col}"]
                    diff = seen - truth
                    if col == "yaw":  # the difference of two headings, wrapped
                        diff = (diff + 180) % 360 - 180
                    axes[i, 0].plot(d["t"], truth, color=c, lw=1.3, label=f"{l}: truth")
                    axes[i, 0].plot(d["t"], seen, color=c, lw=1.1, ls="--", label=f"{l}: estimate")
                    rms = float(np.sqrt(np.mean(diff ** 2)))
                    axes[i, 1].plot(d["t"], diff, color=c, lw=1.0, label=f"{l}: RMS {rms:.3g} {unit}")
                axes[i, 0].set_ylabel(f"{lab} [{unit}]")
                axes[i, 1].set_ylabel(f"estimate − truth [{unit}]")
                axes[i, 1].axhline(0, color="k", lw=0.6)
                axes[i, 1].legend(fontsize=7, loc="upper left", frameon=False)
                for a in axes[i]:
                    a.grid(True, alpha=0.3)
            for a in axes[-1]:
                a.set_xlabel("t [s]")
            axes[0, 0].set_title(f"{scen}: {title}, estimate (dashed) against the truth")
            axes[0, 1].set_title("estimation error")
            fig.tight_layout(rect=(0, 0.05, 1, 1))
            legend_outside(fig, axes[:, 0])
            save(fig, out, name, formats, written)

        # The sensor readings the flight software held (an invalid reading shows 0 with its flag 0:
        # drawn as gaps).
        panels = [("gyroscope [rad/s]", [("gyro_x", "x"), ("gyro_y", "y"), ("gyro_z", "z")], None),
                  ("accelerometer x, y [m/s²]", [("acc_x", "x"), ("acc_y", "y")], None),
                  ("accelerometer z [m/s²]", [("acc_z", "z")], None),
                  ("sonar range [m]", [("sonar_range", "range")], "sonar_valid"),
                  ("optical flow [rad/s]", [("flow_x", "x"), ("flow_y", "y")], "flow_valid"),
                  ("barometer altitude [m]", [("baro_alt", "barometer")], None)]
        fig, axes = plt.subplots(len(panels), 1, figsize=(10, 2.1 * len(panels) + 0.9), sharex=True)
        component = {"x": "#d62728", "y": "#2ca02c", "z": "#1f77b4"}
        styles = ["-", "--", ":", "-."]
        sensor_cols = [c for _, cols, _ in panels for c, _ in cols]
        for a, (lab, cols, valid) in zip(axes, panels):
            for k, (r, l) in enumerate(est):
                d = r["data"]
                # Before a sensor's first reading (t = 0) every reading is 0: that row is left out.
                if len(d) > 1 and all(d[c][0] == 0 for c in sensor_cols):
                    d = d[1:]
                ok = d[valid] > 0.5 if valid else np.ones(len(d["t"]), bool)
                for col, comp in cols:
                    y = np.where(ok, d[col], np.nan)
                    name = comp if len(est) == 1 else f"{l}: {comp}"
                    a.plot(d["t"], y, color=component.get(comp, "#1f77b4"), lw=0.9, ls=styles[k % 4], alpha=0.9, label=name)
                if valid and ok.mean() < 0.995:
                    a.annotate(f"{l}: invalid {100 * (1 - ok.mean()):.1f} % of the time (gaps)", (0.99, 0.04 + 0.1 * k),
                               xycoords="axes fraction", ha="right", va="bottom", fontsize=7)
                if cols[0][0] == "baro_alt":
                    a.plot(d["t"], -d["z"], color="k", lw=0.8, ls=styles[k % 4],
                           label="true altitude −z" if len(est) == 1 else f"{l}: true altitude −z")
            a.set_ylabel(lab, fontsize=8)
            a.grid(True, alpha=0.3)
            a.legend(fontsize=7, loc="upper left", frameon=False, ncol=4)
        axes[-1].set_xlabel("t [s]")
        axes[0].set_title(f"{scen}: sensor readings (at the control rate, as the estimator held them)")
        fig.tight_layout()
        save(fig, out, "sensors", formats, written)

    windy = [(r, l) for r, l in zip(runs, labels) if "wind_x" in (r["data"].dtype.names or ())]
    if windy:
        scen = ", ".join(dict.fromkeys(r["metrics"].get("scenario", "run") for r, _ in windy))
        fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
        for k, (r, l) in enumerate(windy):
            d, c = r["data"], colours[k % len(colours)]
            for a, col in zip(axes, ("wind_x", "wind_y", "wind_z")):
                a.plot(d["t"], d[col], color=c, lw=1.0, label=l)
        for a, lab in zip(axes, ("north", "east", "down")):
            a.set_ylabel(f"wind {lab} [m/s]")
            a.grid(True, alpha=0.3)
        axes[-1].set_xlabel("t [s]")
        axes[0].set_title(f"{scen}: wind at the vehicle (inertial frame)")
        fig.tight_layout(rect=(0, 0.05, 1, 1))
        legend_outside(fig, axes)
        save(fig, out, "wind", formats, written)


# ---------------------------------------------------------------- sweeps

def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        raise PlotError(f"{path}: {e}")


def as_number(s):
    try:
        return float(s)
    except ValueError:
        return None


def fnum(s):
    return float(s) if s not in ("", None) else math.nan


def safe(name):
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def read_summary(path, what):
    rows = read_csv(path)
    refuse_old_names(path, rows[0].keys() if rows else (), RENAMED_METRICS, what)
    return rows


def load_sweep(d, metrics):
    """A sweep directory's stats.csv, summary.csv and name, checked before anything is drawn."""
    ran_to_end("completed")  # the package is there, before anything is drawn
    summary = read_summary(os.path.join(d, "summary.csv"), "sweep")
    stats = read_csv(os.path.join(d, "stats.csv"))
    refuse_old_names(os.path.join(d, "stats.csv"), {r.get("metric") for r in stats}, RENAMED_METRICS, "sweep")
    try:
        meta = read_json_object(os.path.join(d, "sweep.json"))
    except JsonFileError as e:
        raise PlotError(str(e))
    if not stats:
        raise PlotError(f"{d}: stats.csv has no rows")
    for metric in metrics:
        if not any(r["metric"] == metric for r in stats):
            raise PlotError(f"{d}: no metric {metric} in stats.csv")
    return {"dir": d, "stats": stats, "summary": summary,
            "name": meta.get("name", os.path.basename(os.path.normpath(d)))}


def short_keys(keys):
    """Each dotted key by its shortest tail that no other key ends in: controller.lqr.max_error.x
    beside controller.gains.xy.p is max_error.x and xy.p (two names at least): short enough for a
    legend."""
    out = {}
    for k in keys:
        parts = k.split(".")
        for n in range(min(2, len(parts)), len(parts) + 1):
            tail = ".".join(parts[-n:])
            if not any(o != k and (o == tail or o.endswith("." + tail)) for o in keys):
                break
        out[k] = tail
    return out


def group_label(keys, values):
    """A group's label: key=value of the parameters it sets (a grid block that does not set one
    leaves it empty: left out)."""
    names = short_keys(keys)
    parts = [v if k == "controller" else f"{names[k]}={v}" for k, v in zip(keys, values) if v != ""]
    return ", ".join(parts) if parts else "all runs"


def plot_sweep(sweep, metrics, out, formats, written):
    stats, summary, name = sweep["stats"], sweep["summary"], sweep["name"]
    by = list(stats[0].keys())[:list(stats[0].keys()).index("runs")]
    for metric in metrics:
        rows = [r for r in stats if r["metric"] == metric]
        unit = metric_unit(metric)
        groups = [tuple(r[k] for k in by) for r in rows]
        label_of = lambda g: group_label(by, g)  # noqa: E731

        # Metric against the first grouping parameter, with the 95 % CI of the mean.
        if by:
            x_key = by[0]
            xs = []
            for r in rows:
                if r[x_key] not in xs:
                    xs.append(r[x_key])
            numeric = all(as_number(x) is not None for x in xs)
            pos = {x: (as_number(x) if numeric else i) for i, x in enumerate(xs)}
            fig, ax = plt.subplots(figsize=(8, 5))
            series = {}
            for r in rows:
                series.setdefault(tuple(r[k] for k in by[1:]), []).append(r)
            width = 0.6 / max(len(series), 1)
            for j, (key, rs) in enumerate(series.items()):
                # Categories (controller names, choices) are not a scale: no line joins them, and
                # the series sit side by side at each category.
                shift = 0 if numeric else (j - (len(series) - 1) / 2) * width
                px = [pos[r[x_key]] + shift for r in rs]
                m = np.array([fnum(r["mean"]) for r in rs])
                lo = np.array([fnum(r["ci95_low"]) for r in rs])
                hi = np.array([fnum(r["ci95_high"]) for r in rs])
                yerr = np.vstack([np.nan_to_num(m - lo), np.nan_to_num(hi - m)])
                lab = group_label(by[1:], key) if by[1:] else "mean"
                fails = sum(int(r["runs"]) - int(r["completed"]) for r in rs)
                if fails:
                    lab += f" ({fails} runs not completed, not in the mean)"
                ax.errorbar(px, m, yerr=yerr, marker="o", capsize=4, lw=1.2, ls="-" if numeric else "none", label=lab)
            means = [fnum(r["mean"]) for r in rows]
            if all(v > 0 for v in means if math.isfinite(v)) and log_worthy([means]):
                ax.set_yscale("log")
            if not numeric:
                ax.set_xticks(range(len(xs)))
                ax.set_xticklabels(xs)
            ax.set(xlabel=param_label(x_key), ylabel=f"{metric} [{unit}]",
                   title=f"{name}: mean {metric} with 95 % CI (completed runs)")
            ax.grid(True, alpha=0.3)
            if len(series) > 1 or by[1:]:
                ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False)
            fig.tight_layout()
            save(fig, out, f"{safe(name)}_{metric}_vs_{safe(x_key)}", formats, written)

        # Heat map over the first two grouping parameters (mean of the completed runs).
        if len(by) >= 2:
            a_vals, b_vals = [], []
            for r in rows:
                if r[by[0]] not in a_vals:
                    a_vals.append(r[by[0]])
                if r[by[1]] not in b_vals:
                    b_vals.append(r[by[1]])
            grid = np.full((len(b_vals), len(a_vals)), np.nan)
            for r in rows:
                if all(r[k] == rows[0][k] for k in by[2:]):
                    grid[b_vals.index(r[by[1]]), a_vals.index(r[by[0]])] = fnum(r["mean"])
            fig, ax = plt.subplots(figsize=(7, 5))
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            for i in range(grid.shape[0]):
                for j in range(grid.shape[1]):
                    if np.isfinite(grid[i, j]):
                        ax.text(j, i, f"{grid[i, j]:.4g}", ha="center", va="center", fontsize=8, color="w",
                                bbox=dict(facecolor="black", alpha=0.4, lw=0))
            ax.set_xticks(range(len(a_vals)))
            ax.set_xticklabels(a_vals)
            ax.set_yticks(range(len(b_vals)))
            ax.set_yticklabels(b_vals)
            ax.set(xlabel=param_label(by[0]), ylabel=param_label(by[1]), title=f"{name}: mean {metric} (completed runs)")
            fig.colorbar(im, ax=ax, label=f"{metric} [{unit}]")
            fig.tight_layout()
            save(fig, out, f"{safe(name)}_{metric}_heatmap", formats, written)

        # Box plot per group and the CDF of each group, from the completed runs in summary.csv.
        per_group = {g: [] for g in groups}
        for r in summary:
            g = tuple(r[k] for k in by)
            if ran_to_end(r["status"]) and r.get(metric, "") != "" and g in per_group:
                per_group[g].append(float(r[metric]))
        data = [per_group[g] for g in groups]
        names = [label_of(g) for g in groups]
        # Groups down the y axis (their labels read horizontally), first group on top; the CDFs
        # beside them only when the groups hold enough runs to have a distribution.
        with_cdf = max((len(v) for v in data), default=0) >= 5
        height = max(3.8, 0.42 * len(groups) + 1.8)
        fig, ax = plt.subplots(1, 2 if with_cdf else 1, figsize=(13 if with_cdf else 9, height), squeeze=False,
                               gridspec_kw={"width_ratios": [1, 1]} if with_cdf else None)
        ax = ax[0]
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        pos = np.arange(len(groups), 0, -1)
        ax[0].boxplot(data, positions=pos, vert=False, whis=(5, 95), showmeans=True, widths=0.6)
        for p, v in zip(pos, data):  # every run as a dot: a group of a few runs is its runs
            if v and len(v) < 30:
                ax[0].plot(v, np.full(len(v), p) + np.linspace(-0.12, 0.12, len(v)), ".", color="0.35", ms=4, zorder=3)
        ax[0].set_yticks(pos)
        ax[0].set_yticklabels(names, fontsize=8)
        ax[0].set(xlabel=f"{metric} [{unit}]", title="completed runs: box p25–p75, whiskers p5–p95, ▲ mean")
        values = [v for g in data for v in g]
        log = bool(values) and min(values) > 0 and max(values) / min(values) > 30  # groups decades apart
        if log:
            ax[0].set_xscale("log")
        if with_cdf:
            for k, (g, v) in enumerate(zip(names, data)):
                if v:
                    xs = np.sort(v)
                    ax[1].step(xs, np.arange(1, len(xs) + 1) / len(xs), where="post", lw=1.4,
                               color=colours[k % len(colours)], label=g)
            ax[1].set(xlabel=f"{metric} [{unit}]", ylabel="fraction of completed runs ≤ x", title="empirical CDF")
            if log:
                ax[1].set_xscale("log")
            if len(groups) <= 10:
                ax[1].legend(fontsize=7, loc="lower right")
        for a in ax:
            a.grid(True, alpha=0.3, which="both" if log else "major")
        fig.suptitle(f"{name}: {metric} per group")
        fig.tight_layout()
        save(fig, out, f"{safe(name)}_{metric}_box", formats, written)


def load_tune(d):
    """A tune directory's tune.json, history.csv and held-out summaries, checked before anything is
    drawn."""
    path = os.path.join(d, "tune.json")
    ran_to_end("completed")  # the package is there, before anything is drawn
    try:
        meta = read_json_object(path)
        if "best" not in meta:
            raise PlotError(f"{d}: the tune has not finished (tune.json has no best; mambosim tune --resume)")
        metric = require(meta, path, "objective", "metric")
    except JsonFileError as e:
        raise PlotError(str(e))
    refuse_old_names(path, [metric], RENAMED_METRICS, "tune")
    held_out = {w: read_summary(os.path.join(d, f"held_out_{w}", "summary.csv"), "tune") for w in ("initial", "best")}
    return {"dir": d, "meta": meta, "history": read_csv(os.path.join(d, "history.csv")), "held_out": held_out}


def plot_tune(tune, out, formats, written):
    d, meta, history = tune["dir"], tune["meta"], tune["history"]
    name = meta.get("name", os.path.basename(os.path.normpath(d)))
    metric = meta["objective"]["metric"]
    unit = metric_unit(metric)
    ev = np.array([int(r["evaluation"]) for r in history])
    obj = np.array([fnum(r["objective"]) for r in history])
    best = np.array([fnum(r["best_objective"]) for r in history])
    o = meta["objective"]
    stat = o["statistic"]
    what = f"{stat} {metric}" + (f" + {o['saturation_weight']:g} × mean saturation" if o["saturation_weight"] else "")
    fig, ax = plt.subplots(figsize=(8, 5))
    # An evaluation with a run that did not finish scores at least failure_value / N: its
    # objective would squash the axis, so the axis is set by the others and those are marked
    # at its top edge.
    fail = o.get("failure_value")
    runs_per = max(int(history[0]["runs"]), 1) if history else 1
    failed = (obj >= fail / runs_per) if fail is not None else np.zeros(len(obj), bool)
    good = obj[~failed & np.isfinite(obj)]
    ax.plot(ev[~failed], obj[~failed], "o", ms=4, alpha=0.6, label="evaluation")
    ax.step(ev, best, where="post", lw=1.5, color="k", label="best so far")
    ax.plot([0], [obj[0]], "s", ms=8, mfc="none", mec="r", label=f"initial ({obj[0]:.3g} {unit})")
    b = meta["best"]["evaluation"]
    ax.plot([b], [obj[b]], "*", ms=12, color="r", label=f"best ({obj[b]:.3g} {unit}, evaluation {b})")
    if good.size and np.all(good > 0) and good.max() / good.min() > 30:
        ax.set_yscale("log")
    if failed.any() and good.size:
        lo, hi = good.min(), good.max()
        top = hi * 3 if ax.get_yscale() == "log" else hi + 0.15 * (hi - lo if hi > lo else abs(hi) or 1)
        ax.set_ylim(top=top)
        ax.plot(ev[failed], np.full(failed.sum(), top), "v", ms=7, color="C3", clip_on=False,
                label=f"a run did not finish ({failed.sum()} evaluations, objective ≥ failure value / runs)")
    ax.set(xlabel="evaluation", ylabel=f"objective [{unit}]",
           title=f"{name}: {meta['algorithm']}, objective = {what}\nover {history[0]['runs']} runs per evaluation")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    save(fig, out, f"{safe(name)}_convergence", formats, written)

    groups = []
    for which, label in (("initial", "initial"), ("best", f"best (evaluation {b})")):
        summary = tune["held_out"][which]
        done = [r for r in summary if ran_to_end(r["status"])]
        groups.append((f"{label}\n{len(done)}/{len(summary)} completed", done))
    columns = [(metric, unit), ("saturation_fraction", metric_unit("saturation_fraction"))]
    all_zero = all(fnum(r["saturation_fraction"]) == 0 for _, done in groups for r in done)
    if all_zero:  # nothing to see: said in the title instead of an empty panel
        columns = columns[:1]
    fig, ax = plt.subplots(len(columns), 2, figsize=(12, 4.2 * len(columns)), squeeze=False)
    for row, (col, col_unit) in enumerate(columns):
        data = [[fnum(r[col]) for r in done] for _, done in groups]
        ax[row, 0].boxplot(data, vert=True, whis=(5, 95), showmeans=True)
        ax[row, 0].set_xticks([1, 2])
        ax[row, 0].set_xticklabels([g for g, _ in groups], fontsize=8)
        ax[row, 0].set(ylabel=f"{col} [{col_unit}]", title=f"held-out samples: {col} (box p25–p75, whiskers p5–p95, ▲ mean)")
        for (g, _), v in zip(groups, data):
            if v:
                xs = np.sort(v)
                ax[row, 1].step(xs, np.arange(1, len(xs) + 1) / len(xs), where="post", lw=1.5, label=g.replace("\n", ", "))
        ax[row, 1].set(xlabel=f"{col} [{col_unit}]", ylabel="fraction of runs ≤ x", title=f"empirical CDF of {col}")
        values = [v for g in data for v in g if v > 0]
        if values and max(values) / min(values) > 30:
            ax[row, 0].set_yscale("log")
            ax[row, 1].set_xscale("log")
        ax[row, 1].legend(fontsize=8, loc="best")
        for a in ax[row]:
            a.grid(True, alpha=0.3)
    h = meta["held_out"]
    fig.suptitle(f"{name}: initial vs best on {h['samples']} held-out samples (seed {h['seed']}); objective "
                 f"{meta['initial']['held_out']['objective']:.3g} → {meta['best']['held_out']['objective']:.3g} {unit}"
                 + ("\nno motor saturated in any held-out run" if all_zero else ""))
    fig.tight_layout()
    save(fig, out, f"{safe(name)}_held_out", formats, written)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", help="run, sweep or tune directories")
    ap.add_argument("--out", required=True, help="directory for the figures (created)")
    ap.add_argument("--label", action="append", default=[], help="label of each run, in order (default: what differs)")
    ap.add_argument("--metric", action="append", default=[], help="sweep metric (repeatable; default rmse_position_3d_m)")
    ap.add_argument("--format", default="png,pdf", help="comma-separated: png, pdf (default both)")
    args = ap.parse_args()
    formats = [f for f in args.format.split(",") if f]
    if not formats or any(f not in ("png", "pdf") for f in formats):
        print(f"plot.py: --format: expected png and/or pdf, got '{args.format}'", file=sys.stderr)
        return 2
    runs, sweeps, tunes = [], [], []
    metrics = args.metric or ["rmse_position_3d_m"]
    try:
        for m in metrics:
            if m in RENAMED_METRICS:
                raise PlotError(f"--metric {m}: renamed {RENAMED_METRICS[m]} in this version")
        for d in args.dirs:
            if os.path.isfile(os.path.join(d, "tune.json")):
                tunes.append(load_tune(d))
            elif os.path.isfile(os.path.join(d, "summary.csv")):
                sweeps.append(load_sweep(d, metrics))
            elif os.path.isfile(os.path.join(d, "timeseries.csv")) or os.path.isfile(os.path.join(d, "timeseries.npy")):
                runs.append(load_run(d))
            else:
                raise PlotError(f"{d}: neither a run directory (timeseries.csv or .npy), a sweep directory (summary.csv) "
                                f"nor a tune directory (tune.json)")
        if args.label and len(args.label) != len(runs):
            raise PlotError(f"--label given {len(args.label)} times for {len(runs)} run directories")
        os.makedirs(args.out, exist_ok=True)
        written = []
        if runs:
            labels = args.label or default_labels(runs)
            plot_runs(runs, labels, args.out, formats, written)
            plot_estimation(runs, labels, args.out, formats, written)
        for sweep in sweeps:
            plot_sweep(sweep, metrics, args.out, formats, written)
        for tune in tunes:
            plot_tune(tune, args.out, formats, written)
    except PlotError as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 2
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
