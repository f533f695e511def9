"""The two-level multigrid preconditioner (solver.linear = "gmres-sections") and the solid's coarse
spaces: exact polynomial fields, the direct solve's solution, iterations that do not grow as the beam
refines along its axis, and a run through the scene."""

import json

import numpy as np
import pytest

import flexdyn
from flexdyn.cli import main
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.solid.prolongation import _scalar
from flexdyn.solvers import linear, multigrid

EX1 = "examples/weng1992_ex1.toml"
STEP = 0.01  #: Example 1's time step: the tangent's coefficients cq = h^2/4, cv = h/2 (Newmark)


def _beam(elements, section=2, extra=()):
    """Example 1's beam (10 m, clamped root) in Hex2 spinning at 4 rad/s: the model, and its residual and
    tangent at a random state with the coefficients of a Newmark step of 0.01 s."""
    scene = flexdyn.load_scene(EX1, overrides=[f"solid.elements={elements}", f"solid.section_elements={section}",
                                               'solid.clamp="full"', 'motion.kind="constant"', "motion.omega=4.0",
                                               *extra])
    model = build_model(scene, "solid", build_motion(scene))
    q, v = np.random.default_rng(1).normal(scale=1e-5, size=(2, model.ndof))
    r, J = model.evaluate(1.0, q, v, np.zeros_like(q), STEP ** 2 / 4, STEP / 2, 1.0)
    return model, r, J


