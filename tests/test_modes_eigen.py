"""Every eigen solve of a modes sweep ends (flexdyn.solvers.eigen): within ARPACK's capped attempts, by a
fallback (a looser tolerance with more Arnoldi vectors; the dense solver for a small pencil), or as a
solver failure naming the speed (exit 3); and the sweep reports each speed on stderr as it finishes.

The near-coincident roots are those of a square-section cantilever at rest, whose flap and lag frequencies
are equal: the Euler-Bernoulli closed form beta_n^2 sqrt(EI / rho A L^4) for both of each pair.
"""

import json
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.cli import main
from flexdyn.solvers import eigen

from beam_helpers import AREA, E, INERTIA, RHO

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")
BETA_L = np.array([1.8751040687, 4.6940911330])
#: ARPACK cannot meet this: a tolerance below round-off, 16 Arnoldi vectors for 12 roots, one restart
NEVER = (1e-30, 0.4, 1)


def square_strip(elements):
    """Example 1 as a solid: L = 10 m, a square section of the beam's EI and rho A, sliding clamp."""
    return flexdyn.load_scene(EX1, ["time.end=1"]).replace(**{"solid.elements": elements, "solid.clamp": "sliding"})


def test_coincident_flap_and_lag_pairs_within_the_cap():
    """Two coincident pairs (flap and lag, modes 1 and 2) from the first capped attempt, no fallback, at
    the closed form: the hex2 discretization error on 20 elements is +0.125 % (mode 1) and +0.603 %
    (mode 2), measured; the pairs agree to 2e-5 (the conditioning floor, test_modes.py)."""
    r = flexdyn.modes(square_strip(20), model="solid", omegas=[0.0], count=4)
    exact = np.repeat(BETA_L**2 / 10.0**2 * np.sqrt(E * INERTIA / (RHO * AREA)), 2)
    error = r.frequencies[0] / exact - 1
    assert np.all(error > 0) and np.all(error[:2] < 1.4e-3) and np.all(error[2:] < 6.5e-3), error
    assert r.frequencies[0, 1] == pytest.approx(r.frequencies[0, 0], rel=2e-5)
    assert r.frequencies[0, 3] == pytest.approx(r.frequencies[0, 2], rel=2e-5)
    assert r.critical["eigen_fallbacks"] == []


def test_a_solve_that_does_not_converge_falls_back_to_more_vectors(monkeypatch):
    scene = square_strip(20)
    reference = flexdyn.modes(scene, model="solid", omegas=[0.5], count=4).frequencies
    monkeypatch.setitem(eigen.ATTEMPTS, "quadratic", (NEVER, eigen.ATTEMPTS["quadratic"][0][:2] + (30,)))
    r = flexdyn.modes(scene, model="solid", omegas=[0.5], count=4)
    np.testing.assert_allclose(r.frequencies, reference, rtol=1e-9)  # both at the first attempt's tolerance
    [fallback] = r.critical["eigen_fallbacks"]
    assert fallback["omega"] == 0.5
    assert fallback["note"].startswith("quadratic: not converged in 1 restarts at tolerance 1e-30 with 16 vectors")
    assert fallback["note"].endswith("; converged at tolerance 1e-08 with 40 vectors")


def test_a_small_pencil_that_does_not_converge_is_solved_densely(monkeypatch):
    """6 elements (324 unknowns, under DENSE_LIMIT): the dense QZ gives the same pairs to the conditioning
    floor (2e-5, test_modes.py test_sparse_and_dense_eigen_solvers_agree)."""
    scene = square_strip(6)
    reference = flexdyn.modes(scene, model="solid", omegas=[0.0], count=4).frequencies
    monkeypatch.setitem(eigen.ATTEMPTS, "quadratic", (NEVER,))
    r = flexdyn.modes(scene, model="solid", omegas=[0.0], count=4)
    assert r.dofs <= eigen.DENSE_LIMIT
    np.testing.assert_allclose(r.frequencies, reference, rtol=2e-5)
    assert "solved densely" in r.critical["eigen_fallbacks"][0]["note"]


