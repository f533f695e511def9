"""The reduced model's verification figures (tests/test_reduced_verification.py), printed as a table.

    python benchmarks/reduced_verification.py [--cases flap yaw ex2 twisted campbell]

Each row: the case, the reduced coordinates N, the reduced figure, its reference (a published table,
a closed form or the full solid on the same mesh), the relative error, the tolerance the test
asserts, and the wall seconds of the case (reduced and reference runs together).
"""

import argparse
import math
import time
from pathlib import Path

import numpy as np

import flexdyn

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: Hodges & Rutkowski (1981), first flapwise frequency of a uniform rotating cantilever (tests/test_modes.py)
FLAP1 = {2.0: 4.1373, 4.0: 5.5850, 6.0: 7.3604}
RHOA, EI = 1.2, 1.4e4  # Example 1's beam


def flap():
    scale = math.sqrt(RHOA * 10.0 ** 4 / EI)
    for eta, table in FLAP1.items():
        for speed, label in ((eta / scale, "steady"), (0.0, "rest")):
            scene = flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml", **{
                "solid.elements": 40, "solid.clamp": "sliding", "reduced.speed": speed})
            r = flexdyn.modes(scene, model="reduced", omegas=[eta / scale], count=2)
            yield (f"flap, eta = {eta:g}, basis at {label}", r.dofs, r.frequencies[0, 1] * scale, table,
                   "H&R 1981", "5.5e-4" if label == "steady" else "-")


def _peaks(path, model, probe, **overrides):
    result = flexdyn.run(flexdyn.load_scene(path, **{"output.plot": False, **overrides}), model=model)
    history = result.probes[probe]
    return result, history[np.abs(history).argmax(axis=0), [0, 1, 2]]


def yaw():
    overrides = {"terms.strain": "linear", "time.end": 3.26}
    scene = flexdyn.load_scene(EXAMPLES / "yawing_blade.toml", **overrides)
    amplitudes = {}
    for model in ("reduced", "solid"):
        result, _ = _peaks(EXAMPLES / "yawing_blade.toml", model, "tip", **overrides)
        t, w = result.t, result.probes["tip"][:, 2]
        last = t >= t[-1] - 2 * math.pi / scene.motion.omega
        amplitudes[model] = ((w[last].max() - w[last].min()) / 2, result.summary["dofs"])
    m, rho_a, ei, length = scene.motion, 7800 * 4e-4, 2e11 * scene.body.inertia, scene.body.length
    omega_f = 1.8751040687 ** 2 * math.sqrt(ei / (rho_a * length ** 4))
    expected = 11 * rho_a * m.precession_rate * m.omega * length ** 5 / (60 * ei) / (1 - (m.omega / omega_f) ** 2)
    (reduced, n), (solid, _) = amplitudes["reduced"], amplitudes["solid"]
    yield "yaw flap amplitude (m)", n, reduced, expected, "11 rho A p W L^5/(60 EI)", "1e-2"
    yield "yaw flap amplitude (m)", n, reduced, solid, "full solid", "1e-3"


def ex2():
    path, overrides = EXAMPLES / "weng1992_ex2.toml", {"solid.elements": 8, "time.step": 0.02, "time.end": 10.0}
    full = _peaks(path, "solid", "mid", **overrides)[1][1]
    for modes in (4, 6, 8):
        result, peak = _peaks(path, "reduced", "mid", **overrides, **{"reduced.modes": modes})
        yield (f"Example 2 peak mid v (m), {modes} modes", result.summary["dofs"], peak[1], full, "full solid",
               "1e-3" if modes > 4 else "-")


def twisted():
    path = EXAMPLES / "twisted_blade.toml"
    _, full = _peaks(path, "solid", "tip", **{"time.end": 0.6})
    result, reduced = _peaks(path, "reduced", "tip", **{"time.end": 0.6})
    for c, name in ((1, "v"), (2, "w")):
        yield f"twisted plate peak tip {name} (m)", result.summary["dofs"], reduced[c], full[c], "full solid", "1e-3"


def campbell():
    path = EXAMPLES / "twisted_blade.toml"
    full = flexdyn.modes(flexdyn.load_scene(path), model="solid", omegas="0:60:4", count=4)
    for modes in (4, 8):
        r = flexdyn.modes(flexdyn.load_scene(path, **{"reduced.modes": modes}), model="reduced", omegas="0:60:4", count=4)
        for i, w in enumerate(r.omegas):
            k = int(np.argmax(np.abs(r.frequencies[i] / full.frequencies[i] - 1)))
            yield (f"twisted Campbell {modes} modes, {w:g} rad/s, worst of 4 (mode {k + 1})", r.dofs,
                   r.frequencies[i, k], full.frequencies[i, k], "full solid", "1e-4" if modes == 8 else "-")


CASES = {"flap": flap, "yaw": yaw, "ex2": ex2, "twisted": twisted, "campbell": campbell}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", choices=list(CASES), default=list(CASES))
    args = parser.parse_args(argv)
    print("| case | N | reduced | reference | reference from | error | tolerance | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.cases:
        start = time.perf_counter()
        rows = list(CASES[name]())
        wall = time.perf_counter() - start
        for case, n, value, reference, source, tolerance in rows:
            print(f"| {case} | {n} | {value:.7g} | {reference:.7g} | {source} | {value / reference - 1:+.2e} "
                  f"| {tolerance} | {wall:.0f} |", flush=True)


if __name__ == "__main__":
    main()
