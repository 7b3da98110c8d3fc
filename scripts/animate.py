#!/usr/bin/python3
"""Animate mambosim runs for slides: an MP4 or GIF of the 3-D flight with the reference.

Usage: scripts/animate.py RUN_DIR [RUN_DIR ...] --out flight.mp4|flight.gif
         [--fps 20] [--speed 1] [--start S] [--end S] [--label TEXT]... [--size WxH] [--dpi 100]
         [--vehicle-scale K]

Each RUN_DIR is what `mambosim run` writes (timeseries.csv or .npy, metrics.json, resolved.yaml).
Left, the 3-D path (north, east, altitude): the reference black and dashed (one per scenario),
each run's whole path faint and its trail so far solid, and each vehicle at the frame's time: its
two arms in the run's colour, the nose (body x axis) in yellow, its four rotor discs coloured by their speed
(blue at the command minimum → red at the maximum), drawn `--vehicle-scale` times its size (default:
15 % of the scene's width) so that it can be seen. Right, the 3-D position error of every run against
time with a cursor at the frame's time. A time label, and a legend below, off the data.

Frames are taken every `speed/fps` simulated seconds between --start and --end (default the whole
run): the default 20 frames/s at real speed make a 25 s run 500 frames. The encoder is Debian's
ffmpeg, through matplotlib's FFMpegWriter: H.264 (yuv420p) for .mp4, a palette-optimised GIF for .gif.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot import PlotError, default_labels, load_run, references, ref_style  # noqa: E402


def rotation_matrices(d):
    """Body → NED rotation of every sample, from the unit quaternion (qw, qx, qy, qz) columns."""
    w, x, y, z = (d[k] for k in ("qw", "qx", "qy", "qz"))
    n = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=-2)


def to_plot(p):
    """NED → the plot's axes: north, east, altitude (−down)."""
    p = np.asarray(p, dtype=float)
    return p[..., 0], p[..., 1], -p[..., 2]


def vehicle_geometry(vehicle):
    """Rotor centres (FRD, m) of the X layout: 1 front-left, 2 front-right, 3 rear-right, 4 rear-left
    (the viewer's and the motor mixer's numbering), the rotor radius, and the rotor speed range."""
    arm = float(vehicle.get("arm_length", 0.0624))
    s = arm / math.sqrt(2.0)
    rotors = np.array([[s, -s, 0.0], [s, s, 0.0], [-s, s, 0.0], [-s, -s, 0.0]])
    radius = float(vehicle.get("rotor_radius", 0.033))
    k = float(vehicle.get("command_to_speed_sq", 0.0))
    lo, hi = vehicle.get("command_min"), vehicle.get("command_max")
    speeds = (math.sqrt(k * lo), math.sqrt(k * hi)) if k > 0 and lo is not None and hi is not None else None
    return arm, rotors, radius, speeds


def parse_size(text):
    try:
        w, h = (float(v) for v in text.lower().split("x"))
    except ValueError:
        raise PlotError(f"--size {text}: expected WIDTHxHEIGHT in inches, e.g. 12.8x7.2")
    if not (w > 0 and h > 0):
        raise PlotError(f"--size {text}: expected positive sizes")
    return w, h


