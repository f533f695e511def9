"""The reduction basis without factors (issue 23, item 4; flexdyn.solvers.iterative) against the direct path.

On Example 1's 40 x 1 x 1 Hex2 solid (2,172 unknowns at rest, elements of the aspect of the 400 x 10 x 10
mesh's), the peer is the factorized path: shift-invert ARPACK on SuperLU's factors
(flexdyn.solvers.eigen.lowest_modes) and SuperLU's solves:

* the lowest modes by subspace iteration on the two-level cycle's CG solves: their frequencies and shapes;
* the block CG solves of the load responses and the static derivatives' right-hand sides;
* Example 1 run on the reduced model built either way: the peak tip v;
* ``reduced.solver``: auto takes the factors below ITERATIVE_FROM unknowns, a bad value is exit 2.
"""

import numpy as np
import pytest
import scipy.sparse as sp

import flexdyn
from flexdyn.errors import SceneError
from flexdyn.kinematics.motion import FrameState
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.reduced import basis
from flexdyn.models.registry import build_model
from flexdyn.solvers import eigen, iterative
from flexdyn.solvers.equilibrium import static_equilibrium
from flexdyn.solvers.linear import factorize

EX1 = "examples/weng1992_ex1.toml"
SMALL = {"solid.elements": 40, "solid.section_elements": 1, "output.plot": False, "reduced.modes": 4,
         "time.step": 0.02}


@pytest.fixture(scope="module")
def solid():
    scene = flexdyn.load_scene(EX1, **SMALL)
    return build_model(scene, "solid", build_motion(scene))


@pytest.fixture(scope="module")
def pencil(solid):
    z = np.zeros(solid.ndof)
    K = sp.csr_matrix(solid.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1])
    M = sp.csr_matrix(solid.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1])
    return K, M, iterative.StiffnessCG(solid.coarse_prolongation).factorize(K)


def test_the_lowest_modes_are_shift_inverts(pencil):
    """Frequencies within 2e-6 of ARPACK's (measured 6.1e-7 with the test extras and PARDISO installed, 1.26e-6
    with SuperLU alone, `.[test]`, with every solve to RTOL; 3.6e-7 with PARDISO and the solves stopped at
    SOLVE_REDUCTION: the floor of the products with K, by which the iteration's Ritz values wander, see
    EIGEN_TOLERANCE); the two bending pairs span ARPACK's planes to 1e-7 (the sine of the largest principal
    angle: measured 3.7e-8, 2.1e-8 to RTOL)."""
    K, M, cg = pencil
    kappa, X = iterative.lowest_modes(K, M, 5, cg)
    direct, Xd = eigen.lowest_modes(K, M, 5)
    assert np.abs(np.sqrt(kappa / direct) - 1).max() < 2e-6
    assert np.abs(X.T @ (M @ X) - np.eye(5)).max() < 1e-12
    for pair in (slice(0, 2), slice(2, 4)):
        cosines = np.linalg.svd(Xd[:, pair].T @ (M @ X[:, pair]), compute_uv=False)
        assert np.sqrt(np.clip(1 - cosines**2, 0, None)).max() < 1e-7


def test_block_cg_solves_are_direct_solves(solid, pencil):
    """K^-1 of a block of right-hand sides (mass times modes, as the second Krylov vectors; stiffness times
    random vectors): within 3e-6 of SuperLU's in the energy norm (measured 1.6e-6; SuperLU's own residual
    is 1e-6 of the right-hand side on this stiffness)."""
    K, M, cg = pencil
    rng = np.random.default_rng(0)
    _, Xd = eigen.lowest_modes(K, M, 3)
    B = np.column_stack([M @ Xd, K @ rng.standard_normal((solid.ndof, 2))])
    Yd = factorize(K).solve(B)
    assert _energy_error(K, cg.solve(B), Yd).max() < 3e-6
    assert _energy_error(K, cg.solve(B[:, 1])[:, None], Yd[:, 1:2]).max() < 3e-6  # one column alone


