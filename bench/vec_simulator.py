"""VecSimulator from Python (docs/performance.md): n vehicles of paper_lemniscate at the position
level with the reference as setpoint, STEPS control periods after reset, the actions built with
numpy from the observations; prints vehicle-steps per second of the stepping loop (wall clock).

    PYTHONPATH=build/release/python python3 bench/vec_simulator.py {cvode,rk4} N STEPS [THREADS]
"""
import os
import sys
import time

import numpy as np

import mambosim

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def main():
    integrator, n, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    threads = int(sys.argv[4]) if len(sys.argv) > 4 else 2
    vec = mambosim.VecSimulator(os.path.join(SRC, "scenarios", "paper_lemniscate.yaml"), n, level="position",
                                threads=threads, integrator=integrator)
    obs = vec.reset()
    start = time.perf_counter()
    for _ in range(steps):
        obs, reward, terminated, truncated = vec.step(np.column_stack([obs[:, 13:16], obs[:, 22]]))
    elapsed = time.perf_counter() - start
    assert not (terminated | truncated).any()
    print(f"{integrator} n={n} threads={threads}: {n * steps / elapsed:.4g} vehicle-steps/s "
          f"({elapsed / steps * 1e3:.3f} ms a step)")


if __name__ == "__main__":
    main()
