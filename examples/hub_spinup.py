"""Example 1's spin-up driven by a hub torque, against the prescribed spin-up.

    python examples/hub_spinup.py [--out DIR] [--set KEY=VALUE]...

Runs ``hub_torque_spinup.toml`` (the hub angle a coordinate, a PD torque
tracking the Eq. 68 spin-up) with :func:`flexdyn.analysis.drivers.simulate_hub`, and the
same model with the hub angle prescribed to follow Eq. (68) exactly, a
constraint (:mod:`flexdyn.models.constraints`) whose reaction is the torque the
prescribed spin-up needs (its beam motion is that of ``weng1992_ex1.toml``).
Writes ``hub_spinup.png`` (hub speed and its lag behind the reference, hub
torque of both runs, tip deflection of both runs, the energy balance
``E(t) - E(0) - W(t)`` of the driven run) and ``hub_spinup.json``.
"""

import argparse
import json
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.models.constraints import PrescribedCoordinates
from flexdyn.analysis.drivers import simulate_hub
from flexdyn.models.hub import HubBeamModel
from flexdyn.models.torque import TorqueLaw
from flexdyn.solvers.integrator import Scheme, integrate
from flexdyn.kinematics.scene_motion import build_motion

HERE = Path(__file__).resolve().parent


def hub_run(scene):
    """Histories of the torque-driven run of a scene (see :func:`flexdyn.analysis.drivers.simulate_hub`) and its reference."""
    reference = build_motion(scene)
    model = HubBeamModel.from_scene(scene, reference)
    out = simulate_hub(model, Scheme.from_scene(scene.integrator), scene.time.end, scene.time.step,
                       tolerance=scene.integrator.tolerance)
    out["omega_ref"] = np.array([reference.rate(t) for t in out["t"]])
    out["theta_ref"] = np.array([reference.angle(t) for t in out["t"]])
    return out


def prescribed_run(scene):
    """The hub angle held to the scene's ``[motion]``: time, tip ``v`` and the constraint's torque."""
    reference = build_motion(scene)
    model = HubBeamModel.from_scene(scene, reference)
    model.torque = TorqueLaw("constant", 0.0)  # the constraint supplies the whole hub torque
    spun = PrescribedCoordinates(model, {-1: reference})
    zero = np.zeros(spun.ndof)
    t, tip, torque = [0.0], [0.0], [0.0]
    for s in integrate(spun, Scheme.from_scene(scene.integrator), zero, zero, 0.0, scene.time.end,
                       scene.time.step, scene.integrator.tolerance):
        t.append(s.t)
        tip.append(spun.model.probe(spun.full(s.t, s.q))[0, 1])
        torque.append(spun.reactions(s.t, s.q, s.v, s.a)[0])
    return np.array(t), np.array(tip), np.array(torque)


def main(argv=None):
    """Run both, write the figure and the JSON; return the JSON's contents."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="hub_spinup_out", help="output folder")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene entry")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    scene = flexdyn.load_scene(HERE / "hub_torque_spinup.toml", args.set)
    hub = hub_run(scene)
    t_prescribed, tip_prescribed, torque_prescribed = prescribed_run(scene)
    tip_hub = hub["probes"][:, 0, 1]
    balance = hub["energy"] - hub["energy"][0] - hub["work"]
    summary = {
        "peak_tip_v_hub": float(tip_hub[np.argmax(np.abs(tip_hub))]),
        "peak_tip_v_prescribed": float(tip_prescribed[np.argmax(np.abs(tip_prescribed))]),
        "max_tip_v_difference": float(np.abs(np.interp(hub["t"], t_prescribed, tip_prescribed) - tip_hub).max()),
        "max_speed_lag": float(np.abs(hub["omega"] - hub["omega_ref"]).max()),
        "max_angle_lag": float(np.abs(hub["theta"] - hub["theta_ref"]).max()),
        "peak_torque": float(np.abs(hub["torque"]).max()),
        "peak_torque_prescribed": float(np.abs(torque_prescribed).max()),
        "final_theta": float(hub["theta"][-1]),
        "energy_balance_max": float(np.abs(balance).max()),
        "energy_max": float(np.abs(hub["energy"]).max()),
    }
    (out / "hub_spinup.json").write_text(json.dumps(summary, indent=2) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = hub["t"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, hub["omega"], label="hub speed")
    ax.plot(t, hub["omega_ref"], "--", label="Eq. 68 reference")
    ax.set(ylabel="omega (rad/s)")
    lag = ax.twinx()
    lag.plot(t, hub["theta_ref"] - hub["theta"], "C3", lw=0.8)
    lag.set_ylabel("angle lag theta_ref - theta (rad)", color="C3")
    ax.legend(loc="center right")
    axes[0, 1].plot(t, hub["torque"], label="PD law")
    axes[0, 1].plot(t_prescribed, torque_prescribed, "--", label="prescribed spin-up (constraint reaction)")
    axes[0, 1].set(ylabel="hub torque (N m)")
    axes[0, 1].legend()
    axes[1, 0].plot(t, tip_hub, label="torque-driven hub")
    axes[1, 0].plot(t_prescribed, tip_prescribed, "--", label="prescribed spin-up")
    axes[1, 0].set(xlabel="t (s)", ylabel="tip v (m)")
    axes[1, 0].legend()
    axes[1, 1].plot(t, balance)
    axes[1, 1].set(xlabel="t (s)", ylabel="E - E(0) - W (J)",
                   title=f"energy balance (max E = {summary['energy_max']:.0f} J)")
    fig.tight_layout()
    fig.savefig(out / "hub_spinup.png", dpi=120)
    plt.close(fig)
    return summary


if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
