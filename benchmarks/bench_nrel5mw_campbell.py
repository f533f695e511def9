"""The NREL 5MW blade's Campbell diagram: flexdyn's beam3d against pybmodes on the same ElastoDyn blade file.

    PYTHONPATH=. python benchmarks/bench_nrel5mw_campbell.py [--speeds 16] [--count 10] [--rpm 15]
                                                            [--nodes 193] [--png campbell_nrel5mw.png]

Both sweep ``--speeds`` rotor speeds from 0 to ``--rpm`` and keep ``--count`` modes, one after the other in this
run: flexdyn's ``modes`` of ``examples/nrel5mw_blade_elastodyn.toml`` (beam3d, 16 elements of degree 6: steady
state, gyroscopic linearization, shift-invert; each mode classified flap/lag/torsion/axial), and pybmodes'
``campbell_sweep`` of its shipped NREL 5MW onshore ElastoDyn deck, whose blade file is the same (twist kept,
``elastodyn_compatible=False``; its mesh refined to ``--nodes``).  Prints the wall times and their ratio, then
per speed and mode flexdyn's frequency, its kind, pybmodes' and the relative gap; writes the two diagrams
side by side in one PNG (``--png``).
"""

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import flexdyn  # noqa: E402


def pybmodes_sweep(rpm, count, nodes):
    """pybmodes' Campbell sweep of its NREL 5MW ElastoDyn deck: (frequencies (speeds, count) Hz, wall s)."""
    import pybmodes
    from pybmodes.campbell import campbell_sweep
    from pybmodes.models import RotatingBlade

    deck = Path(pybmodes.__file__).parent / "_examples" / "reference_decks" / "nrel5mw_land"
    if (deck / "NRELOffshrBsline5MW_Blade.dat").read_bytes() != (ROOT / "blades" / "NRELOffshrBsline5MW_Blade.dat").read_bytes():
        raise SystemExit("pybmodes' NREL 5MW blade file is not the one flexdyn ships: not the same blade")
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        blade = RotatingBlade.from_elastodyn(deck / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat",
                                             elastodyn_compatible=False).refine_mesh(nodes)
        sweep = campbell_sweep(blade, rpm, n_blade_modes=count)
    return np.asarray(sweep.frequencies)[:, :count], time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=16)
    parser.add_argument("--count", type=int, default=10)
    parser.add_argument("--rpm", type=float, default=15.0)
    parser.add_argument("--nodes", type=int, default=193)
    parser.add_argument("--png", default="campbell_nrel5mw.png")
    args = parser.parse_args(argv)
    rpm = np.linspace(0.0, args.rpm, args.speeds)
    scene = flexdyn.load_scene(ROOT / "examples" / "nrel5mw_blade_elastodyn.toml", needs_time=False)
    start = time.perf_counter()
    ours = flexdyn.modes(scene, model="beam3d", omegas=rpm * np.pi / 30.0, count=args.count, plot=False,
                         progress=False)
    ours_s = time.perf_counter() - start
    theirs, theirs_s = pybmodes_sweep(rpm, args.count, args.nodes)
    hz = ours.frequencies / (2 * np.pi)
    print(f"NREL 5MW blade (ElastoDyn file), {args.speeds} speeds 0-{args.rpm:g} rpm, {args.count} modes")
    print(f"  flexdyn beam3d ({ours.dofs} dofs): {ours_s:8.2f} s  (steady states {ours.timings['static_s']:.2f} s, "
          f"eigen {ours.timings['eigen_s']:.2f} s)")
    print(f"  pybmodes ({args.nodes} nodes):     {theirs_s:8.2f} s")
    print(f"  flexdyn / pybmodes wall time: {ours_s / theirs_s:.2f}")
    gap = hz / theirs - 1
    print(f"  largest relative gap in frequency: {np.abs(gap).max():.2e}")
    print(f"{'rpm':>6} {'mode':>4} {'kind':>8} {'flexdyn Hz':>11} {'pybmodes Hz':>12} {'ratio':>9}")
    for i, r in enumerate(rpm):
        for k in range(args.count):
            print(f"{r:6.2f} {k + 1:4d} {ours.kinds[i, k]:>8} {hz[i, k]:11.5f} {theirs[i, k]:12.5f} "
                  f"{hz[i, k] / theirs[i, k]:9.5f}")
    if args.png:
        figure(rpm, hz, ours.kinds, theirs).savefig(args.png, dpi=120)
        print(f"wrote {args.png}")


def figure(rpm, hz, kinds, theirs):
    """The Campbell diagram: flexdyn's modes coloured by kind, pybmodes' as crosses, the 1P, 3P and 6P lines;
    all modes (left) and the lowest three with the excitations (right)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    colours = {"flap": "C0", "lag": "C3", "torsion": "C2", "axial": "C4"}
    for ax, top in zip(axes, (1.05 * hz.max(), 2.4)):
        for k in range(hz.shape[1]):
            ax.plot(rpm, hz[:, k], "-", lw=0.6, color="0.6")
        for kind, colour in colours.items():
            mask = kinds == kind
            if mask.any():
                ax.plot(np.broadcast_to(rpm[:, None], hz.shape)[mask], hz[mask], "o", ms=4, color=colour,
                        label=f"flexdyn beam3d: {kind}")
        ax.plot(np.broadcast_to(rpm[:, None], theirs.shape), theirs, "kx", ms=5)
        ax.plot([], [], "kx", label="pybmodes (same file)")
        for p in (1, 3, 6):
            ax.plot(rpm, p * rpm / 60.0, "--", lw=0.8, color="0.4")
            ax.annotate(f"{p}P", (rpm[-1], p * rpm[-1] / 60.0), fontsize=8, color="0.3")
        ax.axvline(12.1, color="0.5", lw=0.8, ls=":")
        ax.set_ylim(0.0, top)
        ax.set_xlabel("rotor speed (rpm); dotted: rated 12.1 rpm")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("frequency (Hz)")
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, 0.93))
    fig.suptitle("NREL 5MW blade (ElastoDyn properties): Campbell diagram", fontsize="medium")
    return fig


if __name__ == "__main__":
    main()
