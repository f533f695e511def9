"""The solid in a system (SolidModel.frame_rows, on the free solid's rows): one solid on a fixed joint against
the single-body run, and a pitched solid blade on a hub's revolute joint, its tangent against differences."""

import numpy as np
from test_system import EX1, TRAPEZOIDAL, point

from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.protocol import FRAME_TERMS
from flexdyn.models.rigid import RigidPart
from flexdyn.models.solid import SolidModel
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Revolute, Spring
from flexdyn.scene.scene import load_scene
from flexdyn.solvers.integrator import integrate

COARSE = ["solid.elements=6"]


def tips(model, end, step):
    q0, v0 = model.initial_state()
    return np.array([model.probe(s.q)[0].copy()
                     for s in integrate(model, TRAPEZOIDAL, q0, v0, 0.0, end, step, reuse_tangent=False)])


def test_solid_on_a_fixed_joint_is_the_single_body_run():
    """Example 1's solid (6 Hex elements, 336 unknowns), 0-0.5 s, Newton's method proper on both: the tip
    history equal to the bit (measured 0 m; bound 1e-15 m)."""
    scene = load_scene(EX1, COARSE)
    motion = build_motion(scene)
    single = SolidModel.from_scene(scene, motion)
    body = SolidModel.from_scene(scene, motions.NoMotion(), FRAME_TERMS)
    system = SystemModel([("blade", body, Fixed(np.eye(3)), -1, point([0, 0, 0]))], motion)
    a, b = tips(single, 0.5, 0.01), tips(system, 0.5, 0.01)
    assert np.abs(a).max() > 1e-4
    assert np.abs(a - b).max() < 1e-15


def test_solid_blade_on_a_hub_tangent_against_differences():
    """A rigid hub on a spring revolute joint, the solid blade fixed to it at 0.5 m pitched by 0.3 rad, under
    gravity along -z: the tangent's q, v, a parts against differences of the residual (Richardson, step
    1e-4, for q; exact unit central differences for v and a), each column to its largest entry above
    the differences' round-off (1e-14 of the residual's largest row over the step).  Measured: the joint's
    v and a columns to 3e-10 and 2e-11 of their largest entries; the blade's columns at the round-off."""
    scene = load_scene(EX1, COARSE)
    body = SolidModel.from_scene(scene, motions.NoMotion(), FRAME_TERMS)
    turn = motions.axis_rotation([1, 0, 0], 0.3)
    members = [("hub", RigidPart(20.0, np.diag([5.0, 5.0, 10.0])), Revolute([0, 0, 1], np.eye(3), "spin",
                                                                             torque=Spring(1e3, 10.0, 0.0)),
                -1, point([0, 0, 0])),
               ("blade", body, Fixed(turn), 0, point([0.5, 0.0, 0.0]))]
    system = SystemModel(members, motions.SpinUp(1.0, 4.0), gravity=[0.0, 0.0, -9.81])
    n = system.ndof
    rng = np.random.default_rng(4)
    q, v, a = rng.normal(size=(3, n)) * 1e-4
    t = 1.0
    for c, h, bound in (((1, 0, 0), 1e-4, 1e-7), ((0, 1, 0), 1.0, 1e-8), ((0, 0, 1), 1.0, 1e-8)):
        r, J = system.evaluate(t, q, v, a, *c)
        J = J.toarray() if hasattr(J, "toarray") else J
        noise = 1e-14 * np.abs(r).max() / h
        columns = [0, 1, 2, n // 2, n - 1]  # the joint's, and a few of the blade's
        for i in columns:
            e = np.zeros(n)
            e[i] = h

            def f(s):
                return system.residual(t, q + s * c[0] * e, v + s * c[1] * e, a + s * c[2] * e)

            d = (8 * (f(0.5) - f(-0.5)) - (f(1) - f(-1))) / (6 * h) if c[0] else (f(1) - f(-1)) / (2 * h)
            assert np.abs(J[:, i] - d).max() <= bound * np.abs(d).max() + noise
