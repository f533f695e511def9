"""Joints on a solid or reduced parent (SolidModel.attachment, ReducedModel.attachment, the rotation-vector turn
of flexdyn.models.system.joints): the rows against a rigid displacement field, the turn's angular velocity
against differences of its rotation, the tangent of a tree on a reduced parent against differences of its
residual, and Example 1's solid split at its deformed mid-span against the unsplit solid."""

import numpy as np
import pytest
from test_system import EX1, differenced_tangent, point, run

from flexdyn.errors import SceneError
from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.rotations import rotation
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.protocol import FRAME_TERMS, Attachment
from flexdyn.models.reduced import ReducedModel
from flexdyn.models.rigid import RigidPart
from flexdyn.models.solid import SolidModel
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Revolute, Spring, rotation_vector_relative
from flexdyn.scene.scene import load_scene

COARSE = ["solid.elements=6"]


def solid_body(*overrides):
    return SolidModel.from_scene(load_scene(EX1, [*COARSE, *overrides]), motions.NoMotion(), FRAME_TERMS)


def test_attachment_of_a_rigid_displacement_field():
    """The field ``u = (Q - I)(x - p) + c`` of a rigid turn by ``psi`` (|psi| = 3.7e-3 rad) about ``p`` and a
    shift ``c``: at a material point and on the tip face the attachment moves by that field at its place
    and turns by ``psi`` to second order in ``|psi|`` (measured: 7e-9 rad at the point, 1.5e-6 rad on the
    face, the face's fit taking ``psi x (psi x r) / 2`` into its rotation; the mean displacement to 2e-16 m)."""
    body = solid_body()
    psi, p, c = np.array([1e-3, -2e-3, 3e-3]), np.array([10.0, 0.0, 0.0]), np.array([0.1, 0.2, 0.3])
    Q = rotation(psi)
    q = ((body.X - p) @ (Q - np.eye(3)).T + c).ravel()[body._free]
    for at, bound in (([5.0, 0.01, -0.005], 1e-8), ({"boundary": "tip"}, 2e-6)):
        att = body.attachment(at)
        assert np.abs(att.N @ q - (Q - np.eye(3)) @ (att.x0 - p) - c).max() < 1e-12
        assert np.abs(att.G @ q - psi).max() < bound <= 2 * psi @ psi
    assert np.allclose(body.attachment({"boundary": "tip"}).x0, [10.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("at, words", [([11.0, 0.0, 0.0], "outside the solid's mesh"),
                                       ({"boundary": "side"}, "no boundary 'side'")])
def test_joint_off_the_solid_is_a_scene_error(at, words):
    with pytest.raises(SceneError, match=words) as caught:
        solid_body().attachment(at, source="s.toml", key="joints[1].at")
    assert caught.value.key == "joints[1].at"


def test_rotation_vector_turn_rates_against_differences():
    """``R' R^T = w~`` and ``w'`` of the Cayley turn against central differences (step 1e-5) along a path
    ``q(t)`` of constant ``q''`` with turns of 2.4 rad (measured 1.5e-11 and 3.3e-12), ``Dw q' = w``
    (measured 1e-16), and ``R`` a rotation."""
    rng = np.random.default_rng(0)
    G, N = rng.normal(size=(2, 3, 4))
    att = Attachment(np.zeros(3), N, G, np.zeros((3, 4)))
    q0, v0, a0 = rng.normal(size=(3, 4))

    def at(t):
        return rotation_vector_relative(att, (q0 + t * v0 + 0.5 * t * t * a0)[None], (v0 + t * a0)[None], a0[None])

    h, rel = 1e-5, at(0.0)
    W = (at(h).R[0] - at(-h).R[0]) / (2 * h) @ rel.R[0].T
    assert np.abs(np.array([W[2, 1], W[0, 2], W[1, 0]]) - rel.w[0]).max() < 1e-9
    assert np.abs((at(h).w[0] - at(-h).w[0]) / (2 * h) - rel.wd[0]).max() < 1e-9
    assert np.abs(rel.Dw[0] @ v0 - rel.w[0]).max() < 1e-14
    assert np.abs(rel.R[0] @ rel.R[0].T - np.eye(3)).max() < 1e-15


def test_tree_on_a_reduced_parent_tangent_against_differences():
    """A reduced blade (Example 1, 18 coordinates) on a spinning ground under gravity, a rigid part on a spring
    revolute joint (axis tilted) on its tip face and a second one fixed at a material point: the tangent's
    v and a parts against central differences of unit step (exact: the residual is quadratic in them), the
    q part against Richardson differences (step 1e-4), each column to its largest entry above the
    differences' round-off (1e-14 of the residual's largest row, 9e7 N of elastic force, over the step).
    Measured: 8.1e-7 (q), 1.2e-6 (v: a column of entries near 1e-2, at that round-off), 1.3e-8 (a)."""
    scene = load_scene(EX1, ["reduced.modes=4", "reduced.speed=0.0"])  # the 4-mode basis at rest it was measured on
    blade = ReducedModel.from_scene(scene, motions.NoMotion(), frame_terms=FRAME_TERMS)
    tip = blade.attachment({"boundary": "tip"})
    inside = blade.attachment([6.0, 0.005, 0.005])
    members = [("blade", blade, Fixed(np.eye(3)), -1, point([0.3, 0.0, 0.0])),
               ("mass", RigidPart(2.0, np.diag([0.1, 0.2, 0.3]), [0.1, 0.0, 0.05]),
                Revolute([0.0, 0.6, 0.8], np.eye(3), "hinge", torque=Spring(50.0, 1.0, 0.0)), 0, tip),
               ("tag", RigidPart(0.5, np.diag([0.01, 0.01, 0.01]), [0.0, 0.02, 0.0]),
                Fixed(motions.axis_rotation([1, 0, 0], 0.3)), 0, inside)]
    system = SystemModel(members, motions.SpinUp(2.0, 5.0), gravity=[0.0, -3.0, -9.81])
    n = system.ndof
    q, v, a = np.random.default_rng(5).normal(size=(3, n)) * 1e-4
    t = 1.5
    for c, h, bound in (((1, 0, 0), 1e-4, 2e-6), ((0, 1, 0), 1.0, 3e-6), ((0, 0, 1), 1.0, 5e-8)):
        r, J = system.evaluate(t, q, v, a, *c)
        J = J.toarray() if hasattr(J, "toarray") else J
        D = differenced_tangent(system, t, q, v, a, c, h)
        noise = 1e-14 * np.abs(r).max() / h
        scale = np.maximum(np.abs(D).max(axis=0), noise)
        assert (np.abs(J - D).max(axis=0) / scale).max() < bound


def split_solid_gap(attach_deformed=True, end=2.0, step=0.01):
    """Example 1's solid (6 elements, spin-up in 15 s), 0-``end``: the largest gap between the tip (hub frame)
    of the 10 m solid and of the same solid split in two 5 m bodies (3 elements each), the second fixed at
    the first one's tip face (deformed, or its undeformed centroid); the unsplit tip's largest value and its
    discretization error (6 against 12 elements), each (3,)."""
    scene = load_scene(EX1, COARSE)
    motion = build_motion(scene)

    def unsplit(elements):
        solid = SolidModel.from_scene(scene.replace(f"solid.elements={elements}"), motion)
        return np.array(run(solid, end, step, lambda t, q, v: solid.probe(q)[0].copy()))

    half = ["body.length=5.0", "probes.tip.s=5.0", "solid.elements=3"]
    first, second = solid_body(*half), solid_body(*half)
    tip = first.attachment({"boundary": "tip"}) if attach_deformed else point([5.0, 0.0, 0.0])
    system = SystemModel([("inner", first, Fixed(np.eye(3)), -1, point([0, 0, 0])),
                          ("outer", second, Fixed(np.eye(3)), 0, tip)], motion)
    outer = system.members[1].body_slice

    def split_tip(t, q, v):
        pose = system.poses(t, q, v, np.zeros_like(q))  # the outer body's frame in the inner's (the hub's)
        inner_pose, outer_pose = pose[0], pose[1]
        R = inner_pose.A[0] @ outer_pose.A[0].T
        offset = inner_pose.A[0] @ (outer_pose.r[0] - inner_pose.r[0])
        return offset + R @ (np.array([5.0, 0.0, 0.0]) + second.probe(q[outer])[0]) - np.array([10.0, 0.0, 0.0])

    coarse, fine = unsplit(6), unsplit(12)
    split = np.array(run(system, end, step, split_tip))
    return np.abs(split - coarse).max(axis=0), np.abs(coarse).max(axis=0), np.abs(fine - coarse).max(axis=0)


@pytest.mark.slow
def test_solid_split_at_its_deformed_tip_is_the_unsplit_solid():
    """Example 1's solid, 0-2 s (tip v up to 0.100 m): split at mid-span, the second half fixed at the first one's
    deformed tip face, the tip's lateral deflection is the unsplit solid's to 2.7e-4 m, a fifth of the unsplit
    solid's own discretization error (1.5e-3 m, 6 against 12 elements); the axial u to 3.0e-6 m (error 1.5e-5 m).
    On the tip face's undeformed centroid instead the gap is 9.3e-2 m: the attachment carries the deflection."""
    gap, delta, error = split_solid_gap()
    assert delta[1] > 0.09
    assert gap[1] < 0.25 * error[1] and gap[0] < 0.25 * error[0]
    rigid_gap = split_solid_gap(attach_deformed=False)[0]
    assert rigid_gap[1] > 0.8 * delta[1]
