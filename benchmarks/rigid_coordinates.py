"""Convergence with the step of the rigid-coordinate models: tables for RESULTS.md.

    python benchmarks/rigid_coordinates.py

1. Example 1's spin-up driven by the PD hub torque (examples/hub_torque_spinup.toml):
   the energy balance max |E - E(0) - W|, the peak tip v and the hub's speed lag.
2. The torque-free intermediate-axis spin of examples/rigid_dzhanibekov.py (20 turns):
   drift of the inertial angular momentum and of the energy, error of the flip period.

Each row's wall time is set-up plus stepping (contended machine: compare ratios).
"""

import importlib.util
import time
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.analysis.drivers import simulate_hub, simulate_rigid
from flexdyn.models.hub import HubBeamModel
from flexdyn.solvers.integrator import Scheme
from flexdyn.models.rigid import RigidBody
from flexdyn.kinematics.scene_motion import build_motion

ROOT = Path(__file__).resolve().parents[1]


def _example(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def rate(errors):
    """Observed orders ``log2(e_k / e_{k+1})`` of a halving ladder ('' for the first row)."""
    return [""] + [f"{np.log2(a / b):.2f}" for a, b in zip(errors[:-1], errors[1:])]


def hub_table(steps=(0.04, 0.02, 0.01, 0.005, 0.0025)):
    scene = flexdyn.load_scene(ROOT / "examples" / "hub_torque_spinup.toml")
    rows = []
    for h in steps:
        start = time.perf_counter()
        reference = build_motion(scene)
        run = simulate_hub(HubBeamModel.from_scene(scene, reference), Scheme.newmark(), scene.time.end, h)
        wall = time.perf_counter() - start
        balance = np.abs(run["energy"] - run["energy"][0] - run["work"]).max()
        tip = run["probes"][:, 0, 1]
        lag = np.abs(run["omega"] - [reference.rate(t) for t in run["t"]]).max()
        rows.append((h, balance, tip[np.argmax(np.abs(tip))], lag, wall))
    orders = rate([r[1] for r in rows])
    print("| dt (s) | max abs(E - E0 - W) (J) | order | peak tip v (m) | max speed lag (rad/s) | wall_s |")
    print("|---|---|---|---|---|---|")
    for (h, balance, peak, lag, wall), order in zip(rows, orders):
        print(f"| {h:g} | {balance:.3e} | {order} | {peak:.6f} | {lag:.2e} | {wall:.2f} |")


def rigid_table(steps=(0.02, 0.01, 0.005, 0.0025)):
    example = _example("rigid_dzhanibekov")
    closed = example.flip_period(example.MOMENTS, example.OMEGA0)
    rows = []
    for h in steps:
        start = time.perf_counter()
        run = simulate_rigid(RigidBody(1.0, np.diag(example.MOMENTS), pinned=True), example.OMEGA0, 20.0, h)
        wall = time.perf_counter() - start
        L, E = run["angular_momentum"], run["energy"]
        flips = example.flip_times(run["t"], run["omega"][:, 1])
        rows.append((h, np.abs(L - L[0]).max() / np.linalg.norm(L[0]), np.abs(E - E[0]).max() / E[0],
                     abs(np.mean(np.diff(flips)) / closed - 1.0), wall))
    print(f"closed-form flip period {closed:.6f} s")
    print("| dt (s) | L drift (rel) | order | E drift (rel) | order | flip period error (rel) | order | wall_s |")
    print("|---|---|---|---|---|---|---|---|")
    columns = [rate([r[k] for r in rows]) for k in (1, 2, 3)]
    for (h, dl, de, dp, wall), ol, oe, op in zip(rows, *columns):
        print(f"| {h:g} | {dl:.2e} | {ol} | {de:.2e} | {oe} | {dp:.2e} | {op} | {wall:.2f} |")


if __name__ == "__main__":
    hub_table()
    print()
    rigid_table()