def test_a_warm_start_reaches_the_same_solve_sooner(solid, pencil):
    """``solve_from`` (the subspace iteration's start ``X / kappa``): from ARPACK's modes over their eigenvalues,
    the solves of ``K Y = M X`` within 3e-6 of SuperLU's in the energy norm, as from zero (measured 1.4e-6 and
    1.3e-6), in fewer iterations (measured 7 against 11)."""
    K, M, cg = pencil
    kappa, Xd = eigen.lowest_modes(K, M, 3)
    B = M @ (Xd + 1e-4 * np.random.default_rng(1).standard_normal(Xd.shape))  # not quite the modes
    Yd = factorize(K).solve(B)
    cold, warm = (iterative.StiffnessCG(solid.coarse_prolongation).factorize(K) for _ in range(2))
    errors = [_energy_error(K, cold.solve(B), Yd), _energy_error(K, warm.solve_from(B, Xd / kappa), Yd)]
    assert max(e.max() for e in errors) < 3e-6
    assert warm.stats.iterations < cold.stats.iterations


def test_the_inexact_newton_steady_state_is_the_direct_one(solid):
    """The steady state at 6 rad/s by Newton with each correction solved by CG only to the forcing term
    ``min(0.1, |R| / |R(0)|)`` (equilibrium.FORCING) against Newton on SuperLU's exact corrections: the same
    displacements to 1e-10 of the largest (measured 3.3e-12) and both residuals within the tolerance 1e-10
    of the load (measured 8.6e-12, 8.9e-12)."""
    frozen = basis._Frozen(solid, FrameState(0.0, np.array([0.0, 0.0, 6.0]), np.zeros(3), np.eye(3), np.zeros(3)))
    direct = static_equilibrium(frozen)
    inexact = static_equilibrium(frozen, linear=iterative.StiffnessCG(solid.coarse_prolongation))
    assert np.abs(inexact - direct).max() < 1e-10 * np.abs(direct).max()
    z = np.zeros(solid.ndof)
    load = np.linalg.norm(frozen.evaluate(0.0, z, z, z, 0.0, 0.0, 0.0, tangent=False)[0])
    for q in (direct, inexact):
        assert np.linalg.norm(frozen.evaluate(0.0, q, z, z, 1.0, 0.0, 0.0, tangent=False)[0]) <= 1e-10 * load


def _energy_error(K, Y, reference):
    """The relative error of each column of ``Y`` in the energy norm of ``K``."""
    E = Y - reference
    return np.sqrt(np.einsum("ij,ij->j", E, K @ E) / np.einsum("ij,ij->j", reference, K @ reference))


@pytest.mark.slow  # two reductions and two runs: 9 s
def test_example1_on_the_iterative_basis(tmp_path, monkeypatch):
    """Example 1 (0-20 s, the basis at 6 rad/s with its static derivatives, 19 coordinates): the peak tip v
    on the basis built without factors within 5e-5 of the one built with them (measured 4.4e-6: -0.5725873
    against -0.5725848 m; 1.3e-5 and 3.3e-5 with the same solves in other blocks and to other tolerances: the
    round-off of vectors nearly in the span of the others, which Gram-Schmidt magnifies; the same on every
    run since the coarse start is deterministic; with ARPACK's random start it scattered from 1.5e-5 to 6.6e-5)."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    peaks = {}
    for solver in ("direct", "iterative"):
        scene = flexdyn.load_scene(EX1, **SMALL, **{"reduced.solver": solver})
        peaks[solver] = flexdyn.run(scene, model="reduced").probes["tip"][:, 1].min()
    assert abs(peaks["iterative"] / peaks["direct"] - 1) < 5e-5


def test_auto_chooses_by_size(solid, monkeypatch):
    assert basis.stiffness_solver(solid, "auto") is None and basis.stiffness_solver(solid, "direct") is None
    assert isinstance(basis.stiffness_solver(solid, "iterative"), iterative.StiffnessCG)
    monkeypatch.setattr(basis, "ITERATIVE_FROM", solid.ndof)
    assert isinstance(basis.stiffness_solver(solid, "auto"), iterative.StiffnessCG)


def test_a_bad_solver_is_exit_2():
    with pytest.raises(SceneError, match="reduced.solver"):
        flexdyn.load_scene(EX1, **{"reduced.solver": "cholesky"})
    with pytest.raises(SceneError) as error:
        basis.stiffness_solver(None, "cholesky")
    assert error.value.key == "reduced.solver"
