"""The linear-solver seam: each back end on a tangent of the solid, GMRES's kept preconditioner,
the ``auto`` choice and the missing-package error."""

import json
import sys

import numpy as np
import pytest
import scipy.sparse as sp

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.cli import main
from flexdyn.solvers import linear

EX1 = "examples/weng1992_ex1.toml"
STEP = 0.01  #: Example 1's time step: the tangent's coefficients cq = h^2/4, cv = h/2 (Newmark)


def _installed(module):
    try:
        __import__(module)
    except ImportError:
        return False
    return True


BACKENDS = ["dense", "superlu", "superlu-colamd", "gmres"] + (["pardiso"] if _installed("pypardiso") else [])


@pytest.fixture(scope="module")
def solid():
    """Example 1's solid (8 Hex2 elements, 444 unknowns) spinning at 4 rad/s, deflected 1 mm at random."""
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=8", 'motion.kind="constant"', "motion.omega=4.0"])
    model = build_model(scene, "solid", build_motion(scene))
    rng = np.random.default_rng(1)
    q, v = rng.normal(scale=1e-3, size=(2, model.ndof))
    return model, q, v


def tangent(solid, h=STEP):
    model, q, v = solid
    r, J = model.evaluate(1.0, q, v, np.zeros_like(q), h * h / 4, h / 2, 1.0)
    return r, J


def relative_residual(J, x, b):
    return np.linalg.norm(J @ x - b) / np.linalg.norm(b)


@pytest.mark.parametrize("name", BACKENDS)
def test_each_backend_solves_a_tangent_of_the_solid(solid, name):
    """Relative residual at round-off, GMRES's at its tolerance (the tangent is nonsymmetric through
    Coriolis: check it is)."""
    r, J = tangent(solid)
    assert abs(J - J.T).max() > 1e-10 * abs(J).max()  # well above round-off
    solver = linear.make(name, J).factorize(J)
    x = solver.solve(r)
    assert relative_residual(J, x, r) < getattr(solver, "rtol", 1e-10)  # GMRES: to its tolerance
    y = solver.solve(2 * r)  # the kept factors serve another right-hand side
    assert np.allclose(y, 2 * x, rtol=1e-8, atol=1e-12 * np.abs(x).max())
    assert solver.summary()["name"] == name.split("-")[0] and solver.stats.factorizations == 1 and solver.stats.solves == 2


def test_gmres_with_a_stale_preconditioner_converges(solid):
    """Preconditioned by the factors of the tangent of a step twice as long (the step before a
    halving), GMRES reaches the tolerance on the new tangent in a few iterations, no new factorization."""
    model, q, v = solid
    _, old = tangent(solid, 2 * STEP)
    r, J = tangent(solid)
    solver = linear.GMRES(rtol=1e-11).factorize(old).factorize(J)
    x = solver.solve(r)
    assert relative_residual(J, x, r) < 1e-10
    assert solver.stats.factorizations == 1 and 1 < solver.stats.iterations <= solver.threshold
    assert solver.stats.refreshes == 0


def test_gmres_refreshes_its_preconditioner_when_the_iterations_grow(solid):
    """The undeformed tangent preconditions the one at a random 1 mm deformation (strains of some
    per cent across the 15 mm section) badly: past the threshold the current tangent is factorized."""
    model, q, v = solid
    _, old = model.evaluate(1.0, 0 * q, 0 * v, 0 * q, STEP ** 2 / 4, STEP / 2, 1.0)
    r, J = tangent(solid)
    solver = linear.GMRES(rtol=1e-11).factorize(old).factorize(J)
    x = solver.solve(r)
    assert relative_residual(J, x, r) < 1e-10
    assert solver.stats.refreshes == 1 and solver.stats.factorizations == 2
    before = solver.stats.iterations
    solver.solve(r)  # now preconditioned by J's own factors: one or two iterations, no refresh
    assert solver.stats.refreshes == 1 and solver.stats.iterations - before <= 2


def test_auto_choice(monkeypatch):
    """Dense LAPACK for dense tangents; SuperLU for sparse ones, installed PARDISO or not: the minimum
    degree ordering for the accurate solves (modes, equilibria: ``factorize``) at any size and for
    time stepping (``make``) below ``LARGE`` unknowns, COLAMD for time stepping from there."""
    assert isinstance(linear.make("auto", np.eye(3)), linear.Dense)
    for installed in (True, False):
        if not installed:
            monkeypatch.setitem(sys.modules, "pypardiso", None)
        for n, stepping in ((10, "MMD_AT_PLUS_A"), (linear.LARGE, "COLAMD")):
            A = sp.identity(n, format="csr")
            chosen = linear.make("auto", A)
            assert isinstance(chosen, linear.SuperLU) and chosen.ordering == stepping
            assert linear.factorize(A).ordering == "MMD_AT_PLUS_A"


