#!/usr/bin/env python3
"""Means ± standard deviations of a seed sweep's tracking RMSE, per controller, beside the
nominal (perfect-world) runs: the README's hardware_like table and figure.

  scripts/hardware_stats.py OUT/summary.csv \
      --nominal pid=runs/paper_lemniscate-pid/metrics.json ... [--figure docs/hardware_like.png]

Reads summary.csv (one row per run, `controller` and `rmse_{x,y,z,3d}_m` columns); runs that did
not complete are counted and left out of the statistics. The standard deviation is the sample
one (n − 1).
"""
import argparse
import csv
import json
import math
import sys

AXES = ["x", "y", "z", "3d"]


def mean_std(values):
    n = len(values)
    m = sum(values) / n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else float("nan")
    return m, s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("summary")
    ap.add_argument("--nominal", action="append", default=[], metavar="CONTROLLER=metrics.json")
    ap.add_argument("--figure")
    a = ap.parse_args()

    runs = {}
    failed = {}
    with open(a.summary, newline="") as f:
        for row in csv.DictReader(f):
            c = row["controller"]
            if row["status"] != "completed":
                failed[c] = failed.get(c, 0) + 1
                continue
            runs.setdefault(c, []).append({ax: float(row[f"rmse_{ax}_m"]) for ax in AXES})
    nominal = {}
    for spec in a.nominal:
        c, path = spec.split("=", 1)
        m = json.load(open(path))["rmse_position_m"]
        nominal[c] = {ax: m[ax] for ax in AXES}

    stats = {c: {ax: mean_std([r[ax] for r in rs]) for ax in AXES} for c, rs in runs.items()}
    print("| controller | runs | nominal RMSE 3-D (mm) | hardware-like RMSE x (mm) | y (mm) | z (mm) | 3-D (mm) | 3-D / nominal |")
    print("|---|---|---|---|---|---|---|---|")
    for c in runs:
        s = stats[c]
        cell = lambda ax: f"{1e3 * s[ax][0]:.1f} ± {1e3 * s[ax][1]:.1f}"
        nom = nominal.get(c, {}).get("3d")
        ratio = f"{s['3d'][0] / nom:.0f}×" if nom else "–"
        nom_text = f"{1e3 * nom:.2f}" if nom else "–"
        runs_text = f"{len(runs[c])}" + (f" (+{failed[c]} not completed)" if c in failed else "")
        print(f"| {c} | {runs_text} | {nom_text} | {cell('x')} | {cell('y')} | {cell('z')} | {cell('3d')} | {ratio} |")

    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        ctrls = list(runs)
        fig, ax = plt.subplots(figsize=(7.5, 3.6))
        width = 0.8 / (len(AXES) + 1)
        for i, axis in enumerate(AXES):
            xs = [j + (i - len(AXES) / 2) * width for j in range(len(ctrls))]
            ax.bar(xs, [1e3 * stats[c][axis][0] for c in ctrls], width, yerr=[1e3 * stats[c][axis][1] for c in ctrls],
                   capsize=3, label=f"hardware-like, {axis}")
        xs = [j + (len(AXES) / 2) * width for j in range(len(ctrls))]
        ax.bar(xs, [1e3 * nominal.get(c, {}).get("3d", float("nan")) for c in ctrls], width, color="black",
               label="nominal, 3-D")
        ax.set_xticks(range(len(ctrls)))
        ax.set_xticklabels(ctrls)
        ax.set_yscale("log")
        ax.set_ylabel("position RMSE (mm), mean ± std")
        ax.set_title(f"Paper lemniscate, hardware-like Mambo, {min(len(r) for r in runs.values())} seeds")
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
