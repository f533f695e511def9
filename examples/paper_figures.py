"""Regenerate the figures of Weng & Greenwood (1992) on the beam path.

    python examples/paper_figures.py [--out DIR] [--scale 1.0]

writes ``fig06.png`` ... ``fig12.png`` (the paper's Figs. 6, 7, 9, 10, 11, 12:
the numbers are its own) and ``fig11_bracket.png``, ``fig12_bracket.png``
(Example 3 at speeds that bracket this model's critical speed), plus
``figures.json`` with the key numbers of each run.  ``--scale`` shortens the
simulated spans (the tests run it at a small scale).
"""

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import flexdyn  # noqa: E402

HERE = Path(__file__).resolve().parent
STYLES = ["--", ":", "-", "-."]


def simulate(example, overrides=()):
    """Run one of the shipped scenes on the beam path; return the Result."""
    scene = flexdyn.load_scene(HERE / f"weng1992_ex{example}.toml", overrides=list(overrides))
    return flexdyn.run(scene, model="beam", progress=False)


def example1(scale=1.0):
    """Figs. 6 and 7: the spin-up cantilever's tip u and v."""
    return {6.0: simulate(1, [f"time.end={20.0 * scale}"])}


def example2(scale=1.0):
    """Figs. 9 and 10: the pinned-pinned beam's midpoint at omega_s = 2.219, 2.0 and 6.0 rad/s."""
    return {w: simulate(2, [f"motion.omega={w}", f"time.end={40.0 * scale}"]) for w in (2.219, 2.0, 6.0)}


def example3(speeds=(3.236, 3.237, 3.238, 3.239), scale=1.0):
    """Figs. 11 and 12: the inward beam at the rim of the wheel, at constant speeds."""
    return {w: simulate(3, [f"motion.omega={w}", f"time.end={60.0 * scale}"]) for w in speeds}


def plot(path, runs, probe, component, title):
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    for (omega, result), style in zip(runs.items(), STYLES):
        label = f"omega = {omega:g} rad/s" + ("" if result.status == "ok" else f" ({result.status})")
        ax.plot(result.t, result.probes[probe][:, component], style, label=label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"{probe} {'uvw'[component]} (m)")
    ax.set_title(title, fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def facts(runs, probe):
    """Peak |u|, |v| with their times, final values and status of each run."""
    out = {}
    for omega, r in runs.items():
        d = r.probes[probe]
        iu, iv = abs(d[:, 0]).argmax(), abs(d[:, 1]).argmax()
        out[str(omega)] = {
            "status": r.status,
            "peak_u": d[iu, 0], "t_peak_u": r.t[iu],
            "peak_v": d[iv, 1], "t_peak_v": r.t[iv],
            "final_u": d[-1, 0], "final_v": d[-1, 1], "t_final": r.t[-1],
            "wall_s": r.summary["wall_s"],
        }
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("figures"))
    parser.add_argument("--scale", type=float, default=1.0, help="fraction of each example's time span")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    ex1, ex2 = example1(args.scale), example2(args.scale)
    ex3 = example3(scale=args.scale)
    ex3b = example3((3.230, 3.233, 3.234, 3.237), scale=args.scale)
    plot(args.out / "fig06.png", ex1, "tip", 0, "Fig. 6: Example 1, tip x displacement u")
    plot(args.out / "fig07.png", ex1, "tip", 1, "Fig. 7: Example 1, tip y displacement v")
    plot(args.out / "fig09.png", ex2, "mid", 0, "Fig. 9: Example 2, midpoint u")
    plot(args.out / "fig10.png", ex2, "mid", 1, "Fig. 10: Example 2, midpoint v")
    plot(args.out / "fig11.png", ex3, "tip", 0, "Fig. 11: Example 3, tip u (the paper's speeds)")
    plot(args.out / "fig12.png", ex3, "tip", 1, "Fig. 12: Example 3, tip v (the paper's speeds)")
    plot(args.out / "fig11_bracket.png", ex3b, "tip", 0, "Example 3, tip u about this model's critical speed")
    plot(args.out / "fig12_bracket.png", ex3b, "tip", 1, "Example 3, tip v about this model's critical speed")
    summary = {"example1": facts(ex1, "tip"), "example2": facts(ex2, "mid"),
               "example3": facts(ex3, "tip"), "example3_bracket": facts(ex3b, "tip")}
    (args.out / "figures.json").write_text(json.dumps(summary, indent=2, default=float) + "\n")
    print(json.dumps(summary, indent=2, default=float))
    return summary


if __name__ == "__main__":
    main()
