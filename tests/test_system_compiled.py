"""The compiled system (flexdyn.models.system.kernels): the kernel against the readable assembly
(SystemModel.evaluate_reference with the bodies' frame_rows), the compiled loop against the Python loop on the rotor,
and the reasons a system steps on the Python loop."""

import numpy as np
import pytest
from test_system import EX1, body_beam, point

from flexdyn.analysis.simulate import run
from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.protocol import FRAME_TERMS
from flexdyn.models.reduced import ReducedModel
from flexdyn.models.rigid import RigidPart
from flexdyn.models.solid import SolidModel
from flexdyn.models.system import SystemModel, kernels
from flexdyn.models.system.joints import Fixed, Free, Revolute, Spring
from flexdyn.models.torque import TorqueLaw
from flexdyn.scene.scene import load_scene

ROTOR = EX1.parent / "rotor3.toml"

pytestmark = pytest.mark.skipif(not kernels.available, reason="numba is not installed")


def make_tree():
    """Every compiled piece in one tree, on a ground spinning at 0.7 rad/s about z under in-plane gravity: a
    rigid hub (centre off its origin) on a spring joint at (0.1, 0, 0); on it a rigid arm on a PD-driven
    revolute joint, carrying Example 1's reduced blade (18 coordinates) turned by 30 degrees about z and
    pitched by 0.2 rad; and Example 1's beam on a prescribed spin-up joint, turned by 180 degrees."""
    scene = load_scene(EX1, **{"reduced.modes": 4, "reduced.speed": 0.0})  # the 18-coordinate basis at rest
    single = ReducedModel.from_scene(scene, build_motion(scene))
    blade = ReducedModel(SolidModel.from_scene(scene, motions.NoMotion(), FRAME_TERMS), single.Phi)
    law = TorqueLaw("pd", reference=motions.SpinUp(2.0, 5.0), kp=1e4, kd=3e3, feedforward=50.0)
    pitch = motions.axis_rotation([0, 0, 1], np.pi / 6) @ motions.axis_rotation([1, 0, 0], 0.2)
    members = [
        ("hub", RigidPart(20.0, np.diag([5.0, 6.0, 10.0]), center=[0.01, 0.02, 0.0]),
         Revolute([0, 0, 1], np.eye(3), "spin", torque=Spring(3e3, 40.0, 0.1)), -1, point([0.1, 0.0, 0.0])),
        ("arm", RigidPart(3.0, np.diag([0.1, 0.2, 0.3]), center=[0.1, 0.0, 0.0]),
         Revolute([0, 0, 1], np.eye(3), "elbow", torque=law), 0, point([0.3, 0.2, 0.0])),
        ("blade", blade, Fixed(pitch), 1, point([0.2, 0.0, 0.0])),
        ("beam", body_beam(scene), Revolute([0, 0, 1], motions.axis_rotation([0, 0, 1], np.pi), "drive",
                                            law=motions.SpinUp(1.0, 4.0)), 0, point([-0.5, 0.0, 0.0])),
    ]
    return SystemModel(members, motions.ConstantSpin(0.7), gravity=[0.3, -9.81, 0.0])


def make_table_tree():
    """The other drives: a rigid hub on a revolute joint with a table torque law, a rigid arm on one with a
    constant torque, Example 1's beam fixed to the arm's end; the ground at rest."""
    table = TorqueLaw("table", times=[0.0, 1.0, 3.0], torques=[0.0, 50.0, -20.0])
    members = [
        ("hub", RigidPart(20.0, np.diag([5.0, 6.0, 10.0])), Revolute([0, 0, 1], np.eye(3), "spin", torque=table), -1,
         point([0.0, 0.0, 0.0])),
        ("arm", RigidPart(3.0, np.diag([0.1, 0.2, 0.3]), center=[0.1, 0.0, 0.0]),
         Revolute([0, 0, 1], np.eye(3), "elbow", torque=TorqueLaw("constant", value=-4.0)), 0, point([0.3, 0.0, 0.0])),
        ("beam", body_beam(load_scene(EX1)), Fixed(np.eye(3)), 1, point([0.2, 0.0, 0.0])),
    ]
    return SystemModel(members, motions.NoMotion())


