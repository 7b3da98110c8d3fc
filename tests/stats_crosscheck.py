#!/usr/bin/python3
"""`mambosim stats` against an independent computation (numpy, scipy) from summary.csv.

Usage: stats_crosscheck.py MAMBOSIM SOURCE_DIR WORK_DIR

1. Flies scenarios/sweeps/pid_mass_wind.yaml (32 runs), then checks every statistic of every
   metric and group of `stats --json` and of stats.csv against numpy/scipy on summary.csv.
2. Flies tests/sweeps/stats_failures.yaml, where one group's runs crash, and checks that
   those runs are reported apart and that the group ranks below every group that completed.
3. `stats --paired` against numpy/scipy (the differences' mean and Student-t CI, and
   scipy.stats.wilcoxon with its defaults): on pid_mass_wind, the two masses paired by the wind
   and the noise samples (8 pairs per wind: the exact distribution), and on
   tests/sweeps/paired_noise.yaml, PID against TG-ELQR on 60 common noise samples (the normal
   approximation; cvode_steps, an integer, adds tied differences and simulated_time_s only zero
   ones, for which the p-value is null where scipy refuses).
"""
import csv
import json
import math
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
from scipy import stats as sps

# Both sides compute in doubles, in different summation orders: agreement to a few ulps of the
# values' magnitude (relative 1e-12) is round-off. The t quantile (bisection to round-off here,
# scipy's own inverse there) agrees to ~1e-15.
REL_TOL = 1e-12
METRICS_SKIPPED = {"samples"}


def run(*args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"{' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return r


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(a, b, rel_tol=REL_TOL, abs_tol=1e-300)


def t_quantile(p, dof):
    """Student t quantile: scipy's t.ppf is accurate to only ~3e-10 relative (t(0.975, 7):
    2.3646242510103 against 2.3646242515927853 from a 30-digit root of the incomplete beta), so
    one Newton step on scipy's CDF (accurate to round-off) refines it."""
    t0 = float(sps.t.ppf(p, dof))
    return t0 - (float(sps.t.cdf(t0, dof)) - p) / float(sps.t.pdf(t0, dof))


def expected_stats(values):
    x = np.sort(np.array(values, dtype=float))
    n = len(x)
    if n == 0:
        return None
    mean = float(np.mean(x))
    e = {"n": n, "mean": mean, "min": float(x[0]), "max": float(x[-1]),
         "p5": float(np.percentile(x, 5)), "p50": float(np.percentile(x, 50)),
         "p95": float(np.percentile(x, 95)),
         "cvar95": float(np.mean(x[n - max(1, math.ceil(0.05 * n - 1e-9)):]))}
    if n > 1:
        std = float(np.std(x, ddof=1))
        half = t_quantile(0.975, n - 1) * std / math.sqrt(n)
        e.update(std=std, ci95=[mean - half, mean + half])
    else:
        e.update(std=None, ci95=[None, None])
    return e


def load_summary(d):
    with open(d / "summary.csv", newline="") as f:
        return list(csv.DictReader(f))


def check_group(errors, where, got, values):
    e = expected_stats(values)
    if e is None:
        if got["n"] != 0:
            errors.append(f"{where}: n {got['n']}, expected 0")
        return
    for k, v in e.items():
        if k == "ci95":
            ok = close(got[k][0], v[0]) and close(got[k][1], v[1])
        elif k == "n":
            ok = got[k] == v
        else:
            ok = close(got[k], v)
        if not ok:
            errors.append(f"{where}.{k}: mambosim {got[k]}, numpy {v}")


def crosscheck(mambosim, d, group_by, errors, by_option=False):
    rows = load_summary(d)
    metrics = [m for m in rows[0].keys() if m not in METRICS_SKIPPED]
    metrics = metrics[metrics.index("status") + 1: metrics.index("message")]
    args = [mambosim, "stats", str(d), "--json"] + (["--by", ",".join(group_by)] if by_option else [])
    for m in metrics:
        args += ["--metric", m]
    got = json.loads(run(*args).stdout)
    if got["group_by"] != group_by:
        errors.append(f"group_by {got['group_by']}, expected {group_by}")
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in group_by), []).append(r)
    if len(got["groups"]) != len(groups):
        errors.append(f"{len(got['groups'])} groups, expected {len(groups)}")
    csv_rows = {}
    if by_option:  # stats.csv holds the default grouping
        csv_rows = None
    with open(d / "stats.csv", newline="") as f:
        for r in csv.DictReader(f) if csv_rows is not None else []:
            csv_rows[(tuple(r[k] for k in group_by), r["metric"])] = r
    for g in got["groups"]:
        key = tuple(g["values"][k] for k in group_by)
        runs = groups[key]
        done = [r for r in runs if r["status"] == "completed"]
        if g["runs"] != len(runs) or g["completed"] != len(done):
            errors.append(f"{key}: runs/completed {g['runs']}/{g['completed']}, expected {len(runs)}/{len(done)}")
        for m in metrics:
            vals = [float(r[m]) for r in done if r[m] != ""]
            check_group(errors, f"{key}.{m}", g["metrics"][m], vals)
            failed = [float(r[m]) for r in runs if r["status"] != "completed" and r[m] != ""]
            if len(done) < len(runs):
                check_group(errors, f"{key}.not_completed.{m}", g["not_completed"][m], failed)
            if csv_rows is None:
                continue
            c = csv_rows[(key, m)]
            st = g["metrics"][m]
            for col in ("mean", "std", "min", "p5", "p50", "p95", "max", "cvar95"):
                want = "" if st[col] is None else st[col]
                have = float(c[col]) if c[col] != "" else ""
                if have != want:
                    errors.append(f"stats.csv {key}.{m}.{col}: {c[col]}, JSON {st[col]}")
    return got