@pytest.mark.parametrize("element", ["hex2", "tetp2"])
def test_linear_prolongation_reproduces_linear_fields(element):
    """P1 is contained in P2: interpolated at the quadratic nodes, the vertices' coordinates give every
    node's coordinates, and a linear field vanishing at the clamp comes over exactly on the free
    coordinates."""
    model, _, _ = _beam(4, extra=[f'solid.element="{element}"'])
    P, vertex_node = _scalar(model.mesh, model.basis)
    np.testing.assert_allclose(P @ model.mesh.p.T, model.X, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(model.X[vertex_node], model.mesh.p.T)

    def field(x):  # zero on the clamped root x = 0
        return np.outer(x[:, 0], [1.0, -2.0, 0.5]).ravel()

    coarse, fine = model.coarse_prolongation("linear"), field(model.X)[model._free]
    vertices = field(model.mesh.p.T)
    free = np.zeros(3 * model.nodes, dtype=bool)
    free[model._free] = True
    kept = free[(3 * vertex_node[:, None] + np.arange(3)).ravel()]
    np.testing.assert_allclose(coarse @ vertices[kept], fine, rtol=0, atol=1e-14 * np.abs(fine).max())


@pytest.mark.parametrize("grading", [1.0, 4.0])
def test_section_space_holds_the_rigid_body_modes(grading):
    """The six rigid-body motions are polynomials of degree 1 over each section: the coarse space holds
    them exactly, its columns orthonormal, with 30 a node plane (10 cubic monomials, 3 components; 2 n planes off the clamped root),
    on a uniform and on a graded mesh."""
    model, _, _ = _beam(6, extra=[f"solid.grading={grading}", "probes.tip.s=9.0"])  # (tip: outside when graded)
    P = model.coarse_prolongation("sections")
    modes = model.rigid_body_modes()
    assert P.shape[1] == 30 * 2 * 6
    np.testing.assert_allclose((P.T @ P).toarray(), np.eye(P.shape[1]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(P @ (P.T @ modes), modes, rtol=0, atol=1e-12 * np.abs(modes).max())


def test_gmres_sections_reaches_the_direct_solution():
    """On a stubby clamped block (0.4 m, 10 x 2 x 2 Hex2, 1,500 unknowns) the two-level cycle
    preconditions GMRES to SuperLU's solution."""
    model, r, J = _beam(10, extra=["body.length=0.4", "probes.tip.s=0.4"])
    direct = linear.SuperLU().factorize(J).solve(r)
    solver = linear.GMRES(rtol=1e-11, direct=linear.TwoLevel("sections"), threshold=linear.TwoLevel.THRESHOLD)
    solver.coarse_space(model.coarse_prolongation)
    x = solver.factorize(J).solve(r)
    assert solver.stats.refreshes == 0 and solver.summary()["preconditioner"] == "two-level-sections"
    np.testing.assert_allclose(x, direct, rtol=0, atol=1e-8 * np.abs(direct).max())


def test_gmres_sections_converges_on_a_slender_beam():
    """On Example 1's beam in 40 x 2 x 2 Hex2 (6,000 unknowns, elements 13 times longer than their
    section size) GMRES reaches a relative residual of 1e-11 in a few tens of iterations."""
    model, r, J = _beam(40)
    solver = linear.GMRES(rtol=1e-11, direct=linear.TwoLevel("sections"), threshold=linear.TwoLevel.THRESHOLD)
    solver.coarse_space(model.coarse_prolongation)
    x = solver.factorize(J).solve(r)
    assert solver.stats.refreshes == 0 and solver.stats.iterations < 40
    assert np.linalg.norm(J @ x - r) <= 1e-11 * np.linalg.norm(r)


@pytest.mark.slow
def test_p_multigrid_does_not_converge_on_a_slender_beam():
    """The linear elements' coarse space on the same beam: their Galerkin operator locks in bending and
    GMRES does not converge in its 200 iterations (the reason for the section planes)."""
    model, r, J = _beam(40)
    linear_elements = linear.GMRES(direct=linear.TwoLevel("linear"), threshold=linear.TwoLevel.THRESHOLD)
    linear_elements.coarse_space(model.coarse_prolongation)
    with pytest.raises(np.linalg.LinAlgError, match="did not converge"):
        linear_elements.factorize(J).solve(r)


@pytest.mark.slow
def test_iterations_do_not_grow_as_the_beam_refines_along_its_axis():
    """20, 40 and 80 elements along the beam (3,000 to 12,000 unknowns): the coarse space resolves the
    axis as the mesh does, so GMRES's iterations to 1e-8 stay flat (13, 14, 10 observed)."""
    counts = []
    for elements in (20, 40, 80):
        model, r, J = _beam(elements)
        solver = linear.make("gmres-sections", J)
        solver.coarse_space(model.coarse_prolongation)
        solver.factorize(J).solve(r)
        counts.append(solver.stats.iterations)
    assert max(counts) < 20 and counts[-1] <= 1.25 * counts[0], counts


def test_a_run_with_gmres_sections_steps_as_superlu(tmp_path):
    """The scene's solver.linear = "gmres-sections": the run hands the solid's coarse space to the
    preconditioner, steps to SuperLU's tip history and reports its statistics in summary.json."""
    overrides = ["solid.elements=4", "time.end=0.1", "motion.spinup_time=1.0", "output.plot=false"]
    runs = {}
    for name in ("superlu", "gmres-sections"):
        scene = flexdyn.load_scene(EX1, overrides=[*overrides, f'solver.linear="{name}"'])
        runs[name] = flexdyn.run(scene, model="solid", out=tmp_path / name, progress=False)
    stats = json.loads((tmp_path / "gmres-sections" / "summary.json").read_text())["linear_solver"]
    assert stats["preconditioner"] == "two-level-sections" and stats["iterations"] > 0 and stats["solves"] > 0
    tip = {name: r.probes["tip"][:, 1] for name, r in runs.items()}
    assert np.abs(tip["superlu"]).max() > 1e-6
    np.testing.assert_allclose(tip["gmres-sections"], tip["superlu"], rtol=0, atol=1e-9)


def test_gmres_sections_on_a_beam_model_is_an_input_error(tmp_path, capsys):
    code = main(["run", EX1, "--model", "beam", "--out", str(tmp_path), "--set", "time.end=0.02",
                 "--set", 'solver.linear="gmres-sections"'])
    err = capsys.readouterr().err
    assert code == 2 and "solver.linear" in err and "solid" in err


def test_the_column_by_column_product_is_scipys_block_product():
    """multigrid.product (one product per column below BLOCK columns, a block above) against scipy's block
    product on a tangent, every width from 1 to BLOCK + 1, C- and Fortran-ordered: equal to round-off (measured
    0, the same sums in the same order)."""
    _, _, J = _beam(4)
    J = J.tocsr()
    rng = np.random.default_rng(2)
    for k in range(1, multigrid.BLOCK + 2):
        X = rng.standard_normal((J.shape[0], k))
        for block in (X, np.asfortranarray(X)):
            reference = J @ block
            assert np.abs(multigrid.product(J, block) - reference).max() <= 1e-14 * np.abs(reference).max()
    x = X[:, 0]
    np.testing.assert_array_equal(multigrid.product(J, x), J @ x)
