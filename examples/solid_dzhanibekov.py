"""A free-floating flexible block set spinning about its intermediate axis (3D solid path).

    python examples/solid_dzhanibekov.py [--young E] [--end T] [--step H] [--out DIR]

A 1 m x 0.6 m x 0.3 m block (density 1000 kg/m^3, two Hex2 elements), its
body frame attached at the face x = 0, turns at one revolution a second about
its intermediate principal axis (y) with 1 % about the smallest (x), and no
load: :class:`flexdyn.models.solid.free.FreeSolidModel`, the frame's position and
attitude being coordinates.  The same body as a rigid body (Eq. 59,
:class:`flexdyn.models.rigid.RigidBody`, with the box's closed-form inertia) runs
alongside.  Writes ``solid_dzhanibekov.json``: the flip periods of both
against the closed form of ``examples/rigid_dzhanibekov.py``, the largest
attitude difference between them (rad), and the drifts of linear and angular
momentum and of the energy of the flexible body.
"""

import argparse
import importlib.util
import json
from pathlib import Path

import numpy as np
from skfem import MeshHex

from flexdyn.solvers.integrator import Scheme, integrate
from flexdyn.analysis.drivers import simulate_rigid
from flexdyn.models.rigid import RigidBody
from flexdyn.models.solid import SolidModel
from flexdyn.models.solid.free import FreeSolidModel

HERE = Path(__file__).resolve().parent
SIZE, DENSITY, POISSON = (1.0, 0.6, 0.3), 1000.0, 0.3
OMEGA0 = np.array([0.01 * 2 * np.pi, 2 * np.pi, 0.0])


def _rigid_example():
    spec = importlib.util.spec_from_file_location("rigid_dzhanibekov", HERE / "rigid_dzhanibekov.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def block_mesh():
    """Two Hex2 elements along x over the block, boundary ``root`` at x = 0."""
    L, d, w = SIZE
    mesh = MeshHex.init_tensor(np.linspace(0.0, L, 3), np.array([-d / 2, d / 2]), np.array([-w / 2, w / 2]))
    return mesh.with_boundaries({"root": lambda x: np.abs(x[0]) < 1e-9 * L})


def box():
    """Mass (kg), centre of mass from the frame origin (m) and principal moments about the centre (kg m^2)."""
    L, d, w = SIZE
    m = DENSITY * L * d * w
    return m, np.array([L / 2, 0.0, 0.0]), m / 12 * np.array([d * d + w * w, L * L + w * w, L * L + d * d])


def rigid_twin():
    """The rigid body of Eq. (59) with the box's closed-form mass and inertia about the frame origin."""
    m, c, moments = box()
    about_G = np.diag(moments) + m * ((c @ c) * np.eye(3) - np.outer(c, c))
    return RigidBody(m, about_G, center=c)


def simulate(young, end, step):
    """Flexible and rigid runs: ``(flexible, rigid)``, the flexible body's ``t``, ``omega_y``, ``attitude``,
    ``P``, ``H``, ``E`` arrays in a dict, and :func:`flexdyn.analysis.drivers.simulate_rigid`'s history."""
    m, c, moments = box()
    flexible = FreeSolidModel.build(SolidModel, block_mesh(), "hex2", DENSITY, young, POISSON,
                                    fixed={"root": "clamped"})
    q0, v0 = np.zeros(flexible.ndof), np.zeros(flexible.ndof)
    v0[-3:] = OMEGA0
    v0[-6:-3] = -np.cross(OMEGA0, c)  # the centre of mass at rest
    rows = []  # (t, omega_y, attitude, P, H, E): the attitude-dependent ones while the reference is current

    def record(t, q, v):
        rows.append((t, v[-2], flexible.attitude(q), flexible.momentum(q, v), flexible.angular_momentum(q, v),
                     flexible.energy(q, v)))

    record(0.0, q0, v0)
    for s in integrate(flexible, Scheme.newmark(), q0, v0, 0.0, end, step):
        record(s.t, s.q, s.v)
    flexible = dict(zip(("t", "omega_y", "attitude", "P", "H", "E"), (np.array(x) for x in zip(*rows))),
                    dofs=flexible.ndof)
    return flexible, simulate_rigid(rigid_twin(), np.concatenate([v0[-6:-3], OMEGA0]), end, step)


def run(young, end, step):
    """Flexible and rigid runs; the summary dictionary."""
    m, c, moments = box()
    history, rigid = simulate(young, end, step)
    t, omega_y, attitude, P, H, E = (history[key] for key in ("t", "omega_y", "attitude", "P", "H", "E"))
    turn = np.einsum("nji,njk->nik", attitude, rigid["attitude"])  # R_flex^T R_rigid
    angle = np.arccos(np.clip((np.trace(turn, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0))
    example = _rigid_example()
    flips = example.flip_times(t, omega_y)
    rigid_flips = example.flip_times(rigid["t"], rigid["omega"][:, 1])
    scale = m * np.linalg.norm(np.cross(OMEGA0, c))  # momentum of the frame origin's motion
    return {
        "young": young, "end": end, "step": step, "dofs": history["dofs"],
        "flip_period_flexible": float(np.mean(np.diff(flips))) if len(flips) > 1 else None,
        "flip_period_rigid": float(np.mean(np.diff(rigid_flips))) if len(rigid_flips) > 1 else None,
        "flip_period_closed_form": example.flip_period(tuple(moments), OMEGA0),
        "max_attitude_difference": float(angle.max()),
        "momentum_drift": float(np.abs(P - P[0]).max() / scale),
        "angular_momentum_drift": float(np.abs(H - H[0]).max() / np.linalg.norm(H[0])),
        "energy_drift": float(np.abs(E - E[0]).max() / E[0]),
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--young", type=float, default=1e9, help="Young's modulus (Pa)")
    parser.add_argument("--end", type=float, default=12.0, help="end time (s)")
    parser.add_argument("--step", type=float, default=0.01, help="time step (s)")
    parser.add_argument("--out", default="solid_dzhanibekov_out", help="output folder")
    args = parser.parse_args(argv)
    summary = run(args.young, args.end, args.step)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "solid_dzhanibekov.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