@pytest.mark.skipif(not _installed("pypardiso"), reason="pypardiso not installed")
def test_pardiso_loads_the_environments_mkl_runtime_without_a_search(monkeypatch):
    """With the mkl wheel's runtime in sys.prefix/lib, pypardiso is pointed at it (its own recursive
    search of sys.prefix/lib took 2.7 s at import and per solver in this environment)."""
    import glob
    import os

    monkeypatch.delenv("PYPARDISO_MKL_RT", raising=False)
    wheel = glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*"))
    if not wheel:
        pytest.skip("MKL's runtime is not where the mkl wheel puts it (a conda or system MKL)")
    solver = linear.Pardiso()
    assert os.environ["PYPARDISO_MKL_RT"] in wheel and solver.solver.libmkl._name == os.environ["PYPARDISO_MKL_RT"]


@pytest.mark.skipif(not _installed("pypardiso"), reason="pypardiso not installed")
def test_pardiso_refactors_a_pattern_it_has_analysed(solid):
    """A second matrix of the same pattern takes PARDISO's numerical phase only (the ordering kept):
    its solve satisfies the new matrix, not the old one's factors."""
    r, J = tangent(solid)
    _, J2 = tangent(solid, 2 * STEP)
    solver = linear.Pardiso().factorize(J)
    pattern = solver.pattern
    x = solver.factorize(J2).solve(r)
    assert solver.pattern is pattern  # not analysed again
    assert relative_residual(J2, x, r) < 1e-10 and relative_residual(J, x, r) > 1e-3
    solver.refresh()  # after the mass matrix, or a failed step: analysed again
    assert relative_residual(J, solver.factorize(J).solve(r), r) < 1e-10 and solver.pattern is not pattern


def _block():
    """A stubby clamped block (0.4 m x 39 mm x 39 mm, 10 x 2 x 2 Hex2, 1,500 unknowns) spinning at 4 rad/s,
    its tangent at a random state and the model: multigrid's coarse levels matter on it."""
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=10", "solid.section_elements=2", "body.length=0.4",
                                               "probes.tip.s=0.4", 'solid.clamp="full"', 'motion.kind="constant"',
                                               "motion.omega=4.0"])
    model = build_model(scene, "solid", build_motion(scene))
    q, v = np.random.default_rng(1).normal(scale=1e-5, size=(2, model.ndof))
    r, J = model.evaluate(1.0, q, v, np.zeros_like(q), STEP ** 2 / 4, STEP / 2, 1.0)
    return model, r, J


@pytest.mark.skipif(not _installed("pyamg"), reason="pyamg not installed")
def test_gmres_amg_reaches_the_direct_solution_with_the_rigid_body_modes():
    """Smoothed aggregation on the rigid-body near-nullspace (two levels) preconditions GMRES to the
    direct solve's solution; with the translations alone it does not converge in GMRES's iterations."""
    model, r, J = _block()
    modes = model.rigid_body_modes()
    K = model.evaluate(1.0, 0 * r, 0 * r, 0 * r, 1.0, 0.0, 0.0)[1]
    assert np.abs(K @ modes[:, 3:]).sum() < 1e-3 * np.abs(K @ np.random.default_rng(0).normal(size=(r.size, 3))).sum()
    direct = linear.SuperLU().factorize(J).solve(r)
    solver = linear.GMRES(rtol=1e-11, direct=linear.AMG(max_coarse=100), threshold=linear.AMG.THRESHOLD)
    solver.near_nullspace(modes)
    x = solver.factorize(J).solve(r)
    assert len(solver.direct.hierarchy.levels) >= 2 and solver.stats.refreshes == 0
    assert relative_residual(J, x, r) < 1e-11
    np.testing.assert_allclose(x, direct, rtol=0, atol=1e-8 * np.abs(direct).max())
    translations = linear.GMRES(direct=linear.AMG(max_coarse=100), threshold=linear.AMG.THRESHOLD).factorize(J)
    with pytest.raises(np.linalg.LinAlgError, match="did not converge"):
        translations.solve(r)