@pytest.mark.parametrize("problem,what", [("quadratic", "eigen solve"), ("stiffness", "stiffness eigenvalue")])
def test_a_large_pencil_that_does_not_converge_is_exit_3_naming_the_speed(problem, what, monkeypatch, tmp_path,
                                                                          capsys):
    monkeypatch.setitem(eigen.ATTEMPTS, problem, (NEVER,) if problem == "quadratic" else ((1e-30, 0.3, 1),))
    monkeypatch.setattr(eigen, "DENSE_LIMIT", 0)
    code = main(["modes", EX1, "--model", "solid", "--omega", "0:2:2", "--count", "4", "--out", str(tmp_path),
                 "--set", "solid.elements=6", "--set", "solid.clamp='sliding'"])
    err = capsys.readouterr().err
    assert code == 3
    assert f"flexdyn: solver failed: {what} failed at omega = 0 rad/s: ARPACK did not converge" in err, err
    assert "too many for the dense solver" in err
    assert err.rstrip().endswith(f"; nothing was written to {tmp_path}/") and not any(tmp_path.iterdir())


def test_the_sweep_reports_each_speed_as_it_finishes(tmp_path, capsys):
    assert main(["modes", EX1, "--omega", "0:2:3", "--count", "2", "--out", str(tmp_path)]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("modes: ")]
    assert [line.split(",")[0] for line in lines] == ["modes: 1/3 speeds", "modes: 2/3 speeds", "modes: 3/3 speeds"]
    assert lines[1].startswith("modes: 2/3 speeds, omega = 1 rad/s (steady state ") and "s elapsed" in lines[1]
    assert json.loads((tmp_path / "critical.json").read_text())["eigen_fallbacks"] == []
    assert main(["modes", EX1, "--omega", "0:2:3", "--count", "2", "--out", str(tmp_path), "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_the_critical_speed_search_records_its_indicator_fallbacks(monkeypatch):
    """Example 3 on 4 hex2 elements crosses its critical speed between 3 and 3.5 rad/s; with the first
    stiffness attempt made to fail, every indicator solve falls back: the two of the grid and the
    brentq search's (its ends again, then speeds inside the bracket), each in ``eigen_fallbacks``, and the critical
    speed is the one found without them (to the search's tolerance)."""
    scene = flexdyn.load_scene(EX1.replace("ex1", "ex3"), needs_time=False,
                               **{"solid.elements": 4, "solid.clamp": "sliding"})
    reference = flexdyn.modes(scene, model="solid", omegas=[3.0, 3.5], count=2).critical
    monkeypatch.setitem(eigen.ATTEMPTS, "stiffness", ((1e-30, 0.3, 1), eigen.ATTEMPTS["stiffness"][1]))
    critical = flexdyn.modes(scene, model="solid", omegas=[3.0, 3.5], count=2).critical
    assert critical["critical_omega"] == pytest.approx(reference["critical_omega"], abs=reference["tolerance"])
    inside = [f["omega"] for f in critical["eigen_fallbacks"] if 3.0 < f["omega"] < 3.5]
    # brentq evaluates the bracket's ends again: the grid's two, then the search's evaluations
    assert len(critical["eigen_fallbacks"]) == 2 + critical["evaluations"]
    assert len(inside) == critical["evaluations"] - 2 > 0
    assert all(f["note"].startswith("stiffness: not converged") for f in critical["eigen_fallbacks"])


def test_lowest_modes_fall_back_to_the_dense_solver(monkeypatch):
    """The reduced basis's modes (lowest_modes): when no ARPACK attempt converges, a small problem is solved
    densely, with a note; the lowest eigenvalues of a free-free spring chain's K x = kappa M x against
    the closed form 4 k/m sin^2(j pi / (2 (n + 1))) (a fixed-fixed chain of n unit masses)."""
    import scipy.sparse as sp

    n = 30
    K = sp.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1], format="csc")
    M = sp.identity(n, format="csc")
    exact = 4 * np.sin(np.arange(1, 5) * np.pi / (2 * (n + 1))) ** 2
    values, X = eigen.lowest_modes(K, M, 4)
    assert np.abs(values - exact).max() < 1e-12
    monkeypatch.setitem(eigen.ATTEMPTS, "stiffness", ((1e-30, 0.3, 1),))
    notes = []
    values, X = eigen.lowest_modes(K, M, 4, notes=notes)
    assert np.abs(values - exact).max() < 1e-12 and "solved densely" in notes[0]
    assert np.abs(K @ X - X * values).max() < 1e-12
