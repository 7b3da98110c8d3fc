#!/usr/bin/python3
"""scripts/plot.py renders every kind of figure from real outputs.

Usage: plot_check.py MAMBOSIM SOURCE_DIR WORK_DIR

Flies the paper lemniscate (shortened to 6 s) with both controllers and with a heavier PID plant,
the pid_mass_wind sweep and a small tune (the plant mass under TG-ELQR, 6 evaluations); renders the
run, sweep and tune figures as PNG and PDF; checks each file
exists, is not trivially small and has a valid PNG / PDF header; checks the default labels say
what differs between the runs; and checks bad input exits 2 writing nothing. scripts/plot_runs.py
draws the runs too. Both scripts refuse a name of before the renames (CHANGELOG.md "Renamed":
a --metric option, a run, sweep or tune directory written with the old names) naming
the new one, and plot.py's rename tables say what mambosim and scripts/check-identical say.
"""
import contextlib
import importlib.machinery
import importlib.util
import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

# A rendered figure with axes, lines and text is tens of kB; an empty canvas is a few.
MIN_BYTES = 8000
RUN_FIGURES = ["path3d", "position", "error", "attitude", "rates", "motors"]
ESTIMATION_FIGURES = ["estimation", "estimation_attitude", "sensors", "wind"]


def run(*args, ok=(0,)):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if r.returncode not in ok:
        sys.exit(f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def check_file(errors, p):
    if not p.is_file():
        errors.append(f"{p}: missing")
        return
    head = p.read_bytes()[:8]
    size = p.stat().st_size
    want = b"\x89PNG\r\n\x1a\n" if p.suffix == ".png" else b"%PDF-"
    if not head.startswith(want):
        errors.append(f"{p}: not a {p.suffix} file (header {head!r})")
    if size < MIN_BYTES:
        errors.append(f"{p}: {size} bytes, expected ≥ {MIN_BYTES}")


def rewrite(src, dst, edit):
    """A copy of directory src at dst with edit(dst) applied: an output as an older version wrote it."""
    shutil.copytree(src, dst)
    edit(dst)
    return dst


def replace_in(path, old, new):
    path.write_text(path.read_text().replace(old, new))


def check_renames(errors, mambosim, source, mod, work, runs, sweep, tune):
    # plot.py's tables are the ones mambosim refuses old names with and check-identical maps.
    loader = importlib.machinery.SourceFileLoader("check_identical", str(source / "scripts/check-identical"))
    check_identical = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(check_identical)
    if mod.RENAMED_METRICS != check_identical.METRIC_RENAMES:
        errors.append(f"plot.py RENAMED_METRICS {mod.RENAMED_METRICS} != check-identical {check_identical.METRIC_RENAMES}")
    if mod.RENAMED_COLUMNS != check_identical.TIMESERIES_RENAMES:
        errors.append(f"plot.py RENAMED_COLUMNS {mod.RENAMED_COLUMNS} != check-identical "
                      f"{check_identical.TIMESERIES_RENAMES}")
    for old, new in mod.RENAMED_METRICS.items():
        if "." in old:  # a key nested in an old metrics.json: mambosim compare refuses the file
            d = work / f"old_metrics_{old}"
            d.mkdir()
            outer, inner = old.split(".")
            (d / "metrics.json").write_text(json.dumps({"controller": "pid", "status": "completed", outer: {inner: 0.1}}))
            r = run(mambosim, "compare", d, d, ok=(2,))
            want = f"({old} is now {new})"
        else:  # a summary.csv column: mambosim stats refuses the option
            r = run(mambosim, "stats", sweep, "--metric", old, ok=(2,))
            want = f"{old} was renamed {new}"
        if want not in r.stderr:
            errors.append(f"mambosim says {r.stderr.strip()!r} of {old}; plot.py's table says {new}")

    # Each old name refused with exit 2 naming the new one, before any figure is drawn (the good
    # directory given first would otherwise have been drawn).
    old_run = rewrite(runs[0], work / "old_run",
                      lambda d: replace_in(d / "timeseries.csv", ",wx_B,wy_B,wz_B,", ",p,q,r,"))
    old_metrics = rewrite(runs[0], work / "old_metrics", lambda d: replace_in(
        d / "metrics.json", '"rmse_position_3d_m": ', '"rmse_position_m": {"3d": 0}, "unused": '))
    old_sweep = rewrite(sweep, work / "old_sweep",
                        lambda d: replace_in(d / "summary.csv", ",rmse_position_3d_m,", ",rmse_3d_m,"))
    old_tune = rewrite(tune, work / "old_tune", lambda d: replace_in(
        d / "tune.json", '"metric": "rmse_position_3d_m"', '"metric": "rmse_3d_m"'))
    old_held_out = rewrite(tune, work / "old_held_out", lambda d: replace_in(
        d / "held_out_best/summary.csv", ",max_position_error_m,", ",max_error_m,"))
    plot = source / "scripts/plot.py"
    cases = [
        ([runs[1], old_run], old_run / "timeseries.csv", "p is now wx_B"),
        ([runs[1], old_metrics], old_metrics / "metrics.json", "rmse_position_m.3d is now rmse_position_3d_m"),
        ([sweep, old_sweep], old_sweep / "summary.csv", "rmse_3d_m is now rmse_position_3d_m"),
        ([sweep, old_tune], old_tune / "tune.json", "rmse_3d_m is now rmse_position_3d_m"),
        ([sweep, old_held_out], old_held_out / "held_out_best/summary.csv", "max_error_m is now max_position_error_m"),
        ([sweep, "--metric", "rmse_z_m"], "--metric rmse_z_m", "renamed rmse_position_z_m"),
    ]
    for i, (args, where, want) in enumerate(cases):  # plot.py's main in this process: no start-up each
        figs = work / f"old_names_figs{i}"
        stderr = io.StringIO()
        sys.argv = [str(plot), *map(str, args), "--out", str(figs)]
        with contextlib.redirect_stderr(stderr):
            code = mod.main()
        if code != 2 or f"{where}: " not in stderr.getvalue() or want not in stderr.getvalue() or figs.exists():
            errors.append(f"plot.py {args}: exit {code}, {stderr.getvalue().strip()!r}, wrote {figs.exists()}; "
                          f"want exit 2, {where}: ... {want}")
    png = work / "old_names_runs.png"
    r = run("/usr/bin/python3", source / "scripts/plot_runs.py", runs[1], old_metrics, "--out", png, ok=(2,))
    if "rmse_position_m.3d is now rmse_position_3d_m" not in r.stderr or png.exists():
        errors.append(f"plot_runs.py on an old metrics.json: {r.stderr.strip()!r}, wrote {png.exists()}")


def main():
    mambosim, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    plot = source / "scripts/plot.py"
    scenario = source / "scenarios/paper_lemniscate.yaml"
    runs = []
    for name, extra in (("pid", ["--controller", "pid"]), ("tgelqr", ["--controller", "tgelqr"]),
                        ("pid_heavy", ["--controller", "pid", "--set", "vehicle.mass=0.07"])):
        d = work / name
        run(mambosim, "run", scenario, "--set", "duration=6", "--set", "output.decimation=4", *extra, "--out", d, "--quiet")
        runs.append(d)
    sweep = work / "pid_mass_wind"
    run(mambosim, "sweep", source / "scenarios/sweeps/pid_mass_wind.yaml", "--out", sweep, "--quiet")

    tune = work / "tune"
    tune_dir = work / "tune_files"
    tune_dir.mkdir()
    (tune_dir / "runs.yaml").write_text(
        f"scenario: {scenario}\ncontroller: tgelqr\noverrides:\n  controller.model: nominal\n  duration: 4\n"
        "random:\n  samples: 2\n  seed: 3\n  parameters:\n    vehicle.inertia: {scale: {normal: [1, 0.05]}}\n")
    (tune_dir / "mass.yaml").write_text(
        "name: mass_check\nsweep: runs.yaml\nparameters:\n  vehicle.mass: {min: 0.04, max: 0.09, initial: 0.08}\n"
        "objective: {metric: rmse_position_3d_m, failure_value: 10}\noptimizer: {algorithm: sbplx, max_evaluations: 6}\n"
        "held_out: {seed: 4}\n")
    run(mambosim, "tune", tune_dir / "mass.yaml", "--out", tune, "--quiet")

    errors = []
    figs = work / "figs"
    out = run("/usr/bin/python3", plot, *runs, sweep, tune, "--out", figs).stdout.split()
    expected = [figs / f"{n}.{e}" for n in RUN_FIGURES for e in ("png", "pdf")]
    for kind in ("rmse_position_3d_m_vs_vehicle_mass", "rmse_position_3d_m_heatmap", "rmse_position_3d_m_box"):
        expected += [figs / f"pid_mass_wind_{kind}.{e}" for e in ("png", "pdf")]
    for kind in ("convergence", "held_out"):
        expected += [figs / f"mass_check_{kind}.{e}" for e in ("png", "pdf")]
    for p in expected:
        check_file(errors, p)
    if sorted(out) != sorted(map(str, expected)):
        errors.append(f"plot.py listed {sorted(out)}, expected {sorted(map(str, expected))}")

    # Default labels: what differs between the runs' resolved.yaml.
    spec = importlib.util.spec_from_file_location("plot", plot)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    loaded = [mod.load_run(str(d)) for d in runs]
    labels = mod.default_labels(loaded)
    if labels != ["pid, vehicle.mass=0.063", "tgelqr, vehicle.mass=0.063", "pid, vehicle.mass=0.07"]:
        errors.append(f"default labels {labels}")
    if mod.default_labels([loaded[0], loaded[2]]) != ["pid, vehicle.mass=0.063", "pid, vehicle.mass=0.07"]:
        errors.append(f"default labels of two PID runs {mod.default_labels([loaded[0], loaded[2]])}")
    if mod.default_labels([loaded[0], loaded[1]]) != ["pid", "tgelqr"]:
        errors.append(f"default labels of pid/tgelqr {mod.default_labels([loaded[0], loaded[1]])}")

    # A run with the estimator in the loop and wind: the estimation, sensor and wind figures too;
    # beside a run of another scenario, labels name the scenario instead of every differing key.
    hw = work / "hardware_like"
    run(mambosim, "run", source / "scenarios/hardware_like.yaml", "--controller", "tgelqr_integral", "--set", "duration=3",
        "--out", hw, "--quiet")
    hw_figs = work / "hw_figs"
    out = run("/usr/bin/python3", plot, hw, runs[0], "--out", hw_figs, "--format", "png").stdout.split()
    want = sorted(str(hw_figs / f"{n}.png") for n in RUN_FIGURES + ESTIMATION_FIGURES)
    if sorted(out) != want:
        errors.append(f"plot.py on an estimator run listed {sorted(out)}, expected {want}")
    for n in RUN_FIGURES + ESTIMATION_FIGURES:
        check_file(errors, hw_figs / f"{n}.png")
    mixed = mod.default_labels([mod.load_run(str(hw)), loaded[0]])
    if mixed != ["hardware_like, tgelqr_integral", "paper_lemniscate, pid"]:
        errors.append(f"labels of runs of two scenarios {mixed}")
    many = [mod.load_run(str(d)) for d in runs]  # four differing keys: the directories' names
    for r, mass, tc in zip(many, (0.05, 0.06, 0.07), (0.01, 0.02, 0.03)):
        r["resolved"]["vehicle"].update(mass=mass, motor_time_constant=tc, arm_length=mass, rotor_radius=tc)
    if mod.default_labels(many) != [d.name for d in runs]:
        errors.append(f"labels of runs differing in four keys {mod.default_labels(many)}")

    # A run written as timeseries.npy (output.format: npy) loads the same doubles as its CSV twin
    # and is drawn like it.
    npy_run = work / "tgelqr_npy"
    run(mambosim, "run", scenario, "--set", "duration=6", "--set", "output.decimation=4", "--controller", "tgelqr",
        "--set", "output.format=npy", "--out", npy_run, "--quiet")
    a, b = mod.load_run(str(runs[1]))["data"], mod.load_run(str(npy_run))["data"]
    if a.dtype.names != b.dtype.names or any(a[n].tobytes() != b[n].tobytes() for n in a.dtype.names):
        errors.append("timeseries.npy loads other doubles than timeseries.csv")
    npy_figs = work / "npy_figs"
    out = run("/usr/bin/python3", plot, npy_run, "--out", npy_figs).stdout.split()
    if sorted(out) != sorted(str(npy_figs / f"{n}.{e}") for n in RUN_FIGURES for e in ("png", "pdf")):
        errors.append(f"plot.py on an .npy run listed {sorted(out)}")
    for n in RUN_FIGURES:
        for e in ("png", "pdf"):
            check_file(errors, npy_figs / f"{n}.{e}")

    # Bad input: exit 2, a message naming the directory, nothing written.
    bad = work / "bad_figs"
    r = run("/usr/bin/python3", plot, work / "nothing_here", "--out", bad, ok=(2,))
    if "nothing_here" not in r.stderr or bad.exists():
        errors.append(f"bad input: {r.stderr!r}, wrote {bad.exists()}")
    r = run("/usr/bin/python3", plot, runs[0], "--label", "a", "--label", "b", "--out", bad, ok=(2,))
    if "--label" not in r.stderr:
        errors.append(f"--label count: {r.stderr!r}")

    # plot_runs.py: one figure of the runs.
    runs_png = work / "runs.png"
    out = run("/usr/bin/python3", source / "scripts/plot_runs.py", runs[0], runs[1], "--out", runs_png).stdout.split()
    if out != [str(runs_png)]:
        errors.append(f"plot_runs.py listed {out}")
    check_file(errors, runs_png)

    check_renames(errors, mambosim, source, mod, work, runs, sweep, tune)

    if errors:
        print("\n".join(errors))
        sys.exit(1)
    print(f"plot check: {len(expected)} figures rendered and valid")


if __name__ == "__main__":
    main()
