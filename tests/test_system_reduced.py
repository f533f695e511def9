"""The reduced 3D body in a system (ReducedModel.frame_rows): the wrench on its frame against the free solid's
rigid rows on the expanded field, one blade on a fixed joint against the single-body run, and the tangent of
a three-blade rotor against differences of its residual."""

import numpy as np
import pytest
from test_system import EX1, differenced_tangent, point, run

from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.motion import FrameState
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.protocol import FRAME_TERMS
from flexdyn.models.reduced import ReducedModel
from flexdyn.models.rigid import RigidPart
from flexdyn.models.solid import SolidModel
from flexdyn.models.solid.free import FreeSolidModel
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Revolute
from flexdyn.models.torque import TorqueLaw
from flexdyn.scene.scene import load_scene


@pytest.fixture(scope="module")
def blades():
    """Example 1's reduced blade (18 coordinates) on its spin-up, and the same basis as a system's body
    (every frame term)."""
    scene = load_scene(EX1)
    motion = build_motion(scene)
    single = ReducedModel.from_scene(scene, motion)
    body = ReducedModel(SolidModel.from_scene(scene, motions.NoMotion(), FRAME_TERMS), single.Phi)
    return scene, motion, single, body


def test_wrench_is_the_free_solids_rigid_rows(blades):
    """At a random state and frame state, (F, M) of the reduced body equal the translation and rotation rows
    of the free solid (flexdyn.models.solid.free, its own derivation on nodal fields) on the expanded field
    ``Phi q`` with the attitude at rest (measured 1e-15 relative)."""
    _, _, _, body = blades
    rng = np.random.default_rng(3)
    q, v, a = rng.normal(size=(3, body.ndof)) * 1e-2
    w, wd, e = rng.normal(size=(3, 3))
    W = body.frame_rows(FrameState(0.0, w, wd, np.eye(3), e), q, v, a, 0.0, 0.0, 0.0, tangent=False).wrench
    free = FreeSolidModel(body.solid)
    Phi = body.Phi
    r = free.evaluate(0.0, np.concatenate([Phi @ q, np.zeros(6)]), np.concatenate([Phi @ v, np.zeros(3), w]),
                      np.concatenate([Phi @ a, e, wd]), 0.0, 0.0, 0.0, tangent=False)[0]
    assert np.abs(W - r[-6:]).max() <= 1e-12 * np.abs(r[-6:]).max()


@pytest.mark.slow
def test_reduced_blade_on_a_fixed_joint_is_the_single_body_run(blades):
    """Example 1, 0-2 s: the tip history equal to round-off (measured 0 m; bound 1e-12 m)."""
    _, motion, single, body = blades
    system = SystemModel([("blade", body, Fixed(np.eye(3)), -1, point([0, 0, 0]))], motion)
    a = np.array(run(single, 2.0, 0.01, lambda t, q, v: single.probe(q)[0]))
    b = np.array(run(system, 2.0, 0.01, lambda t, q, v: system.probe(q)[0]))
    assert np.abs(a).max() > 1e-4
    assert np.abs(a - b).max() < 1e-12


def test_rotor_tangent_against_differences(blades):
    """A rigid hub on a PD-driven revolute joint about z with three reduced blades at 120 degrees, pitched by
    0.2 rad about their span, under gravity: the tangent's v and a parts against central differences of
    unit step (exact: the residual is quadratic in v and a), the q part against Richardson differences
    (step 1e-4), each column to its largest entry above the differences' round-off (1e-14 of the
    residual's largest row over the step).  Measured: 6.7e-9 (q); v and a at the round-off."""
    _, _, _, body = blades
    law = TorqueLaw("pd", reference=motions.SpinUp(6.0, 15.0), kp=1e4, kd=3e3)
    members = [("hub", RigidPart(20.0, np.diag([5.0, 5.0, 10.0])), Revolute([0, 0, 1], np.eye(3), "spin", torque=law),
                -1, point([0, 0, 0]))]
    for k in range(3):
        phi = 2 * np.pi * k / 3
        turn = motions.axis_rotation([0, 0, 1], phi) @ motions.axis_rotation([1, 0, 0], 0.2)
        members.append((f"blade{k}", body, Fixed(turn), 0, point([0.5 * np.cos(phi), 0.5 * np.sin(phi), 0.0])))
    system = SystemModel(members, motions.NoMotion(), gravity=[0.0, 0.0, -9.81])
    n = system.ndof
    q, v, a = np.random.default_rng(2).normal(size=(3, n)) * 0.01
    t = 2.0
    for c, h, bound in (((1, 0, 0), 1e-4, 1e-7), ((0, 1, 0), 1.0, 1e-8), ((0, 0, 1), 1.0, 1e-8)):
        r, J = system.evaluate(t, q, v, a, *c)
        noise = 1e-14 * np.abs(r).max() / h
        D = differenced_tangent(system, t, q, v, a, c, h)
        assert np.all(np.abs(J - D).max(axis=0) <= bound * np.abs(D).max(axis=0) + noise)
