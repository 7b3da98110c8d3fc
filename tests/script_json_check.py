#!/usr/bin/python3
"""The scripts that read mambosim's JSON outputs refuse a bad one in one line naming the file.

Usage: script_json_check.py MAMBOSIM SOURCE_DIR WORK_DIR

A real run, a real two-run sweep and a real estimator replay of the Rolling Spider example flight;
then copies of them with metrics.json, sweep.json, tune.json or replay.json cut short, null, an
array or not UTF-8. scripts/plot.py, plot_runs.py, plot_hardware.py and drift-test must exit
non-zero with one line naming the file (no Python traceback) and write no figure;
scripts/check-identical must report a cut-short sweep.json as a difference of that file.
"""
import importlib.machinery
import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

PY = "/usr/bin/python3"


def run(*args, ok=(0,)):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if r.returncode not in ok:
        sys.exit(f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


# What a bad JSON file holds, and what the message must say of it.
BAD = {
    "cut": (None, "not valid JSON"),  # the first 40 bytes of the real file
    "null": (b"null\n", "expected a JSON object, got null"),
    "array": (b"[1, 2]\n", "expected a JSON object, got an array"),
    "latin1": (b'{"scenario": "caf\xe9"}\n', "not UTF-8 text (byte 0xE9"),
}


def spoil(src_dir, dst_dir, name, kind):
    """A copy of src_dir at dst_dir whose file `name` is bad in the way `kind` says."""
    shutil.rmtree(dst_dir, ignore_errors=True)
    shutil.copytree(src_dir, dst_dir)
    path = dst_dir / name
    content, _ = BAD[kind]
    path.write_bytes(path.read_bytes()[:40] if content is None else content)
    return path


def expect_refusal(errors, what, r, path, want, wrote):
    """Exit non-zero, one stderr line naming `path` and saying `want`, no traceback, nothing written."""
    lines = r.stderr.strip().splitlines()
    if r.returncode == 0 or len(lines) != 1 or str(path) not in lines[0] or want not in lines[0] \
            or "Traceback" in r.stderr or wrote.exists():
        errors.append(f"{what}: exit {r.returncode}, wrote {wrote.exists()}, stderr {r.stderr.strip()!r}; "
                      f"want one line naming {path}: ... {want}")


def main():
    mambosim, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    scripts = source / "scripts"
    good_run = work / "run"
    run(mambosim, "run", source / "scenarios/hover.yaml", "--set", "duration=1", "--out", good_run, "--quiet")
    sweep_file = work / "sweep.yaml"
    sweep_file.write_text(f"name: two\nscenario: {source / 'scenarios/hover.yaml'}\ncontroller: pid\n"
                          "overrides: {duration: 1}\ngrid:\n  vehicle.mass: [0.06, 0.063]\n")
    good_sweep = work / "sweep"
    run(mambosim, "sweep", sweep_file, "--out", good_sweep, "--quiet", "--jobs", "1")
    good_replay = work / "replay"
    run(mambosim, "replay", source / "tests/data/rolling_spider/RSdata_exampleflight.mat",
        "--mapping", source / "configs/logs/rolling_spider.yaml",
        "--scenario", source / "scenarios/rolling_spider_flight.yaml", "--out", good_replay)

    errors = []
    for kind, (_, want) in BAD.items():
        # plot.py and plot_runs.py on a run whose metrics.json is bad
        bad = work / f"run_{kind}"
        path = spoil(good_run, bad, "metrics.json", kind)
        figs = work / f"figs_{kind}"
        expect_refusal(errors, f"plot.py, metrics.json {kind}", run(PY, scripts / "plot.py", bad, "--out", figs, ok=(2,)),
                       path, want, figs)
        png = work / f"runs_{kind}.png"
        expect_refusal(errors, f"plot_runs.py, metrics.json {kind}",
                       run(PY, scripts / "plot_runs.py", bad, "--out", png, ok=(2,)), path, want, png)
        # plot.py on a sweep whose sweep.json is bad, and on a tune directory with a bad tune.json
        bad = work / f"sweep_{kind}"
        path = spoil(good_sweep, bad, "sweep.json", kind)
        expect_refusal(errors, f"plot.py, sweep.json {kind}", run(PY, scripts / "plot.py", bad, "--out", figs, ok=(2,)),
                       path, want, figs)
        bad = work / f"tune_{kind}"
        bad.mkdir()
        (bad / "tune.json").write_text('{"name": "t", "objective": {"metric": "rmse_position_3d_m"}, "best"')
        path = spoil(bad, work / f"tune_{kind}_bad", "tune.json", kind)
        expect_refusal(errors, f"plot.py, tune.json {kind}",
                       run(PY, scripts / "plot.py", path.parent, "--out", figs, ok=(2,)), path, want, figs)
        # plot_hardware.py on a replay whose replay.json is bad
        bad = work / f"replay_{kind}"
        path = spoil(good_replay, bad, "replay.json", kind)
        hw_figs = work / f"hw_figs_{kind}"
        r = run(PY, scripts / "plot_hardware.py", bad, "--out", hw_figs, ok=(2,))
        expect_refusal(errors, f"plot_hardware.py, replay.json {kind}", r, path, want, hw_figs / "replay_estimate.png")

    # plot_hardware.py on a replay.json that parses but lacks what it draws: one line naming the directory
    bad = work / "replay_partial"
    spoil(good_replay, bad, "replay.json", "null").write_text('{"compare_from_s": 0}')
    r = run(PY, scripts / "plot_hardware.py", bad, "--out", work / "hw_partial", ok=(2,))
    expect_refusal(errors, "plot_hardware.py, replay.json without signals", r, bad, "not a complete output",
                   work / "hw_partial" / "replay_estimate.png")

    # drift-test over a mambosim whose metrics.json came out cut short
    wrapper = work / "mambosim-cut"
    wrapper.write_text(f'#!/bin/sh\n"{mambosim}" "$@" || exit $?\nout=""\nwhile [ $# -gt 0 ]; do '
                       '[ "$1" = --out ] && out=$2; shift; done\nhead -c 40 "$out/metrics.json" > "$out/m" && '
                       'mv "$out/m" "$out/metrics.json"\n')
    wrapper.chmod(0o755)
    r = run(PY, scripts / "drift-test", "--mambosim", wrapper, "--duration", "2", "--period", "1", ok=(1, 2))
    lines = r.stderr.strip().splitlines()
    if len(lines) != 1 or "metrics.json: not valid JSON" not in lines[0] or "Traceback" in r.stderr:
        errors.append(f"drift-test on a cut-short metrics.json: exit {r.returncode}, stderr {r.stderr.strip()!r}")

    # check-identical: a cut-short sweep.json is a difference of that file, not a crash
    loader = importlib.machinery.SourceFileLoader("check_identical", str(scripts / "check-identical"))
    spec = importlib.util.spec_from_loader("check_identical", loader)
    check = importlib.util.module_from_spec(spec)
    loader.exec_module(check)
    checker = check.Checker()
    checker.sweep_dir("sweep two", good_sweep, spoil(good_sweep, work / "sweep_cut_new", "sweep.json", "cut").parent)
    if len(checker.problems) != 1 or "sweep two/sweep.json: " not in checker.problems[0] \
            or "not valid JSON" not in checker.problems[0]:
        errors.append(f"check-identical on a cut-short sweep.json: {checker.problems}")
    checker = check.Checker()
    checker.sweep_dir("sweep two", good_sweep, good_sweep)
    if checker.problems:
        errors.append(f"check-identical on two equal sweeps: {checker.problems}")

    for e in errors:
        print("FAIL:", e, file=sys.stderr)
    if errors:
        return 1
    print(f"script_json_check: ok ({len(BAD)} kinds of bad file × 5 readers, drift-test, check-identical)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
