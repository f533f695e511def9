"""PARDISO's phases on one tangent: the analysis (ordering and symbolic factorization, phase 11)
once, then the numerical factorization (phase 22) twice and a solve (phase 33).

    MKL_NUM_THREADS=1 python benchmarks/bench_pardiso_phases.py [LEVEL] [IPARM=VALUE ...]
    MKL_NUM_THREADS=2 python benchmarks/bench_pardiso_phases.py 160x6x6 11=0 13=0   # 2 threads, no matching

flexdyn.solvers.linear.Pardiso runs the analysis on a run's first matrix only (every tangent has
the model's pattern), so the numerical phase is what a refactorization costs.  Prints one JSON
line with the times, the relative residual, the MKL threads and the load.
"""

import json
import os
import sys
import time

import numpy as np

from bench_scale import STEP, load
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.solvers import linear


def main():
    level = sys.argv[1] if len(sys.argv) > 1 else "160x6x6"
    model = build_model(load(level), "solid", build_motion(load(level)))
    z = np.zeros(model.ndof)
    _, J = model.evaluate(5.0, z, z, z, STEP * STEP / 4, STEP / 2, 1.0)
    J.sort_indices()
    pardiso = linear.Pardiso()
    for setting in sys.argv[2:]:
        key, value = setting.split("=")
        pardiso.solver.set_iparm(int(key), int(value))
    p, zero = pardiso.solver, np.zeros((J.shape[0], 1))
    out = {"level": level, "iparm": sys.argv[2:], "threads": os.environ.get("MKL_NUM_THREADS"),
           "load": os.getloadavg()[0]}

    def phase(number, rhs):
        p.set_phase(number)
        start = time.perf_counter()
        x = p._call_pardiso(J, rhs)
        return x, time.perf_counter() - start

    _, out["analysis_s"] = phase(11, zero)
    out["numerical_s"] = [phase(22, zero)[1] for _ in range(2)]
    b = np.random.default_rng(0).normal(size=(J.shape[0], 1))
    x, out["solve_s"] = phase(33, np.asfortranarray(b))
    out["residual"] = float(np.linalg.norm(J @ x.ravel() - b.ravel()) / np.linalg.norm(b))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
