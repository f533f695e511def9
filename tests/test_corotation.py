"""The kept factorization in co-rotated frames (flexdyn.solvers.corotation).

The external facts: the polar decomposition of ``F = R U``; the covariance of the total-Lagrangian
tangent under a superposed rigid rotation, ``K_T(Q x) = Q^ K_T(x) Q^T`` (the module's Eq. 1), which
makes the turned kept factors Newton's exact correction for a rigidly turned state; and full
Newton's own solution, which the modified iteration must reach to its tolerance.
"""

import math

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.motion import NoMotion, axis_rotation
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.solid import SolidModel
from flexdyn.models.solid.mesh import beam_mesh, section
from flexdyn.solvers.corotation import CorotatedTangent, polar_rotations
from flexdyn.solvers.integrator import Scheme, StepStats, integrate
from flexdyn.solvers.linear import Dense

EX1 = "examples/weng1992_ex1.toml"
Q = axis_rotation(np.array([1.0, 2.0, 3.0]) / math.sqrt(14), math.radians(35))


def test_polar_rotations_recover_the_rotation_of_a_stretch():
    """``F = R U`` with ``U`` symmetric positive definite: the polar factor is ``R``."""
    rng = np.random.default_rng(1)
    A = rng.normal(size=(5, 3, 3))
    U = np.eye(3) + 0.2 * (A + np.swapaxes(A, 1, 2))
    R = np.stack([axis_rotation(v / np.linalg.norm(v), 0.3 * k) for k, v in enumerate(rng.normal(size=(5, 3)))])
    np.testing.assert_allclose(polar_rotations(R @ U), R, atol=1e-13)


def _free_block():
    """A free (unsupported) square-section solid of Example 1, 3 Hex2 elements, no frame motion."""
    scene = flexdyn.load_scene(EX1, ["solid.elements=3", "solid.section_elements=1", "output.plot=false"])
    _, _, density = section(scene)
    model = SolidModel(beam_mesh(scene), "hex2", density, scene.material.young, scene.poisson, NoMotion(), {})
    return scene, model


def _turned(model, u):
    """The coordinates of the configuration ``Q (r0 + u)``: ``Q (r0 + u) - r0``."""
    return ((model.X + u) @ Q.T - model.X).ravel()


def test_a_rigid_turn_turns_the_frames_and_the_tangent_and_the_kept_factors_solve_exactly():
    """A bent and twisted state ``x`` and the same state turned rigidly, ``Q x``: every node's frame
    turns by ``Q``; the step's tangent ``M + c K_T`` turns as ``Q^ J Q^T``; and the factors of ``J(x)``
    applied in the turned frames give ``J(Q x)^-1 r``, Newton's exact correction."""
    scene, model = _free_block()
    X = model.X
    L = scene.body.length
    u = np.column_stack([0.01 * X[:, 1] * X[:, 0] / L, 0.5 * (X[:, 0] / L) ** 2, 0.05 * X[:, 0] / L * X[:, 1]])
    q, q_turned = u.ravel(), _turned(model, u)
    frames, turned = model.nodal_frames(q), model.nodal_frames(q_turned)
    np.testing.assert_allclose(turned.rotations @ np.swapaxes(frames.rotations, 1, 2),
                               np.broadcast_to(Q, frames.rotations.shape), atol=1e-12)
    assert np.abs(frames.rotations - np.eye(3)).max() > 0.02  # the state itself is turned, not just Q

    cq, z = 0.04 ** 2 / 4, np.zeros(model.ndof)
    J = model.evaluate(0.0, q, z, z, cq, 0.0, 1.0)[1].toarray()
    J_turned = model.evaluate(0.0, q_turned, z, z, cq, 0.0, 1.0)[1].toarray()
    Qhat = np.kron(np.eye(model.nodes), Q)
    np.testing.assert_allclose(J_turned, Qhat @ J @ Qhat.T, atol=1e-11 * np.abs(J).max())

    tangent = CorotatedTangent(model.nodal_frames, reuse=True, linear=Dense())
    r = np.random.default_rng(2).normal(size=model.ndof)
    tangent.solve(J, r, key=(cq,), q=q)

    def backward_error(da):  # of da as a solution of the turned state's system
        return np.abs(J_turned @ da - r).max() / (np.abs(J_turned).max() * np.abs(da).max())

    assert backward_error(tangent.solve(None, r, key=(cq,), q=q_turned)) <= 1e-13  # round-off
    assert backward_error(tangent.linear.solve(r)) > 1e-5  # the factors unturned: far off


def _tip_history(scene, model, stats, corotated):
    n = model.ndof
    return np.array([model.probe(s.q) for s in integrate(
        model, Scheme.from_scene(scene.integrator), np.zeros(n), np.zeros(n), 0.0, scene.time.end,
        scene.time.step, 1e-10, 10, stats=stats, reuse_tangent=corotated is not None, corotated=corotated)])


@pytest.mark.slow
def test_corotated_kept_factors_follow_full_newton_with_fewer_factorizations():
    """Example 1's solid (20 Hex2, full clamp), 0-3 s at dt = 0.04 s (tip v up to 0.1 m, the sections
    turned by 0.02 rad): the co-rotated kept factors, the plain kept ones and a fresh tangent every
    iteration.  Each step is solved to 1e-10 m, so the histories agree to 2 N tol (N = 75 steps); the
    co-rotated factors are renewed less than half as often as the plain ones."""
    scene = flexdyn.load_scene(EX1, ['solid.clamp="full"', "time.end=3.0", "time.step=0.04", "output.plot=false"])
    model = build_model(scene, "solid", build_motion(scene))
    turned, plain, full = StepStats(), StepStats(), StepStats()
    v_turned = _tip_history(scene, model, turned, True)
    v_plain = _tip_history(scene, model, plain, False)
    v_full = _tip_history(scene, model, full, None)
    assert turned.steps == plain.steps == full.steps == 75
    assert np.abs(v_full).max() > 0.05
    assert np.abs(v_turned - v_full).max() <= 2 * 75 * 1e-10
    assert np.abs(v_plain - v_full).max() <= 2 * 75 * 1e-10
    assert 2 * turned.factorizations < plain.factorizations


@pytest.mark.parametrize("model, extra, says", [
    ("beam", (), "needs a model with nodal frames"),
    ("solid", ('integrator.kind="energy"',), "Newmark-family"),
])
def test_corotate_on_where_it_cannot_act_is_a_scene_error(model, extra, says):
    """``integrator.corotate = "on"`` is refused, naming the key, where no frames would turn the factors."""
    from flexdyn.analysis.simulate import run
    from flexdyn.errors import SceneError

    scene = flexdyn.load_scene(EX1, ['integrator.corotate="on"', "time.end=0.02", "output.plot=false", *extra])
    with pytest.raises(SceneError, match=says) as caught:
        run(scene, model=model, progress=False)
    assert "integrator.corotate" in str(caught.value)
