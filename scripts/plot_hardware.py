#!/usr/bin/python3
"""Figures of mambosim's flight-log commands (docs/hardware.md).

Usage: scripts/plot_hardware.py DIR... --out FIG_DIR [--format png,pdf]

Each DIR is the output directory of one of:
  mambosim replay      (replay.csv, replay.json)       -> replay_estimate: replayed vs onboard estimate,
                                                          per signal, with the compared window shaded
  mambosim vibration   (vibration_psd.csv, .json)      -> vibration_psd: log vs simulated hover spectra
                                                          of the accelerometer and gyro, per axis
  mambosim predict     (prediction.csv, .json)         -> prediction_error: error against horizon,
                                                          plant model vs constant velocity
  mambosim fly-log     (comparison.csv, .json)         -> closed_loop: the real flight and the simulated
                                                          one side by side
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from json_file import JsonFileError, read_json_object  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {h: [float(r[i]) for r in body] for i, h in enumerate(head)}


def save(fig, out, name, formats):
    for fmt in formats:
        path = os.path.join(out, f"{name}.{fmt}")
        fig.savefig(path, dpi=110, bbox_inches="tight")
        print(path)
    plt.close(fig)


def plot_replay(d, out, formats):
    c = read_csv(os.path.join(d, "replay.csv"))
    j = read_json_object(os.path.join(d, "replay.json"))
    t = c["t"]
    names = [("x", "m"), ("y", "m"), ("z", "m"), ("vx", "m/s"), ("vy", "m/s"), ("vz", "m/s"),
             ("roll", "rad"), ("pitch", "rad"), ("yaw", "rad")]
    fig, axes = plt.subplots(3, 3, figsize=(13, 8), sharex=True)
    k0 = next(i for i, v in enumerate(t) if v >= j["compare_from_s"])
    for ax, (n, unit) in zip(axes.flat, names):
        s = j["signals"][n]
        replayed = c[f"{n}_replayed"]
        note = ""
        if s.get("offset_removed"):
            # x, y: integrated velocity in both; the take-off offset is taken out at the window's start.
            off = replayed[k0] - c[f"{n}_onboard"][k0]
            replayed = [v - off for v in replayed]
            note = " (drift, offset at the start removed)"
        ax.plot(t, c[f"{n}_onboard"], color="black", lw=1.0, label="onboard (flight software)")
        ax.plot(t, replayed, color="tab:red", lw=0.9, label="mambosim estimator, replayed")
        ax.axvspan(t[0], j["compare_from_s"], color="0.9", zorder=0)
        ax.set_title(f"{n}: RMSE {s['rmse']:.3g}, max {s['max_abs']:.3g} {unit}{note}", fontsize=8)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8, loc="best")
    fig.suptitle(f"Replay of {os.path.basename(j['log'])} (grey: take-off phase and 0.5 s after, not compared)", fontsize=11)
    fig.tight_layout()
    save(fig, out, "replay_estimate", formats)


def plot_vibration(d, out, formats):
    c = read_csv(os.path.join(d, "vibration_psd.csv"))
    j = read_json_object(os.path.join(d, "vibration.json"))
    f = c["f"]
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for row, (kind, unit, key) in enumerate([("acc", "(m/s²)²/Hz", "accelerometer"), ("gyro", "(rad/s)²/Hz", "gyro")]):
        for axis, name in enumerate("xyz"):
            ax = axes[row, axis]
            lg = j[f"log_{key}"][axis]
            sm = j[f"simulated_{key}"][axis]
            ax.semilogy(f, c[f"log_{kind}_{name}"], color="black", lw=1.0,
                        label=f"log hover: σ {lg['sigma']:.3g}, centre {lg['centre_hz']:.0f} Hz")
            ax.semilogy(f, c[f"sim_{kind}_{name}"], color="tab:red", lw=0.9,
                        label=f"simulated: σ {sm['sigma']:.3g}, centre {sm['centre_hz']:.0f} Hz")
            ax.axvspan(j["band_hz"][0], j["band_hz"][1], color="0.93", zorder=0)
            ax.set_title(f"{key} {name}", fontsize=9)
            ax.set_ylabel(unit)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7, loc="lower left")
    for ax in axes[-1]:
        ax.set_xlabel("f [Hz] (sampled at 200 Hz; shaded: the vibration band)")
    fig.suptitle("In-flight vibration in hover: the log against mambosim's fitted sensor model", fontsize=11)
    fig.tight_layout()
    save(fig, out, "vibration_psd", formats)


def plot_prediction(d, out, formats):
    j = read_json_object(os.path.join(d, "prediction.json"))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (key, label, unit) in zip(axes, [("position", "position error", "m"), ("velocity", "velocity error", "m/s"),
                                             ("attitude", "attitude error", "rad")]):
        for model, color in [("plant", "tab:red"), ("constant_velocity", "0.4")]:
            h = [r["horizon_s"] for r in j["horizons"]]
            v = [r[model][key] for r in j["horizons"]]
            ax.plot(h, v, "o-", color=color, label=model.replace("_", " "))
        ax.set_xlabel("horizon [s]")
        ax.set_ylabel(f"RMS {label} [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("k-step-ahead prediction from the logged state with the logged motor commands", fontsize=11)
    fig.tight_layout()
    save(fig, out, "prediction_error", formats)


def plot_closed_loop(d, out, formats):
    c = read_csv(os.path.join(d, "comparison.csv"))
    j = read_json_object(os.path.join(d, "comparison.json"))
    t = c["t"]
    fig, axes = plt.subplots(2, 2, figsize=(13, 7), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, [-v for v in c["z_ref"]], "k--", lw=0.8, label="reference")
    ax.plot(t, [-v for v in c["z_log"]], color="black", lw=1.0, label="real flight (onboard estimate)")
    ax.plot(t, [-v for v in c["z_sim"]], color="tab:red", lw=0.9, label="simulated (true)")
    ax.set_ylabel("altitude [m]")
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    ax.plot(t, c["yaw_ref"], "k--", lw=0.8, label="reference")
    ax.plot(t, c["yaw_log"], color="black", lw=1.0, label="real flight")
    ax.plot(t, c["yaw_sim"], color="tab:red", lw=0.9, label="simulated")
    ax.set_ylabel("yaw [rad]")
    ax = axes[1, 0]
    ax.plot(t, c["cmd_log"], color="black", lw=0.7, label="real flight")
    ax.plot(t, c["cmd_sim"], color="tab:red", lw=0.7, label="simulated")
    ax.set_ylabel("mean motor command")
    ax.legend(fontsize=8)
    ax = axes[1, 1]
    ax.plot(t, c["x_log"], color="black", lw=1.0, label="x real (onboard estimate)")
    ax.plot(t, c["y_log"], color="black", lw=1.0, ls=":", label="y real")
    ax.plot(t, c["x_sim"], color="tab:red", lw=0.9, label="x simulated (true)")
    ax.plot(t, c["y_sim"], color="tab:red", lw=0.9, ls=":", label="y simulated")
    ax.set_ylabel("horizontal position [m]")
    ax.legend(fontsize=8)
    for a in axes.flat:
        a.grid(alpha=0.3)
    for a in axes[-1]:
        a.set_xlabel("t [s]")
    fig.suptitle("Closed loop against the flight: the log's reference flown by the PID on rolling_spider", fontsize=11)
    fig.tight_layout()
    save(fig, out, "closed_loop", formats)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dirs", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument("--format", default="png")
    a = p.parse_args(argv)
    formats = [f for f in a.format.split(",") if f]
    os.makedirs(a.out, exist_ok=True)
    kinds = [("replay.csv", plot_replay), ("vibration_psd.csv", plot_vibration),
             ("prediction.json", plot_prediction), ("comparison.csv", plot_closed_loop)]
    for d in a.dirs:
        plot = next((f for name, f in kinds if os.path.exists(os.path.join(d, name))), None)
        if plot is None:
            print(f"plot_hardware.py: {d}: no replay, vibration, prediction or closed-loop output", file=sys.stderr)
            return 2
        try:
            plot(d, a.out, formats)
        except (JsonFileError, OSError) as e:
            print(f"plot_hardware.py: {e}", file=sys.stderr)
            return 2
        except (KeyError, IndexError, TypeError, ValueError, StopIteration) as e:
            # A file cut short or of another version: which directory, and what was missing.
            print(f"plot_hardware.py: {d}: not a complete output of this mambosim ({type(e).__name__}: {e})",
                  file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