class Animation:
    def __init__(self, runs, labels, args):
        self.runs, self.labels = runs, labels
        t0 = min(float(r["data"]["t"][0]) for r in runs)
        t1 = max(float(r["data"]["t"][-1]) for r in runs)
        start = t0 if args.start is None else args.start
        end = t1 if args.end is None else args.end
        if not (t0 <= start < end):
            raise PlotError(f"--start {start:g} / --end {end:g}: expected {t0:g} ≤ start < end (the runs span "
                            f"{t0:g} … {t1:g} s)")
        step = args.speed / args.fps
        self.times = np.arange(start, min(end, t1) + 0.5 * step, step)
        self.times = self.times[self.times <= min(end, t1) + 1e-9]
        self.colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        # Text scaled with the figure (laid out for 12.8 × 7.2 in), so that a small GIF stays legible.
        self.fs = max(6.0, 10.0 * min(args.size[0] / 12.8, args.size[1] / 7.2))
        plt.rcParams.update({"font.size": self.fs, "axes.titlesize": self.fs * 1.1, "axes.labelsize": self.fs,
                             "xtick.labelsize": self.fs * 0.9, "ytick.labelsize": self.fs * 0.9})
        self.fig = plt.figure(figsize=args.size)
        self.ax = self.fig.add_axes([0.0, 0.12, 0.62, 0.84], projection="3d")
        self.err = self.fig.add_axes([0.70, 0.22, 0.27, 0.64])
        self.scene(args.vehicle_scale)
        self.error_panel()
        self.clock = self.fig.text(0.02, 0.90, "", fontsize=self.fs * 1.3, family="monospace", va="top")
        handles, labs = self.ax.get_legend_handles_labels()
        self.fig.legend(handles, labs, loc="lower center", ncol=min(len(labs), 4), fontsize=self.fs * 0.9,
                        frameon=False)

    def scene(self, vehicle_scale):
        ax = self.ax
        everything = []
        for k, (r, lab) in enumerate(references(self.runs)):
            d = r["data"]
            ax.plot(*to_plot(np.stack([d["ref_x"], d["ref_y"], d["ref_z"]], axis=1)), **ref_style(lab, k))
            everything.append(np.stack([d["ref_x"], d["ref_y"], d["ref_z"]], axis=1))
        self.items = []
        for i, (r, lab) in enumerate(zip(self.runs, self.labels)):
            d = r["data"]
            c = self.colors[i % len(self.colors)]
            p = np.stack([d["x"], d["y"], d["z"]], axis=1)
            everything.append(p)
            ax.plot(*to_plot(p), color=c, lw=0.8, alpha=0.25)
            trail, = ax.plot([], [], [], color=c, lw=1.6, label=lab)
            arms = [ax.plot([], [], [], color=c, lw=3.0, zorder=20)[0] for _ in range(2)]  # the run's colour
            nose, = ax.plot([], [], [], color="#e0b000", lw=3.0, zorder=21)
            discs = [ax.plot([], [], [], lw=2.0, zorder=22)[0] for _ in range(4)]
            self.items.append(dict(d=d, p=p, R=rotation_matrices(d), trail=trail, arms=arms, nose=nose, discs=discs,
                                   geometry=vehicle_geometry(r["resolved"].get("vehicle", {}))))
        allp = np.concatenate(everything)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        span = float(np.max(hi - lo))
        span = span if span > 1e-3 else 1.0
        centre = 0.5 * (lo + hi)
        # Equal scales on all three axes (a circle looks round), the box a little larger than the paths.
        half = 0.55 * span
        cx, cy, cz = to_plot(centre)
        ax.set_xlim(cx - half, cx + half)
        ax.set_ylim(cy - half, cy + half)
        ax.set_zlim(cz - half, cz + half)
        ax.set_box_aspect((1, 1, 1), zoom=1.0)
        ax.set(xlabel="north x [m]", ylabel="east y [m]", zlabel="altitude −z [m]")
        arm = self.items[0]["geometry"][0]
        self.scale = vehicle_scale if vehicle_scale else max(1.0, 0.15 * span / (2 * arm))
        scen = ", ".join(dict.fromkeys(r["metrics"].get("scenario", "run") for r in self.runs))
        note = f"vehicle drawn ×{self.scale:.3g}" if self.scale != 1 else "vehicle to scale"
        self.fig.text(0.02, 0.98, f"{scen}   ({note})", fontsize=self.fs * 1.1, va="top")

    def error_panel(self):
        ax = self.err
        values = []
        for i, it in enumerate(self.items):
            d = it["d"]
            e = np.sqrt(d["ex"] ** 2 + d["ey"] ** 2 + d["ez"] ** 2)
            values.append(e)
            ax.plot(d["t"], e, color=self.colors[i % len(self.colors)], lw=1.0)
        pos = np.concatenate([v[v > 0] for v in values]) if values else np.array([])
        if pos.size and pos.max() / max(np.percentile(pos, 5), 1e-12) > 100:  # decades apart: a log axis
            ax.set_yscale("log")
            ax.set_ylim(max(np.percentile(pos, 1), 1e-7), pos.max() * 1.5)
        ax.set_xlim(self.times[0], self.times[-1])
        ax.set(xlabel="t [s]", ylabel="|p − p_ref| [m]", title="position error")
        ax.grid(True, alpha=0.3)
        self.cursor = ax.axvline(self.times[0], color="k", lw=0.8)

    def draw(self, t):
        self.clock.set_text(f"t = {t:6.2f} s")
        self.cursor.set_xdata([t, t])
        for it in self.items:
            d = it["d"]
            tt = d["t"]
            if t < tt[0] or t > tt[-1] + 1e-9:  # before the run, or after it ended (a crash): no vehicle
                n = int(np.searchsorted(tt, t, side="right"))
                it["trail"].set_data_3d(*to_plot(it["p"][:n]))
                for line in it["arms"] + it["discs"] + [it["nose"]]:
                    line.set_data_3d([], [], [])
                continue
            i = min(int(np.searchsorted(tt, t, side="right")) - 1, len(tt) - 1)
            i = max(i, 0)
            f = 0.0 if i + 1 >= len(tt) else (t - tt[i]) / (tt[i + 1] - tt[i])
            p = it["p"][i] + f * (it["p"][min(i + 1, len(tt) - 1)] - it["p"][i])
            R = it["R"][i]
            trail = np.vstack([it["p"][: i + 1], p])
            it["trail"].set_data_3d(*to_plot(trail))
            arm, rotors, radius, speeds = it["geometry"]
            k = self.scale
            world = p + k * rotors @ R.T  # rotor centres in NED
            for a, (m, n) in zip(it["arms"], ((0, 2), (1, 3))):
                a.set_data_3d(*to_plot(np.stack([world[m], world[n]])))
            it["nose"].set_data_3d(*to_plot(np.stack([p, p + k * 1.2 * arm * R[:, 0]])))
            ang = np.linspace(0, 2 * math.pi, 25)
            circle = radius * np.stack([np.cos(ang), np.sin(ang), np.zeros_like(ang)], axis=1)
            for r, disc in enumerate(it["discs"]):
                pts = p + k * (rotors[r] + circle) @ R.T
                disc.set_data_3d(*to_plot(pts))
                w = float(d[f"rotor_speed{r + 1}"][i])
                u = 0.5 if not speeds else min(max((w - speeds[0]) / (speeds[1] - speeds[0]), 0.0), 1.0)
                disc.set_color((0.15 + 0.85 * u, 0.25 * (1 - u), 1 - u))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run directories")
    ap.add_argument("--out", required=True, help="the movie: NAME.mp4 or NAME.gif")
    ap.add_argument("--fps", type=float, default=20.0, help="frames per second of the movie (default 20)")
    ap.add_argument("--speed", type=float, default=1.0, help="simulated seconds per second of movie (default 1)")
    ap.add_argument("--start", type=float, help="first frame's time, s (default: the runs' start)")
    ap.add_argument("--end", type=float, help="last frame's time, s (default: the runs' end)")
    ap.add_argument("--label", action="append", help="a run's legend label (one per run, in order)")
    ap.add_argument("--size", default="12.8x7.2", help="figure size WxH in inches (default 12.8x7.2)")
    ap.add_argument("--dpi", type=float, default=100.0, help="pixels per inch (default 100: 1280×720)")
    ap.add_argument("--vehicle-scale", type=float, help="draw the vehicle this many times its size (default: "
                    "15 %% of the scene's width)")
    args = ap.parse_args()
    try:
        ext = os.path.splitext(args.out)[1].lower()
        if ext not in (".mp4", ".gif"):
            raise PlotError(f"--out {args.out}: expected a .mp4 or .gif name")
        if not (args.fps > 0 and args.speed > 0 and args.dpi > 0):
            raise PlotError("--fps, --speed and --dpi must be > 0")
        if args.vehicle_scale is not None and not args.vehicle_scale > 0:
            raise PlotError("--vehicle-scale must be > 0")
        args.size = parse_size(args.size)
        if shutil.which("ffmpeg") is None:
            raise PlotError("ffmpeg not found (Debian: apt-get install ffmpeg; scripts/setup-deps installs it)")
        runs = [load_run(d) for d in args.runs]
        for r in runs:
            missing = [c for c in ("t", "x", "y", "z", "qw", "qx", "qy", "qz", "ref_x", "ref_y", "ref_z", "ex", "ey",
                                   "ez", "rotor_speed1", "rotor_speed2", "rotor_speed3", "rotor_speed4")
                       if c not in r["data"].dtype.names]
            if missing:
                raise PlotError(f"{r['dir']}: timeseries has no column {', '.join(missing)}")
        labels = default_labels(runs)
        if args.label:
            if len(args.label) != len(runs):
                raise PlotError(f"{len(args.label)} --label for {len(runs)} runs")
            labels = args.label
        movie = Animation(runs, labels, args)
        # H.264 frames must have even sides.
        w, h = (int(round(v * args.dpi)) for v in args.size)
        if ext == ".mp4" and (w % 2 or h % 2):
            raise PlotError(f"--size × --dpi = {w}×{h} pixels: H.264 needs even sides")
        writer = animation.FFMpegWriter(fps=args.fps, codec="h264" if ext == ".mp4" else None,
                                        metadata={"comment": "mambosim scripts/animate.py"})
        tmp = os.path.join(os.path.dirname(os.path.abspath(args.out)), f".{os.path.basename(args.out)}.part{ext}")
        try:
            with writer.saving(movie.fig, tmp, args.dpi):
                for t in movie.times:
                    movie.draw(float(t))
                    writer.grab_frame()
            os.replace(tmp, args.out)  # never a half-written movie under the name asked for
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        size = os.path.getsize(args.out)
        print(f"{args.out}: {len(movie.times)} frames, {len(movie.times) / args.fps:.2f} s at {args.fps:g} fps, "
              f"{w}×{h}, {size / 1e6:.2f} MB")
    except PlotError as e:
        print(f"animate.py: {e}", file=sys.stderr)
        return 2
    except (OSError, RuntimeError, subprocess.CalledProcessError) as e:
        print(f"animate.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
