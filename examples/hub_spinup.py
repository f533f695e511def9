"""Example 1's spin-up driven by a hub torque, against the prescribed spin-up.

    python examples/hub_spinup.py [--out DIR] [--set KEY=VALUE]...

Runs ``hub_torque_spinup.toml`` (the hub angle a coordinate, a PD torque
tracking the Eq. 68 spin-up) with :func:`flexdyn.hub.simulate_hub`, and
``weng1992_ex1.toml`` (the same spin-up prescribed), and writes
``hub_spinup.png`` (hub speed and its lag behind the reference, hub torque,
tip deflection of both runs, the energy balance ``E(t) - E(0) - W(t)``) and
``hub_spinup.json``.
"""

import argparse
import json
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.hub import HubBeamModel, simulate_hub
from flexdyn.integrator import Scheme
from flexdyn.simulation import build_motion

HERE = Path(__file__).resolve().parent


def hub_run(scene):
    """Histories of the torque-driven run of a scene (see :func:`flexdyn.hub.simulate_hub`) and its reference."""
    reference = build_motion(scene)
    model = HubBeamModel.from_scene(scene, reference)
    out = simulate_hub(model, Scheme.from_scene(scene.integrator), scene.time.end, scene.time.step,
                       tolerance=scene.integrator.tolerance)
    out["omega_ref"] = np.array([reference.rate(t) for t in out["t"]])
    out["theta_ref"] = np.array([reference.angle(t) for t in out["t"]])
    return out


def main(argv=None):
    """Run both, write the figure and the JSON; return the JSON's contents."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="hub_spinup_out", help="output folder")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene entry of both scenes")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    hub = hub_run(flexdyn.load_scene(HERE / "hub_torque_spinup.toml", args.set))
    prescribed = flexdyn.run(flexdyn.load_scene(HERE / "weng1992_ex1.toml", args.set), "beam")
    tip_hub, tip_prescribed = hub["probes"][:, 0, 1], prescribed.probes["tip"][:, 1]
    balance = hub["energy"] - hub["energy"][0] - hub["work"]
    summary = {
        "peak_tip_v_hub": float(tip_hub[np.argmax(np.abs(tip_hub))]),
        "peak_tip_v_prescribed": float(tip_prescribed[np.argmax(np.abs(tip_prescribed))]),
        "max_tip_v_difference": float(np.abs(np.interp(hub["t"], prescribed.t, tip_prescribed) - tip_hub).max()),
        "max_speed_lag": float(np.abs(hub["omega"] - hub["omega_ref"]).max()),
        "max_angle_lag": float(np.abs(hub["theta"] - hub["theta_ref"]).max()),
        "peak_torque": float(np.abs(hub["torque"]).max()),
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
    axes[0, 1].plot(t, hub["torque"])
    axes[0, 1].set(ylabel="hub torque (N m)")
    axes[1, 0].plot(t, tip_hub, label="torque-driven hub")
    axes[1, 0].plot(prescribed.t, tip_prescribed, "--", label="prescribed spin-up")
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
