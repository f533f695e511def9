"""Lateral-torsional buckling of Example 1's literal strip during the spin-up (solid path).

    python examples/strip_buckling.py [--out DIR] [--from DIR] [--set KEY=VALUE]...

Runs ``weng1992_ex1_strip.toml`` on the solid path (or reads a finished or
interrupted run with ``--from``) and measures, from the out-of-plane
displacement ``w`` of the section-mean probes:

* the growth rate of ``ln |w_tip|`` over half-second windows while ``w`` is
  still small (the linear regime: exponential growth from round-off means an
  instability, a decaying or oscillating ``w`` would not grow);
* the onset, the first time ``|w_tip|`` passes 1 mm;
* the mode shape ``w(s) / w_tip`` at the probes while ``|w_tip|`` is below 10 um,
  against the first cantilever bending shape, whose lateral deflection it is;
* the load at that moment against the classical lateral-torsional buckling load
  of a cantilever strip under a uniform load, ``(q L)_cr = 12.85 sqrt(E I_z G J) / L^2``
  (Timoshenko & Gere), with ``rho A w' x`` as the spin-up's (triangular) load.

Writes ``strip.png`` (``|w|`` on a log scale and ``v`` against time) and ``strip.json``.
"""

import argparse
import csv
import json
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.kinematics.motion import SpinUp

HERE = Path(__file__).resolve().parent


def read_history(directory):
    with open(Path(directory) / "history.csv") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def ltb_load(scene):
    """Classical buckling load ``(q L)_cr`` (N) of the cantilever strip under a uniform load."""
    depth = (12 * scene.body.inertia / scene.body.area) ** 0.5
    thick = scene.body.area / depth
    E, G, L = scene.material.young, scene.shear_modulus, scene.body.length
    EI_weak = E * depth * thick**3 / 12
    GJ = G * depth * thick**3 / 3 * (1 - 0.63 * thick / depth)
    return 12.85 * np.sqrt(EI_weak * GJ) / L**2


def analyse(h, scene):
    t, w = h["t"], np.abs(h["tip.w"])
    growth = []
    for start in np.arange(1.0, t[-1] - 0.5, 0.5):
        window = (t >= start) & (t <= start + 0.5) & (w > 1e-13) & (w < 1e-3)
        if window.sum() > 10:
            rate = np.polyfit(t[window], np.log(w[window]), 1)[0]
            growth.append({"from_s": float(start), "to_s": float(start + 0.5), "rate_per_s": float(rate)})
    above = np.flatnonzero(w > 1e-3)
    onset = float(t[above[0]]) if above.size else None
    small = np.flatnonzero((w > 1e-9) & (w < 1e-5))
    shape = None
    if small.size:
        i = small[-1]
        shape = {name: float(h[f"{name}.w"][i] / h["tip.w"][i]) for name in ("quarter", "mid", "three_quarter")}
        shape["t"] = float(t[i])
    spin = SpinUp(scene.motion.omega, scene.motion.spinup_time)
    rhoA, L = scene.material.density * scene.body.area, scene.body.length
    load_at = (lambda s: rhoA * spin.acceleration(s) * L**2 / 2) if onset is not None else None
    xi = np.array([0.25, 0.5, 0.75])
    bl = 1.8751040687  # first cantilever mode
    sigma = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))

    def mode(x):
        return np.cosh(bl * x) - np.cos(bl * x) - sigma * (np.sinh(bl * x) - np.sin(bl * x))

    return {
        "growth": growth,
        "onset_s": onset,
        "mode_shape": shape,
        "first_bending_shape": dict(zip(("quarter", "mid", "three_quarter"), (mode(xi) / mode(1.0)).tolist())),
        "ltb_load_N": float(ltb_load(scene)),
        "inertia_load_at_onset_N": float(load_at(onset)) if onset is not None else None,
        "peak_inertia_load_N": float(rhoA * 2 * scene.motion.omega / scene.motion.spinup_time * L**2 / 2),
        "t_end": float(t[-1]),
        "max_tip_w": float(w.max()),
    }


def plot(path, h):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for name in ("quarter", "mid", "three_quarter", "tip"):
        a.semilogy(h["t"], np.abs(h[f"{name}.w"]) + 1e-18, label=name)
        b.plot(h["t"], h[f"{name}.v"], label=name)
    a.set_ylabel("|w| out of plane (m)")
    a.set_ylim(1e-16, 10)
    b.set_ylabel("v in plane (m)")
    b.set_xlabel("t (s)")
    a.legend(fontsize="small")
    a.grid(True, alpha=0.3)
    b.grid(True, alpha=0.3)
    a.set_title("Example 1 strip, solid path: lateral-torsional buckling during spin-up", fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("strip"))
    parser.add_argument("--from", dest="source", type=Path, help="analyse an existing run folder")
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    args = parser.parse_args(argv)
    scene = flexdyn.load_scene(HERE / "weng1992_ex1_strip.toml", overrides=args.overrides)
    source = args.source
    if source is None:
        source = args.out
        try:
            flexdyn.run(scene, model="solid", out=source)
        except flexdyn.SolverError as exc:
            print(f"the run stopped: {exc}")
    h = read_history(source)
    facts = analyse(h, scene)
    facts["summary"] = json.loads((Path(source) / "summary.json").read_text())["message"]
    args.out.mkdir(parents=True, exist_ok=True)
    plot(args.out / "strip.png", h)
    (args.out / "strip.json").write_text(json.dumps(facts, indent=2) + "\n")
    print(json.dumps(facts, indent=2))
    return facts


if __name__ == "__main__":
    main()
