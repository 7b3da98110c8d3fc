#!/usr/bin/python3
"""`mambosim view` end to end: the page it writes, opened in headless Chromium (viewer_browser.js).

Usage: viewer_browser_check.py MAMBOSIM SOURCE_DIR NODE_MODULES WORK_DIR

Flies the paper lemniscate with the PID and TG-ELQR (25 s each) and hardware_like with TG-ELQR
with integral action (the Simulink estimator in the loop, turbulence: estimate-vs-truth and wind
plots), writes a page of the two and a page of the one, and has Chromium check each: no console
error, nothing fetched, every run loaded, a canvas that is not blank, the slider moving every
vehicle to where its timeseries.csv says it was. The screenshots stay in WORK_DIR
(viewer_two_runs.png, viewer_hardware_like.png). Also: the page is one file that references
nothing outside itself, a 25 s two-run page stays small, and bad input exits 2 writing nothing.
Skipped (77) without chromium or the viewer's npm packages, except under CI=true.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

PALETTE = ["#1f77b4", "#d62728", "#2ca02c"]
MAX_TWO_RUN_BYTES = 2_500_000


def run(*args, ok=(0,), env=None):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, env=env)
    if r.returncode not in ok:
        sys.exit(f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def skip(why):
    if os.environ.get("CI") == "true":
        sys.exit(f"viewer_browser: {why}")
    print(f"viewer_browser: skipped: {why}")
    sys.exit(77)


def positions(run_dir, times):
    """The vehicle's NED position at each time, linearly between the rows of timeseries.csv."""
    with open(run_dir / "timeseries.csv", newline="") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    out = []
    for t in times:
        i = max(k for k, r in enumerate(rows) if r["t"] <= t)
        a, b = rows[i], rows[min(i + 1, len(rows) - 1)]
        f = 0 if b["t"] == a["t"] else (t - a["t"]) / (b["t"] - a["t"])
        out.append([a[c] + f * (b[c] - a[c]) for c in ("x", "y", "z")])
    return out


def main():
    mambosim, source, node_modules, work = (Path(a).resolve() for a in sys.argv[1:5])
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        skip("chromium is not installed (scripts/setup-deps installs it)")
    if not (node_modules / "puppeteer-core").is_dir():
        skip(f"no {node_modules}/puppeteer-core (the viewer was not bundled: npm missing at build time?)")
    node = shutil.which("node") or shutil.which("nodejs")
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    scen = source / "scenarios"
    pid, tg, hw = work / "pid", work / "tgelqr", work / "hardware_like"
    run(mambosim, "run", scen / "paper_lemniscate.yaml", "--controller", "pid", "--out", pid, "--quiet")
    run(mambosim, "run", scen / "paper_lemniscate.yaml", "--controller", "tgelqr", "--out", tg, "--quiet")
    run(mambosim, "run", scen / "hardware_like.yaml", "--controller", "tgelqr_integral", "--out", hw, "--quiet")

    errors = []
    two, one = work / "view_two_runs.html", work / "view_hardware_like.html"
    r = run(mambosim, "view", pid, tg, "--out", two)
    print(r.stdout.strip())
    run(mambosim, "view", hw, "--out", one)
    size = two.stat().st_size
    print(f"two 25 s runs: {size} bytes")
    if size > MAX_TWO_RUN_BYTES:
        errors.append(f"{two}: {size} bytes for two 25 s runs, expected at most {MAX_TWO_RUN_BYTES}")
    text = two.read_text()
    for needle in ("<script src", "<link", "@import", "url(http"):
        if needle in text:
            errors.append(f"{two}: references something outside itself ({needle})")

    # Bad input: not a run directory; --label count; nothing written either way.
    bad = work / "bad.html"
    for args in ([work, "--out", bad], [pid, tg, "--label", "only one", "--out", bad]):
        r = run(mambosim, "view", *args, ok=(2,))
        if bad.exists():
            errors.append(f"view {args}: exit 2 but wrote {bad}")
        if "mambosim: error:" not in r.stderr:
            errors.append(f"view {args}: no error message ({r.stderr!r})")

    env = dict(os.environ, NODE_PATH=str(node_modules), CHROMIUM=chromium)
    times = [0.0, 3.3, 7.77, 12.5, 20.0, 24.99]
    cases = [
        (two, [pid, tg], ["pid", "tgelqr"], 5, work / "viewer_two_runs.png", 12.0, None),
        (one, [hw], ["tgelqr_integral"], 5 + 4 + 1, work / "viewer_hardware_like.png", 12.0, "estimate vs truth"),
    ]
    for page, dirs, labels, charts, shot, shot_t, scroll in cases:
        expect = {
            "labels": labels, "charts": charts, "colors": PALETTE[:len(dirs)], "tolerance_m": 0.002,
            "screenshot_t": shot_t, "scroll_to": scroll,
            "probes": [{"t": t, "positions": [p[k] for p in [positions(d, times) for d in dirs]]}
                       for k, t in enumerate(times)],
        }
        expect_file = page.with_suffix(".expect.json")
        expect_file.write_text(json.dumps(expect))
        r = subprocess.run([node, str(source / "tests" / "viewer_browser.js"), str(page), str(shot), str(expect_file)],
                           capture_output=True, text=True, env=env, timeout=600)
        print(r.stdout + r.stderr)
        if r.returncode == 77:
            skip("chromium could not be started")
        if r.returncode != 0:
            errors.append(f"{page.name} in Chromium: exit {r.returncode}")
        elif not shot.is_file() or shot.stat().st_size < 20000:
            errors.append(f"{shot}: no screenshot")
    for e in errors:
        print(f"FAIL: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
