"""The intermediate-axis (Dzhanibekov) flip of a torque-free rigid body (Eq. 59).

    python examples/rigid_dzhanibekov.py [--out DIR] [--step H] [--end T]

A body with principal moments ``J1 < J2 < J3`` set spinning almost about the
intermediate axis flips over again and again: the component ``omega_2`` of the
body angular velocity changes sign every ``2 K(k) / lambda`` seconds, with
(Landau & Lifshitz, Mechanics, Sec. 37; ``L`` the angular momentum, ``E``
the kinetic energy, indices 1 and 3 exchanged when ``L^2 < 2 E J2``)

    lambda = sqrt((J3 - J2)(L^2 - 2 E J1) / (J1 J2 J3)),
    k^2    = (J2 - J1)(2 E J3 - L^2) / ((J3 - J2)(L^2 - 2 E J1)).

The script integrates the body with :mod:`flexdyn.models.rigid` (trapezoidal rule on
the rotation group), measures the flip times from the sign changes of
``omega_2``, and writes ``dzhanibekov.png`` (the body angular velocity) and
``dzhanibekov.json`` (measured and closed-form flip period, drift of the
inertial angular momentum and of the kinetic energy).
"""

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.special import ellipk

from flexdyn.analysis.drivers import simulate_rigid
from flexdyn.models.rigid import RigidBody

#: Principal moments (kg m^2) and the initial body angular velocity (rad/s): one turn a second
#: about the intermediate axis, 1 % of it about the smallest.
MOMENTS = (1.0, 2.0, 3.0)
OMEGA0 = (0.01 * 2 * np.pi, 2 * np.pi, 0.0)


def flip_period(moments, omega):
    """Closed-form time between two flips (sign changes of ``omega_2``), s."""
    J1, J2, J3 = moments
    omega = np.asarray(omega, dtype=float)
    twice_energy = float(np.sum(np.asarray(moments) * omega ** 2))
    L2 = float(np.sum((np.asarray(moments) * omega) ** 2))
    if L2 < twice_energy * J2:  # the motion circles the axis of the largest moment: exchange 1 and 3
        J1, J3 = J3, J1
    lam = np.sqrt((J3 - J2) * (L2 - twice_energy * J1) / (J1 * J2 * J3))
    k2 = (J2 - J1) * (twice_energy * J3 - L2) / ((J3 - J2) * (L2 - twice_energy * J1))
    return float(2.0 * ellipk(k2) / lam)


def flip_times(t, omega2):
    """Times at which ``omega_2`` changes sign (linear interpolation between samples)."""
    i = np.nonzero(np.sign(omega2[:-1]) != np.sign(omega2[1:]))[0]
    return t[i] - omega2[i] * (t[i + 1] - t[i]) / (omega2[i + 1] - omega2[i])


def main(argv=None):
    """Run, measure, write the figure and the JSON; return the JSON's contents."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="dzhanibekov_out", help="output folder")
    parser.add_argument("--step", type=float, default=0.005, help="time step (s)")
    parser.add_argument("--end", type=float, default=30.0, help="end time (s)")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    body = RigidBody(1.0, np.diag(MOMENTS), pinned=True)
    run = simulate_rigid(body, OMEGA0, args.end, args.step)
    flips = flip_times(run["t"], run["omega"][:, 1])
    L, E = run["angular_momentum"], run["energy"]
    summary = {
        "step": args.step,
        "end": args.end,
        "revolutions": float(args.end * OMEGA0[1] / (2 * np.pi)),
        "flips": len(flips),
        "flip_period_measured": float(np.mean(np.diff(flips))) if len(flips) > 1 else None,
        "flip_period_closed_form": flip_period(MOMENTS, OMEGA0),
        "angular_momentum_drift": float(np.abs(L - L[0]).max() / np.linalg.norm(L[0])),
        "energy_drift": float(np.abs(E - E[0]).max() / E[0]),
    }
    (out / "dzhanibekov.json").write_text(json.dumps(summary, indent=2) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.5))
    for i in range(3):
        ax.plot(run["t"], run["omega"][:, i], label=f"omega_{i + 1}")
    ax.set(xlabel="t (s)", ylabel="body angular velocity (rad/s)",
           title=f"intermediate-axis flips: period {summary['flip_period_measured']:.5f} s "
                 f"(closed form {summary['flip_period_closed_form']:.5f} s)")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "dzhanibekov.png", dpi=120)
    plt.close(fig)
    return summary


if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