def test_rcm_keeps_dense_rows_last():
    """A bordered matrix (a rigid coordinate coupled to every node) still factors without fill:
    the dense row and column go last, and the solve matches the dense one."""
    n = 400
    A = sp.diags([-1.0, 4.0, -1.0], [-1, 0, 1], shape=(n, n)).tolil()
    A[:, 0] = 0.01
    A[0, :] = 0.01
    A[0, 0] = 5.0
    A = A.tocsc()
    solver = linear.SuperLU(ordering="RCM").factorize(A)
    assert solver.permutation[-1] == 0
    assert solver.lu.L.nnz + solver.lu.U.nnz < 6 * n
    b = np.arange(n, dtype=float)
    np.testing.assert_allclose(solver.solve(b), np.linalg.solve(A.toarray(), b), rtol=1e-12)


def test_singular_matrix_raises_for_every_direct_backend():
    J = sp.csr_matrix(np.array([[1.0, 1.0], [1.0, 1.0]]))
    for name in [n for n in BACKENDS if n != "gmres"]:
        with pytest.raises(np.linalg.LinAlgError, match="singular"):
            linear.make(name, J).factorize(J).solve(np.array([1.0, 2.0]))  # not in the range of J


@pytest.mark.parametrize("backend, package", [("pardiso", "pypardiso"), ("gmres-amg", "pyamg")])
def test_missing_package_is_an_input_error(tmp_path, capsys, monkeypatch, backend, package):
    monkeypatch.setitem(sys.modules, package, None)
    code = main(["run", EX1, "--model", "solid", "--out", str(tmp_path), "--set", "time.end=0.02",
                 "--set", "solid.elements=2", "--set", f'solver.linear="{backend}"'])
    err = capsys.readouterr().err
    assert code == 2 and "solver.linear" in err and "pip install" in err and package in err


def test_runs_report_the_solver_and_agree_across_backends(tmp_path):
    """The same 10 steps of Example 1's solid with SuperLU (modified Newton) and GMRES (Newton-Krylov):
    tip histories equal to well inside the Newton tolerance's effect, statistics in summary.json."""
    overrides = ["solid.elements=4", "time.end=0.1", "motion.spinup_time=1.0", "output.plot=false"]
    runs = {}
    for name in ("superlu", "gmres"):
        scene = flexdyn.load_scene(EX1, overrides=[*overrides, f'solver.linear="{name}"'])
        runs[name] = flexdyn.run(scene, model="solid", out=tmp_path / name, progress=False)
    stats = {name: json.loads((tmp_path / name / "summary.json").read_text())["linear_solver"] for name in runs}
    assert stats["superlu"]["name"] == "superlu" and stats["gmres"]["name"] == "gmres"
    assert stats["superlu"]["iterations"] == 0 and stats["gmres"]["iterations"] > 0
    assert stats["gmres"]["factorizations"] < runs["gmres"].summary["newton_iterations"]
    tip = {name: r.probes["tip"][:, 1] for name, r in runs.items()}
    assert np.abs(tip["superlu"]).max() > 1e-6
    np.testing.assert_allclose(tip["gmres"], tip["superlu"], rtol=0, atol=1e-9)


def test_a_solver_object_passed_through_the_api():
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", "time.end=0.03", "output.plot=false"])
    solver = linear.SuperLU(ordering="COLAMD")
    result = flexdyn.run(scene, model="solid", progress=False, linear_solver=solver)
    assert result.summary["linear_solver"]["name"] == "superlu" and solver.stats.solves > 0


@pytest.mark.skipif(not _installed("pyamg"), reason="pyamg not installed")
def test_a_solid_run_hands_its_rigid_body_modes_to_gmres_amg():
    """Through the API with a solver object: the run gives the solid's six rigid-body modes to AMG
    and steps to the same tip history as SuperLU."""
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", "time.end=0.3", "output.plot=false"])
    solver = linear.make("gmres-amg", None)
    amg = flexdyn.run(scene, model="solid", progress=False, linear_solver=solver)
    direct = flexdyn.run(scene, model="solid", progress=False, linear_solver=linear.SuperLU())
    assert solver.direct.modes.shape == (solver.matrix.shape[0], 6)
    assert amg.summary["linear_solver"]["preconditioner"] == "amg"
    tip = np.abs(direct.probes["tip"]).max()
    assert tip > 1e-7
    np.testing.assert_allclose(amg.probes["tip"], direct.probes["tip"], rtol=0, atol=1e-6 * tip)


def test_gmres_infinity_norm_in_blocks_is_scipys():
    """GMRES's |A|_inf, summed in blocks of rows (empty rows at a block's end included), is scipy's."""
    A = sp.random(300, 300, density=0.02, format="csr", random_state=0)
    A.data -= 0.5
    A = sp.vstack([A, sp.csr_matrix((4, 300)), A, sp.csr_matrix((4, 300))]).tocsr()
    assert linear._infinity_norm(A, rows=37) == pytest.approx(abs(A).sum(axis=1).max(), rel=1e-14)
