#!/usr/bin/python3
"""scripts/drift-test against its own definition, and the drift it exists to show.

Usage: drift_test_check.py MAMBOSIM SOURCE_DIR WORK_DIR

1. Two lemniscate periods of TG-ELQR on hardware_like_indoor (seed 1) through the script, and the
   same run through `mambosim run` with the RMSE per period computed here from timeseries.csv:
   equal to 1e-12 (the script's windows, columns and means are what its --help says).
2. The physics (docs/hardware.md §7): with the shipped, data-derived sensors the horizontal RMSE of
   the second period is within 1.3× the first's (measured 0.168 → 0.183 m); with the old assumed
   residual biases and no vibration or calibration it grows more than 2× (0.139 → 0.371 m): the
   tilt integrated from the 1e-3 rad/s gyro residual. Altitude stays 0.25–0.30 m in both (the sag).
3. Bad usage exits 2; a scenario that is not a lemniscate needs --period.
"""
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

OLD_SENSORS = ["estimator.calibration.enabled=false", "estimator.gyro.vibration.sigma=[0,0,0]",
               "estimator.accelerometer.vibration.sigma=[0,0,0]", "estimator.gyro.bias=[0.001,-0.001,0.0005]",
               "estimator.accelerometer.bias=[0.02,-0.02,0.03]"]


def fail(msg):
    sys.exit(f"drift_test_check: {msg}")


def drift(script, mambosim, *args):
    r = subprocess.run([sys.executable, str(script), "--mambosim", mambosim, "--json", *args], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"drift-test {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return json.loads(r.stdout)


def main():
    mambosim, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    script = source / "scripts" / "drift-test"
    scenario = source / "scenarios" / "hardware_like_indoor.yaml"
    period = 2.0 * math.pi / 0.5
    duration = 25.2  # s, two periods (25.13 s) and a little: a whole number of control periods

    # 1. The script's numbers are the RMSE of timeseries.csv's ex, ey, ez over [i T, (i + 1) T).
    got = drift(script, mambosim, "--scenario", str(scenario), "--duration", str(duration))
    if got["status"] != "completed" or len(got["periods"]) != 2 or abs(got["period_s"] - period) > 1e-12:
        fail(f"unexpected result: {got}")
    out = work / "run"
    cmd = [mambosim, "run", str(scenario), "--controller", "tgelqr", "--out", str(out), "--quiet",
           "--set", f"duration={duration}", "--set", "estimator.seed=1", "--set", "wind.dryden.seed=1"]
    subprocess.run(cmd, check=True)
    with open(out / "timeseries.csv", newline="") as f:
        rows = [(float(d["t"]), float(d["ex"]), float(d["ey"]), float(d["ez"])) for d in csv.DictReader(f)]
    for i, p in enumerate(got["periods"]):
        seg = [r for r in rows if i * period <= r[0] < (i + 1) * period]
        h = math.sqrt(sum(x * x + y * y for _, x, y, _ in seg) / len(seg))
        z = math.sqrt(sum(e * e for *_, e in seg) / len(seg))
        if abs(h - p["horizontal_rmse_m"]) > 1e-12 or abs(z - p["altitude_rmse_m"]) > 1e-12:
            fail(f"period {i + 1}: script {p}, recomputed horizontal {h}, altitude {z}")

    # 2. No drift with the data-derived sensors; drift with the old assumed residuals.
    now = [p["horizontal_rmse_m"] for p in got["periods"]]
    old = drift(script, mambosim, "--scenario", str(scenario), "--duration", str(duration),
                *[a for s in OLD_SENSORS for a in ("--set", s)])
    before = [p["horizontal_rmse_m"] for p in old["periods"]]
    print(f"horizontal RMSE per period: now {now[0]:.3f} -> {now[1]:.3f} m, old sensors {before[0]:.3f} -> {before[1]:.3f} m")
    if not now[1] < 1.3 * now[0]:
        fail(f"the data-derived sensors drift: {now}")
    if not before[1] > 2.0 * before[0]:
        fail(f"the old sensors no longer drift: {before}")
    for p in got["periods"] + old["periods"]:
        if not 0.25 < p["altitude_rmse_m"] < 0.30:
            fail(f"altitude RMSE {p['altitude_rmse_m']} outside the sag's 0.25-0.30 m")

    # 3. Usage errors.
    for bad in (["--duration", "-1"], ["--scenario", str(source / "scenarios" / "hover.yaml")],
                ["--scenario", str(scenario), "--duration", "10", "--period", "20"]):
        r = subprocess.run([sys.executable, str(script), "--mambosim", mambosim, *bad], capture_output=True, text=True)
        if r.returncode != 2:
            fail(f"{bad}: exit {r.returncode}, expected 2")
    print("drift_test_check: ok")


if __name__ == "__main__":
    main()
