#!/usr/bin/python3
"""Plot one or more mambosim run directories: top view, altitude and position error vs time,
the reference drawn dashed on top of the runs, the legend below the axes, runs labelled by what
differs between them (scripts/plot.py's labels).

Usage: scripts/plot_runs.py [--out FIGURE.png] RUN_DIR [RUN_DIR ...]
Each RUN_DIR holds timeseries.csv (or timeseries.npy, with output.format: npy) and metrics.json
as written by `mambosim run`.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from json_file import JsonFileError, read_json_object  # noqa: E402
from plot import RENAMED_METRICS, PlotError, default_labels, load_run, metrics_json_names, refuse_old_names  # noqa: E402


def load_timeseries(run_dir):
    """The run's time series as a structured array with one field per column, from either format."""
    npy = os.path.join(run_dir, "timeseries.npy")
    if os.path.exists(npy):
        return np.load(npy)
    return np.genfromtxt(os.path.join(run_dir, "timeseries.csv"), delimiter=",", names=True)


def load(run_dir):
    data = load_timeseries(run_dir)
    path = os.path.join(run_dir, "metrics.json")
    try:
        metrics = read_json_object(path)
    except JsonFileError as e:
        raise PlotError(str(e))
    refuse_old_names(path, metrics_json_names(metrics), RENAMED_METRICS, "run")
    for key in ("scenario", "controller", "rmse_position_3d_m"):
        if key not in metrics:
            raise PlotError(f"{path}: no {key}")
    return data, metrics


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run directories")
    ap.add_argument("--out", default="runs.png", help="output figure (PNG)")
    args = ap.parse_args()

    loaded = []
    for run in args.runs:
        try:
            loaded.append((run, *load(run)))
        except (OSError, ValueError, PlotError) as e:
            print(f"plot_runs: {run}: {e}", file=sys.stderr)
            return 2
    try:
        labels = default_labels([load_run(r) for r, _, _ in loaded])
    except PlotError:  # no resolved.yaml: the controller names
        labels = [m["controller"] for _, _, m in loaded]
    fig, ax = plt.subplots(1, 3, figsize=(16, 5.4))
    errs = []
    for (run, d, m), label in zip(loaded, labels):
        rmse = m["rmse_position_3d_m"]  # null when no sample fell in the metrics window
        text = "n/a" if rmse is None else (f"{rmse * 1000:.2f} mm" if rmse < 0.01 else f"{rmse * 100:.2f} cm")
        ax[0].plot(d["y"], d["x"], lw=1.4, label=f"{label} (RMSE {text})")
        ax[1].plot(d["t"], -d["z"], lw=1.4)
        err = np.sqrt(d["ex"] ** 2 + d["ey"] ** 2 + d["ez"] ** 2)
        errs.append(err)
        ax[2].semilogy(d["t"], np.maximum(err, 1e-6), lw=1.2)
    # The reference last and on top (zorder), dashed: a run that sits on it shows between the
    # dashes. One per scenario.
    seen = {}
    for run, d, m in loaded:
        seen.setdefault(m["scenario"], d)
    for k, (scenario, d) in enumerate(seen.items()):
        lab = "reference" if len(seen) == 1 else f"reference ({scenario})"
        style = dict(color="k", lw=1.1, zorder=10, dashes=(4, 3) if k == 0 else (1, 2))
        ax[0].plot(d["ref_y"], d["ref_x"], label=lab, **style)
        ax[1].plot(d["t"], -d["ref_z"], **style)
    scen = ", ".join(seen)
    ax[0].set(xlabel="east y [m]", ylabel="north x [m]", title=f"{scen}: top view", aspect="equal")
    ax[1].set(xlabel="t [s]", ylabel="altitude −z [m]", title="altitude")
    ax[2].set(xlabel="t [s]", ylabel="|p − p_ref| [m] (log scale)", title="3-D position error")
    for a in ax:
        a.grid(True, alpha=0.3)
    # The legend below the axes, off the data (the figure-8 crosses itself in the middle).
    handles, labs = ax[0].get_legend_handles_labels()
    fig.legend(handles, labs, loc="lower center", ncol=min(len(labs), 4), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.savefig(args.out, dpi=110)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
