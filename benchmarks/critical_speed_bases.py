"""Critical speeds of Examples 2 and 3 against the size of the assumed-mode basis.

Why does the paper report 2.219 rad/s (Example 2) and 3.238-3.239 rad/s (Example 3), where the
converged model gives 2.1818 and 3.2336?  A Rayleigh-Ritz model coarse enough is stiffer, so its
critical speed lies higher.  This script prints, for N = 1, 2, 3, 4, 6, 10 assumed modes:

* flexdyn's beam path with N constrained Legendre modes per field (``beam.modes = N``; Timoshenko,
  Green strain), the critical speed located by ``flexdyn.analysis.modes``;
* an independent Ritz model written here: inextensible Euler-Bernoulli bending in the plane of
  rotation under the closed-form centrifugal axial force N(x), the classical comparison functions
  of 1992 (Example 2: sin(k pi x / L), pinned-pinned; Example 3: the non-rotating cantilever
  eigenfunctions), the divergence speed from EI int phi'' phi'' = omega^2 rho A int (phi phi -
  n(x) phi' phi'), N = rho A omega^2 n(x).

It also prints the growth rate (1/s) of the divergent mode just above the critical speed, from
the linearization: the time a run takes to show the divergence.

    python benchmarks/critical_speed_bases.py
"""

import time
from pathlib import Path

import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy.linalg import eigh
from scipy.optimize import brentq

import flexdyn

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RHO, E, AREA, INERTIA = 3.0e3, 7.0e10, 4.0e-4, 2.0e-7  # Table 1
RHOA, EI = RHO * AREA, E * INERTIA
COUNTS = (1, 2, 3, 4, 6, 10)


def sine_basis(x, n, length):
    """Pinned-pinned comparison functions sin(k pi x / L): values, first and second derivatives."""
    k = np.arange(1, n + 1)[:, None] * np.pi / length
    return np.sin(k * x), k * np.cos(k * x), -k * k * np.sin(k * x)


def cantilever_basis(x, n, length):
    """The non-rotating clamped-free Euler-Bernoulli eigenfunctions and their derivatives."""
    rows = []
    for j in range(n):
        b = brentq(lambda b: np.cos(b) * np.cosh(b) + 1.0, (j + 0.5) * np.pi - 1.0, (j + 0.5) * np.pi + 1.0)
        k, s = b / length, (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
        ch, c, sh, sn = np.cosh(k * x), np.cos(k * x), np.sinh(k * x), np.sin(k * x)
        rows.append((ch - c - s * (sh - sn), k * (sh + sn - s * (ch - c)), k * k * (ch + c - s * (sh + sn))))
    return [np.array(r) for r in zip(*rows)]


def ritz_critical_speed(basis, n, length, axial):
    """Lowest omega with a non-trivial static solution: axial(x) = N(x) / (rho A omega^2)."""
    x, w = leggauss(400)
    x, w = (x + 1) * length / 2, w * length / 2
    phi, dphi, ddphi = basis(x, n, length)
    stiffness = EI * (ddphi * w) @ ddphi.T
    load = RHOA * ((phi * w) @ phi.T - (dphi * w * axial(x)) @ dphi.T)
    mu = eigh(load, stiffness, eigvals_only=True)  # omega^-2
    return float(np.sqrt(1.0 / mu.max()))


EXAMPLE = {
    # pinned-pinned, L = 20 m, both ends held axially: N = rho A w^2 (L^2/6 - x^2/2)
    2: dict(scene="weng1992_ex2.toml", omegas="1.8:3.0:25", basis=sine_basis, length=20.0,
            axial=lambda x: 20.0**2 / 6 - x * x / 2, paper="2.219"),
    # clamped at R = 10 m pointing inward: N = -rho A w^2 int_x^L (R - s) ds
    3: dict(scene="weng1992_ex3.toml", omegas="3.0:3.6:25", basis=cantilever_basis, length=10.0,
            axial=lambda x: -((10.0 * 10.0 - 50.0) - (10.0 * x - x * x / 2)), paper="3.238-3.239"),
}


def main():
    start = time.perf_counter()
    print("| example | basis | " + " | ".join(f"N = {n}" for n in COUNTS) + " | paper |")
    print("|---|---|" + "---|" * (len(COUNTS) + 1))
    for number, case in EXAMPLE.items():
        scene = flexdyn.load_scene(EXAMPLES / case["scene"])
        legendre = [flexdyn.modes(scene.replace(**{"beam.modes": n}), omegas=case["omegas"], count=1)
                    .critical["critical_omega"] for n in COUNTS]
        ritz = [ritz_critical_speed(case["basis"], n, case["length"], case["axial"]) for n in COUNTS]
        name = "sine series" if number == 2 else "cantilever modes"
        print(f"| {number} | flexdyn, N Legendre modes per field | "
              + " | ".join(f"{w:.4f}" for w in legendre) + f" | {case['paper']} |")
        print(f"| {number} | Euler-Bernoulli Ritz, N {name} | " + " | ".join(f"{w:.4f}" for w in ritz) + " | |")
    scene = flexdyn.load_scene(EXAMPLES / EXAMPLE[3]["scene"])
    speeds = [3.234, 3.235, 3.236, 3.237, 3.238, 3.239]
    r = flexdyn.modes(scene, omegas=speeds, count=1)
    print("\nExample 3, divergent mode above the critical speed (flexdyn beam path, 8 modes):\n")
    print("| omega (rad/s) | " + " | ".join(f"{w:g}" for w in speeds) + " |")
    print("|---|" + "---|" * len(speeds))
    print("| growth rate (1/s) | " + " | ".join(f"{g:.4f}" for g in r.growth[:, 0]) + " |")
    print("| e-folding time (s) | " + " | ".join(f"{1 / g:.2f}" for g in r.growth[:, 0]) + " |")
    print(f"\n{time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
