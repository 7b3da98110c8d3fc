"""What a Python controller costs per control call beyond its own work (docs/performance.md).

The trivial controller returns the hover wrench it built once (thrust m g, no torque); the same
controller as a C plugin (tests/plugins/hostile.c, built as libhostile_ok.so) flies the same
flight (asserted: equal metrics). scenarios/hover.yaml, 10 s at 200 Hz: 2001 control calls a run.

    PYTHONPATH=build/release/python python3 bench/python_controller_overhead.py LIBHOSTILE_OK MODE [RUNS]

MODE
  paired  RUNS pairs in this process, a Python run then a C run, process CPU time of each; prints
          the median difference per call, the step's own cost called from Python (timeit), and
          their difference: the crossing (filling the views, taking the GIL, the call, reading
          the four numbers back).
  py, c   RUNS runs of one kind and nothing else, for timing whole processes against each other
          (the difference of the two processes' CPU times / (RUNS * 2001) is the cost per call).
  own     the step's own cost called from Python (timeit, best of 5).
  sensors RUNS pairs on hover.yaml with the onboard estimator (configs/estimators/simulink.yaml): the
          trivial controller on the raw sensors (inputs = "sensors", step(t, estimate, reference,
          sensors)) then on the estimate, process CPU time of each; prints the median difference
          per call: what reading the sensors adds to a call (the readings written into the views'
          buffer, one more argument). The two flights are asserted equal.
  spy, epy RUNS runs of the trivial controller on the sensors (spy) or on the estimate (epy), on
          hover.yaml with the onboard estimator, and nothing else: for timing whole processes
          against each other (farm-bench --vs).
"""
import os
import statistics
import sys
import tempfile
import time
import timeit

import mambosim

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "scenarios", "hover.yaml")


class Trivial:
    """step returns the hover wrench it built once."""

    name = "trivial_py"

    def __init__(self, model, control_period):
        self.command = (model.mass * model.gravity, 0.0, 0.0, 0.0)

    def step(self, t, estimate, reference):
        return self.command


class TrivialSensors(Trivial):
    """The same, declared on the raw sensors (it reads none of them)."""

    name = "trivial_sensors_py"
    inputs = "sensors"

    def step(self, t, estimate, reference, sensors):
        return self.command


def onboard(controller):
    over = {"estimator": os.path.join(HERE, "..", "configs", "estimators", "simulink.yaml")}
    return mambosim.load(SCENARIO, controller=controller, overrides=over)


def sensors_paired(runs):
    est, sen = onboard(Trivial), onboard(TrivialSensors)
    calls = int(round(est.duration / est.control_period)) + 1
    a, b = mambosim.run(sen), mambosim.run(est)
    assert a.metrics["rmse_position_3d_m"] == b.metrics["rmse_position_3d_m"], "the two flights differ"
    diffs, s_times, e_times = [], [], []
    for _ in range(runs):
        t0 = time.process_time()
        mambosim.run(sen)
        t1 = time.process_time()
        mambosim.run(est)
        t2 = time.process_time()
        s_times.append(t1 - t0)
        e_times.append(t2 - t1)
        diffs.append((t1 - t0) - (t2 - t1))
    print(f"hover.yaml with the Simulink estimator, {calls} control calls a run, {runs} pairs (process CPU time)")
    print(f"  on the sensors:  median {statistics.median(s_times) * 1e3:.2f} ms")
    print(f"  on the estimate: median {statistics.median(e_times) * 1e3:.2f} ms")
    print(f"  what the sensors add per call: median {statistics.median(diffs) / calls * 1e6:.3f} us")


def own_cost():
    """Seconds per call of Trivial.step called from Python with the same argument kinds."""
    ctl = Trivial(mambosim.VehicleModel(mass=0.063, gravity=9.81), 0.005)
    e, r = mambosim.Estimate(), mambosim.Reference()
    n = 200000
    return min(timeit.repeat(lambda: ctl.step(0.0, e, r), number=n, repeat=5)) / n


def scenarios(library):
    folder = tempfile.mkdtemp(prefix="mambosim_pybench_")
    c_file = os.path.join(folder, "hover_c.yaml")
    with open(c_file, "w") as f:
        f.write(f"type: plugin\nlibrary: {os.path.abspath(library)}\nname: hostile\n")
    py = mambosim.load(SCENARIO, controller=Trivial)
    c = mambosim.load(SCENARIO, controller=c_file)
    calls = int(round(py.duration / py.control_period)) + 1
    return py, c, calls


def main(library, mode, runs):
    if mode == "sensors":
        sensors_paired(runs)
        return
    if mode in ("spy", "epy"):
        s = onboard(TrivialSensors if mode == "spy" else Trivial)
        for _ in range(runs):
            mambosim.run(s)
        return
    if mode == "own":
        print(f"the step's own work, called from Python: {own_cost() * 1e6:.3f} us")
        return
    py, c, calls = scenarios(library)
    if mode in ("py", "c"):
        s = py if mode == "py" else c
        for _ in range(runs):
            mambosim.run(s)
        return
    a, b = mambosim.run(py), mambosim.run(c)  # warm-up, and the two flights are the same
    assert a.metrics["rmse_position_3d_m"] == b.metrics["rmse_position_3d_m"], "the two flights differ"
    diffs, py_times, c_times = [], [], []
    for _ in range(runs):
        t0 = time.process_time()
        mambosim.run(py)
        t1 = time.process_time()
        mambosim.run(c)
        t2 = time.process_time()
        py_times.append(t1 - t0)
        c_times.append(t2 - t1)
        diffs.append((t1 - t0) - (t2 - t1))
    own = own_cost()
    per_call = statistics.median(diffs) / calls
    print(f"hover.yaml, {calls} control calls a run, {runs} pairs (process CPU time)")
    print(f"  Python controller run: median {statistics.median(py_times) * 1e3:.2f} ms")
    print(f"  C plugin run:          median {statistics.median(c_times) * 1e3:.2f} ms")
    print(f"  difference per call:   median {per_call * 1e6:.3f} us")
    print(f"  the Python step's own work, called from Python: {own * 1e6:.3f} us")
    print(f"  crossing per call (difference - own work): {(per_call - own) * 1e6:.3f} us")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[2] not in ("paired", "py", "c", "own", "sensors", "spy", "epy"):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 15)