@pytest.fixture(scope="module", params=["every piece", "the other drives"])
def tree(request):
    return make_tree() if request.param == "every piece" else make_table_tree()


def test_kernel_is_the_readable_assembly(tree):
    """At random states, the compiled residual and combined tangent equal SystemModel.evaluate_reference's, each
    column to its largest entry (measured 3e-16 on the residual, 2e-15 on the tangent's columns; bound 1e-12:
    the same composition and differences, the bodies' derivatives exact in both)."""
    kernel, data, header = tree.compiled_kernel()
    n = tree.ndof
    rng = np.random.default_rng(5)
    r, J = np.empty(n), np.empty((n, n))
    for c in ((2.5e-5, 5e-3, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)):
        q, v, a = rng.normal(size=(3, n)) * [[1e-2], [1e-1], [1.0]]
        t = float(rng.uniform(0.0, 6.0))
        expected, tangent = tree.evaluate_reference(t, q, v, a, *c)
        kernel(t, q, v, a, *c, data, header, r, J)
        assert np.abs(r - expected).max() <= 1e-12 * np.abs(expected).max()
        scale = np.maximum(np.abs(tangent).max(axis=0)[None, :], np.abs(tangent).max(axis=1)[:, None])
        assert np.all(np.abs(J - tangent) <= 1e-11 * scale)
        kernel(t, q, v, a, 0.0, 0.0, 0.0, data, header, r, J)  # the residual alone
        assert np.abs(r - expected).max() <= 1e-12 * np.abs(expected).max()


def test_python_loop_reasons():
    """A free joint, a solid body and a ground motion without a compiled form each keep a system on the
    Python loop, and say so."""
    rigid = RigidPart(1.0, np.eye(3))
    free = SystemModel([("bus", rigid, Free(np.eye(3), "float"), -1, point([0, 0, 0]))], motions.NoMotion())
    assert free.compiled_kernel() == "body 'bus': a free joint has no compiled form (its attitude is rebased " \
                                     "after each step)"
    solid = SolidModel.from_scene(load_scene(EX1), motions.NoMotion(), FRAME_TERMS)
    system = SystemModel([("panel", solid, Fixed(np.eye(3)), -1, point([0, 0, 0]))], motions.NoMotion())
    assert system.compiled_kernel() == "body 'panel': a solid body has no compiled form (its tangent is sparse)"
    table = motions.TabulatedSpin([0.0, 1.0], [0.0, 1.0])
    system = SystemModel([("hub", rigid, Fixed(np.eye(3)), -1, point([0, 0, 0]))], table)
    assert system.compiled_kernel() == "the ground's motion TabulatedSpin has no compiled form"


@pytest.mark.slow
def test_rotor_compiled_loop_is_the_python_loop():
    """examples/rotor3.toml, 0-0.5 s: the compiled loop's history (each blade's tip) equals the Python loop's
    to the Newton stop tolerance (integrator.tolerance 1e-10 m; measured 1.3e-18 m on tips of 2.4e-3 m),
    with the same Newton iterations (100); summary.json's loop says which loop ran."""
    scene = load_scene(ROTOR, ["time.end=0.5"])
    compiled, python = run(scene, model="system", progress=False), run(scene, model="system", progress=False,
                                                                        compiled=False)
    assert compiled.summary["loop"] == "compiled"
    assert python.summary["loop"] == "python: asked for (compiled=False)"
    assert compiled.summary["newton_iterations"] == python.summary["newton_iterations"]
    for name in ("blade1.tip", "blade2.tip", "blade3.tip"):
        assert np.abs(python.probes[name]).max() > 1e-6
        assert np.abs(compiled.probes[name] - python.probes[name]).max() <= scene.integrator.tolerance
