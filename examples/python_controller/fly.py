"""Fly the Python geometric controller (geometric.py) through the installed package, as
examples/plugins' C plugin flies through the installed CLI; the two write identical time series.

    PYTHONPATH=build/release/python:examples/python_controller \\
        python3 examples/python_controller/fly.py scenarios/paper_lemniscate.yaml runs/geometric_py
"""
import sys

import mambosim
from geometric import Geometric


def main(scenario, out):
    r = mambosim.run(scenario, controller=Geometric, out=out)
    m = r.metrics
    print(f"{m['scenario']} with {m['controller']}: {r.status}, position RMSE {m['rmse_position_3d_m']:.4g} m")
    return 0 if r.completed else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