def paired_crosscheck(mambosim, d, column, a, b, metrics, errors, expect_exact):
    rows = load_summary(d)
    params = list(rows[0].keys())
    params = params[1:params.index("status")]
    args = [mambosim, "stats", str(d), "--json", "--paired", a, b, "--paired-by", column]
    for m in metrics:
        args += ["--metric", m]
    got = json.loads(run(*args).stdout)
    others = [p for p in params if p != column]
    if got["pair_by"] != others:
        errors.append(f"{d.name}: pair_by {got['pair_by']}, expected {others}")
    group_by = got["group_by"]
    runs = {}
    for r in rows:
        if r[column] in (a, b):
            runs.setdefault(r[column], {})[tuple(r[p] for p in others)] = r
    methods = set()
    for c in got["comparisons"]:
        key = {k: c["values"][k] for k in group_by}
        m = c["metric"]
        pairs = [(ra, runs[b][k]) for k, ra in runs[a].items() if k in runs[b] and all(ra[g] == key[g] for g in group_by)]
        both = [(x, y) for x, y in pairs if x["status"] == "completed" and y["status"] == "completed" and x[m] and y[m]]
        where = f"{d.name} {key} {m}"
        if c["pairs"] != len(pairs) or c["both_completed"] != len(both):
            errors.append(f"{where}: pairs {c['pairs']}/{c['both_completed']}, expected {len(pairs)}/{len(both)}")
            continue
        xa = np.array([float(x[m]) for x, _ in both])
        xb = np.array([float(y[m]) for _, y in both])
        diff = xa - xb
        e = expected_stats(list(diff))
        got_d = c["difference"]
        for k in ("mean", "std"):
            if not close(got_d[k], e[k]):
                errors.append(f"{where}: difference {k} {got_d[k]}, numpy {e[k]}")
        if not (close(got_d["ci95"][0], e["ci95"][0]) and close(got_d["ci95"][1], e["ci95"][1])):
            errors.append(f"{where}: difference ci95 {got_d['ci95']}, expected {e['ci95']}")
        if not close(c["a"]["mean"], float(np.mean(xa))) or not close(c["b"]["mean"], float(np.mean(xb))):
            errors.append(f"{where}: means {c['a']['mean']} {c['b']['mean']}")
        if c["a_lower"] != int(np.sum(xa < xb)):
            errors.append(f"{where}: a_lower {c['a_lower']}, expected {int(np.sum(xa < xb))}")
        w = c["wilcoxon"]
        if np.all(diff == 0):
            if w["p_value"] is not None:
                errors.append(f"{where}: p-value {w['p_value']} for all-zero differences (scipy refuses them)")
            continue
        nz = diff[diff != 0]
        ties = len(np.unique(np.abs(nz))) < len(nz)
        if len(diff) <= 50 and ties and not np.any(diff == 0):
            errors.append(f"{where}: tied differences on the exact path; this check needs a case scipy 1.10 computes right")
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref = sps.wilcoxon(diff)  # defaults: zero_method='wilcox', correction=False, method='auto'
        exact = len(diff) <= 50 and not np.any(diff == 0)
        methods.add("exact" if exact else "normal")
        if w["method"] != ("exact" if exact else "normal"):
            errors.append(f"{where}: method {w['method']}, scipy's auto chose {'exact' if exact else 'normal'}")
        if not close(w["statistic"], float(ref.statistic)):
            errors.append(f"{where}: Wilcoxon T {w['statistic']}, scipy {ref.statistic}")
        if not math.isclose(w["p_value"], float(ref.pvalue), rel_tol=1e-12, abs_tol=1e-300):
            errors.append(f"{where}: Wilcoxon p {w['p_value']}, scipy {ref.pvalue}")
    if expect_exact not in methods:
        errors.append(f"{d.name}: no comparison took the {expect_exact} path")
    return got


def main():
    mambosim, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    errors = []

    pmw = work / "pid_mass_wind"
    run(mambosim, "sweep", str(source / "scenarios/sweeps/pid_mass_wind.yaml"), "--out", str(pmw), "--quiet")
    got = crosscheck(mambosim, pmw, ["vehicle.mass", "disturbance.wind"], errors)
    if [g["runs"] for g in got["groups"]] != [8, 8, 8, 8]:
        errors.append("pid_mass_wind: expected 4 groups of 8 runs")

    fail = work / "stats_failures"
    run(mambosim, "sweep", str(source / "tests/sweeps/stats_failures.yaml"), "--out", str(fail), "--quiet")
    crosscheck(mambosim, fail, ["controller", "termination.max_position"], errors)
    got = crosscheck(mambosim, fail, ["controller"], errors, by_option=True)
    by_controller = {g["values"]["controller"]: g for g in got["groups"]}
    crashing = [g for g in got["groups"] if g["completed"] < g["runs"]]
    if not crashing:
        errors.append("stats_failures: expected a group with runs that did not complete")
    for g in crashing:
        if not g["not_completed"]:
            errors.append(f"{g['values']}: not-completed runs not reported apart")
        for other in got["groups"]:
            if other["completed"] == other["runs"] and other["rank"] >= g["rank"]:
                errors.append(f"{g['values']} (rank {g['rank']}, {g['completed']}/{g['runs']} completed) does not rank "
                              f"below {other['values']} (rank {other['rank']}, all completed)")
    if not (by_controller["pid"]["rank"] == 1 and by_controller["tgelqr"]["rank"] == 2):
        errors.append(f"ranks: pid {by_controller['pid']['rank']}, tgelqr {by_controller['tgelqr']['rank']}; expected 1, 2")
    if not by_controller["tgelqr"]["metrics"]["rmse_position_3d_m"]["mean"] < by_controller["pid"]["metrics"]["rmse_position_3d_m"]["mean"]:
        errors.append("stats_failures no longer tests the rule: TG-ELQR's completed run should beat the PID's")

    paired_crosscheck(mambosim, pmw, "vehicle.mass", "0.063", "0.07",
                      ["rmse_position_3d_m", "max_position_error_m", "rms_thrust_n"], errors, "exact")
    noise = work / "paired_noise"
    run(mambosim, "sweep", str(source / "tests/sweeps/paired_noise.yaml"), "--out", str(noise), "--quiet")
    got = paired_crosscheck(mambosim, noise, "controller", "pid", "tgelqr",
                            ["rmse_position_3d_m", "cvode_steps", "simulated_time_s"], errors, "normal")
    steps = [c for c in got["comparisons"] if c["metric"] == "cvode_steps"][0]
    rows = load_summary(noise)
    by = {(r["controller"], r["sensor.seed"]): int(r["cvode_steps"]) for r in rows}
    diffs = [by[("pid", s)] - by[("tgelqr", s)] for c, s in by if c == "pid"]
    if len({abs(d) for d in diffs if d}) == len([d for d in diffs if d]) or steps["wilcoxon"]["n"] <= 50:
        errors.append("paired_noise: cvode_steps no longer tests tied differences on the normal approximation")

    if errors:
        print("\n".join(errors))
        sys.exit(1)
    print("stats cross-check: every statistic matches numpy/scipy")


if __name__ == "__main__":
    main()
