"""Systems of bodies on joints (flexdyn.models.system), each against a number the system code did not produce.

- one planar beam on a fixed joint to the moving ground is today's single-body run to round-off;
- a rigid hub on a torque-driven revolute joint with Example 1's beam fixed to it is today's hub
  model (examples/hub_torque_spinup.toml) to round-off;
- a hub free to turn with N clamped arms: the collective frequencies are the roots of the closed
  form of the issue, the other N - 1 the clamped arm's;
- a free-floating chain of rigid bodies keeps its linear and angular momentum;
- Example 1's beam split in two 5 m bodies, the second fixed at the first one's deformed tip, is
  the unsplit beam to the discretization's tolerance;
- the tangent against differences of the residual on a tree with every joint kind.
"""

import numpy as np
import pytest
from scipy.optimize import brentq
from test_examples import ROOT

from flexdyn.analysis.modes import linearize
from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.kinematics.translation import ConstantAcceleration
from flexdyn.models.beam import BeamModel
from flexdyn.models.hub import HubBeamModel
from flexdyn.models.protocol import FRAME_TERMS, Attachment
from flexdyn.models.rigid import RigidPart
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Free, Revolute, Spring
from flexdyn.scene.scene import load_scene
from flexdyn.solvers.eigen import eigen, spectrum
from flexdyn.solvers.integrator import Scheme, integrate

EX1 = ROOT / "examples" / "weng1992_ex1.toml"
HUB = ROOT / "examples" / "hub_torque_spinup.toml"
TRAPEZOIDAL = Scheme.newmark(0.25, 0.5)
END = 6.0


def point(x):
    """An attachment on the ground or a rigid parent."""
    return Attachment(np.asarray(x, dtype=float), np.zeros((3, 0)), np.zeros((3, 0)), np.zeros((3, 0)))


def body_beam(scene, *overrides):
    """A scene's beam as a system body: every frame term, its frame at rest until the system moves it."""
    return BeamModel.from_scene(scene.replace(*overrides), motions.NoMotion(), frame_terms=FRAME_TERMS)


def run(model, end, step, record=None):
    """``record(t, q, v)`` (default: the tuple itself) after the initial state and each step of a
    trapezoidal run (the integrator's defaults: Newton to 1e-10)."""
    record = record or (lambda t, q, v: (t, q.copy(), v.copy()))
    q0, v0 = model.initial_state()
    out = [record(0.0, q0, v0)]
    for s in integrate(model, TRAPEZOIDAL, q0, v0, 0.0, end, step):
        out.append(record(s.t, s.q, s.v))
    return out


def test_one_beam_on_a_fixed_joint_is_the_single_body_run():
    """Example 1 (spin-up of Eq. 68), 0-3 s: the tip history equal to round-off (measured 0 m: the
    same arithmetic; bound 1e-12 m)."""
    scene = load_scene(EX1)
    motion = build_motion(scene)
    single = BeamModel.from_scene(scene, motion)
    system = SystemModel([("beam", body_beam(scene), Fixed(np.eye(3)), -1, point([0, 0, 0]))], motion)
    a, b = run(single, 3.0, 0.01), run(system, 3.0, 0.01)
    tips_a = np.array([single.probe(q)[0] for _, q, _ in a])
    tips_b = np.array([system.probe(q)[0] for _, q, _ in b])
    assert system.probe_names == ["beam.tip"]
    assert np.abs(tips_a).max() > 1e-3
    assert np.abs(tips_a - tips_b).max() < 1e-12


def test_revolute_joint_with_a_torque_law_is_the_hub_model():
    """examples/hub_torque_spinup.toml 0-6 s: a rigid hub (J_zz = 10 kg m^2) on a revolute joint driven by
    the hub's PD law, the beam fixed to it.  Tip and hub angle equal to round-off: measured 8.1e-13 m on a
    tip deflection of 0.547 m and 1.7e-14 rad on 3.08 rad (over 0-20 s through flexdyn.run,
    benchmarks/bench_system.py: 3.1e-12 m)."""
    scene = load_scene(HUB)
    hub = HubBeamModel.from_scene(scene, build_motion(scene))
    joint = Revolute([0, 0, 1], np.eye(3), "spin", torque=hub.torque)
    system = SystemModel([("hub", RigidPart(1.0, np.diag([5.0, 5.0, 10.0])), joint, -1, point([0, 0, 0])),
                          ("beam", body_beam(scene), Fixed(np.eye(3)), 0, point([0, 0, 0]))], motions.NoMotion())
    a, b = run(hub, END, 0.01), run(system, END, 0.01)
    tips_a = np.array([hub.probe(q)[0] for _, q, _ in a])
    tips_b = np.array([system.probe(q)[0] for _, q, _ in b])
    angle_a = np.array([q[-1] for _, q, _ in a])
    angle_b = np.array([q[0] for _, q, _ in b])
    assert angle_a[-1] > 1.0 and np.abs(tips_a).max() > 0.1
    assert np.abs(tips_a - tips_b).max() < 5e-12
    assert np.abs(angle_a - angle_b).max() < 1e-13


def collective(l, rb, g):
    """The issue's frequency equation of the collective in-plane modes (hub free to turn, N clamped arms)."""
    s, c, sh, ch = np.sin(l), np.cos(l), np.sinh(l), np.cosh(l)
    return (s * ch - c * sh) + 2 * rb * l * s * sh + rb ** 2 * l ** 2 * (s * ch + c * sh) + g * l ** 3 * (1 + c * ch)


@pytest.mark.parametrize("arms", [2, 3])
def test_hub_with_clamped_arms_collective_and_clamped_frequencies(arms):
    """A hub free to turn (revolute, no drive) of inertia I_hub = g N m L^3, radius r = L/2, with N
    clamped Euler-Bernoulli arms (shear and rotary inertia dropped), not spinning: the lowest
    frequencies are one collective mode per l of the closed form (2.16921, 4.79662, 7.90291 at g = 1,
    rb = 0.5) and N - 1 clamped-arm modes (1.8751, 4.6941, 7.8548); the zero root of the hub's rotation,
    a rigid-body mode, is left out by the spectrum.  Measured largest relative error 4.0e-5 with 16
    elements an arm, 2.5e-6 with 32 (the Hermite elements' h^4); the lowest two 1.3e-7."""
    scene = load_scene(EX1, ["beam.basis='fe'", "beam.elements=16", "terms.drop=['shear','rotary_inertia']"])
    L, rhoA = scene.body.length, scene.material.density * scene.body.area
    EI = scene.material.young * scene.body.inertia
    rb, g = 0.5, 1.0
    members = [("hub", RigidPart(1.0, np.diag([1.0, 1.0, g * arms * rhoA * L ** 3])),
                Revolute([0, 0, 1], np.eye(3), "spin"), -1, point([0, 0, 0]))]
    for k in range(arms):
        phi = 2 * np.pi * k / arms
        members.append((f"arm{k}", body_beam(scene), Fixed(motions.axis_rotation([0, 0, 1], phi)), 0,
                        point([rb * L * np.cos(phi), rb * L * np.sin(phi), 0.0])))
    system = SystemModel(members, motions.NoMotion())
    q0, _ = system.initial_state()
    lam, _ = eigen(*linearize(system, q0), count=12)
    freqs, _, _ = spectrum(lam, 12)
    scale = np.sqrt(EI / (rhoA * L ** 4))
    roots = [brentq(collective, a, b, args=(rb, g)) for a, b in ((1.5, 3.0), (4.0, 5.5), (7.0, 8.5))]
    assert roots == pytest.approx([2.16921, 4.79662, 7.90291], abs=1e-5)
    clamped = [1.8751040687, 4.6940911330, 7.8547574382]
    expected = sorted([l * l * scale for l in roots] + [l * l * scale for l in clamped] * (arms - 1))
    found = np.sort(np.abs(freqs[np.isfinite(freqs)]))
    found = found[found > 1e-6 * expected[0]][:len(expected)]  # the hub's free rotation: a zero root, left out
    assert found == pytest.approx(expected, rel=5e-5)


def momentum(system, q, v):
    """Total linear momentum and angular momentum about the inertial origin of a system of rigid parts,
    from each part's frame (its origin r, velocity r', attitude, angular velocity) and Eq. (58)."""
    P, H = np.zeros(3), np.zeros(3)
    for m, pose in zip(system.members, system.poses(0.0, q, v, np.zeros_like(q))):
        body, R, omega = m.body, pose.A[0].T, pose.omega[0]
        c = body.center
        rc, vc = pose.r[0] + R @ c, pose.rd[0] + R @ np.cross(omega, c)
        central = body.inertia - body.mass * ((c @ c) * np.eye(3) - np.outer(c, c))
        P += body.mass * vc
        H += body.mass * np.cross(rc, vc) + R @ central @ omega
    return P, H


def floating_chain():
    """Three rigid parts: a bus on a free joint, a panel on a revolute spring joint, a box on a free joint
    on the panel; off-centre masses, tumbling; no load, no gravity."""
    bus = RigidPart(50.0, np.array([[10.0, 0.5, 0.2], [0.5, 12.0, 0.3], [0.2, 0.3, 8.0]]), center=[0.1, -0.1, 0.05])
    panel = RigidPart(5.0, np.diag([0.5, 2.0, 2.4]), center=[1.0, 0.0, 0.0])
    box = RigidPart(2.0, np.diag([0.1, 0.2, 0.25]), center=[0.0, 0.1, 0.0])
    members = [("bus", bus, Free(np.eye(3), "bus", velocity=[0.1, 0.0, -0.05], angular_velocity=[0.2, 0.5, 1.0]),
                -1, point([0, 0, 0])),
               ("panel", panel, Revolute([0, 1, 0], np.eye(3), "hinge", torque=Spring(40.0, 0.0, 0.0), rate=0.3), 0,
                point([0.5, 0.0, 0.0])),
               ("box", box, Free(motions.axis_rotation([1, 0, 0], 0.2), "box", angular_velocity=[0.0, 0.0, 0.4]), 1,
                point([2.0, 0.0, 0.1]))]
    return SystemModel(members, motions.NoMotion())


@pytest.mark.slow
def test_free_floating_system_keeps_its_momentum():
    """No external load, 0-4 s: the linear momentum and the angular momentum about the origin (computed
    here from each part's frame, Eq. 58) stay constant to the trapezoidal rule's accuracy, and their
    drifts fall by 4 when the step halves (second order).  Measured relative drifts at h = 0.02 and 0.01:
    P 2.5e-4 and 6.3e-5, H 6.4e-4 and 1.6e-4 (ratios 4.0)."""
    drifts = []
    for step in (0.02, 0.01):
        system = floating_chain()
        values = np.array(run(system, 4.0, step, lambda t, q, v: np.concatenate(momentum(system, q, v))))
        drift = np.abs(values - values[0]).max(axis=0)
        drifts.append((drift[:3].max() / np.abs(values[0, :3]).max(), drift[3:].max() / np.abs(values[0, 3:]).max()))
    assert max(drifts[1]) < 2.5e-4
    for coarse, fine in zip(*drifts):
        assert coarse / fine == pytest.approx(4.0, rel=0.15)


def split_gap(spinup_time, end=4.0, step=0.01):
    """Example 1 with the spin-up time given, 0-``end``: the largest gap between the tip's lateral deflection
    (hub frame) of the 10 m beam (8 elements) and of the same beam split in two 5 m bodies (4 elements
    each, the second fixed at the first one's deformed tip); the unsplit beam's largest deflection and
    its discretization error (8 against 16 elements)."""
    scene = load_scene(EX1, ["beam.basis='fe'", f"motion.spinup_time={spinup_time}"])
    motion = build_motion(scene)

    def unsplit(elements):
        beam = BeamModel.from_scene(scene.replace(f"beam.elements={elements}"), motion)
        return np.array(run(beam, end, step, lambda t, q, v: beam.probe(q)[0, :2]))

    half = ["body.length=5.0", "probes.tip.s=5.0", "beam.elements=4"]
    first, second = body_beam(scene, *half), body_beam(scene, *half)
    tip = first.attachment({"boundary": "tip"})
    system = SystemModel([("inner", first, Fixed(np.eye(3)), -1, point([0, 0, 0])),
                          ("outer", second, Fixed(np.eye(3)), 0, tip)], motion)
    inner, outer = system.members[0].body_slice, system.members[1].body_slice

    def split_tip(t, q, v):
        q1, q2 = q[inner], q[outer]
        theta = np.arctan2(tip.G[2] @ q1, 1.0 + tip.S[0] @ q1)
        turn = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
        position = (tip.x0 + tip.N @ q1)[:2] + turn @ (np.array([5.0, 0.0]) + second.probe(q2)[0, :2])
        return position - np.array([10.0, 0.0])

    coarse, fine = unsplit(8), unsplit(16)
    split = np.array(run(system, end, step, split_tip))
    return (np.abs(split - coarse)[:, 1].max(), np.abs(coarse[:, 1]).max(), np.abs(fine - coarse)[:, 1].max())


@pytest.mark.slow
def test_beam_split_at_its_deformed_tip_is_the_unsplit_beam():
    """Example 1 (spin-up), 0-4 s, the beam split at mid-span (the attachment to a deformed point).

    The planar beam's strains are exact for rigid rotations but its curvature ``v_b''`` is linear, so two
    beams joined at a section turned by ``theta`` differ from one beam by ``O(theta^2)`` relative: the
    gap of the tip deflection ``delta`` falls as ``delta^3``.  Measured: gap 7.28e-5 m at delta = 0.343 m
    (spin-up time 15 s), 2.34e-7 m at 0.0513 m (30 s): exponent 3.02; the unsplit beam's discretization
    error 1.1e-7 and 1.2e-8 m.  A joint at the undeformed point, or a section turned by ``v_b'`` instead
    of ``atan2(v_b', 1 + u')``, leaves gaps of order delta (measured 2.4e-4 m for the latter)."""
    (gap1, delta1, _), (gap2, delta2, _) = [split_gap(T) for T in (15.0, 30.0)]
    assert gap1 < 2.5e-4 * delta1
    assert np.log(gap1 / gap2) / np.log(delta1 / delta2) == pytest.approx(3.0, abs=0.1)


def flip_times(t, w):
    """Times (s) at which ``w`` changes sign, by linear interpolation."""
    i = np.flatnonzero(np.sign(w[1:]) != np.sign(w[:-1]))
    return t[i] - w[i] * (t[i + 1] - t[i]) / (w[i + 1] - w[i])


@pytest.mark.slow
def test_rigid_box_flip_on_a_free_joint_is_the_rigid_path():
    """examples/rigid_box_flip.toml's box, free (not pinned), 0-14 s at h = 0.02: its mass, centre and
    inertia dyadic as a rigid part on a free joint to the ground; omega_y (body) changes sign at the same
    times as on the rigid path (RigidBody, Eq. 59): 4.0679 and 12.2036 s on both, omega_y equal to
    9.4e-12 rad/s over the run."""
    from flexdyn.models.rigid import RigidBody

    scene = load_scene(ROOT / "examples" / "rigid_box_flip.toml", ["rigid.pinned=false"])
    rigid = RigidBody.from_scene(scene, build_motion(scene))
    part = RigidPart(rigid.mass, rigid.inertia, rigid.center)
    joint = Free(np.eye(3), "box", angular_velocity=scene.rigid.angular_velocity)
    system = SystemModel([("box", part, joint, -1, point([0, 0, 0]))], motions.NoMotion())
    end, step = 14.0, 0.02
    a = np.array(run(rigid, end, step, lambda t, q, v: (t, v[4])))
    b = np.array(run(system, end, step, lambda t, q, v: (t, system.poses(t, q, v, np.zeros_like(q))[0].omega[0, 1])))
    flips_a, flips_b = flip_times(*a.T), flip_times(*b.T)
    assert len(flips_a) == 2
    assert np.abs(flips_a - flips_b).max() < 1e-9
    assert np.abs(a[:, 1] - b[:, 1]).max() < 1e-10


def differenced_tangent(system, t, q, v, a, c, h):
    """Differences of the residual along each coordinate of the (q, v, a) part ``c`` (a unit triple):
    Richardson's (fourth order, step h) in q, central (step h) in v and a."""
    n = system.ndof
    D = np.zeros((n, n))
    for i in range(n):
        e = np.zeros(n)
        e[i] = h

        def f(s):
            return system.residual(t, q + s * c[0] * e, v + s * c[1] * e, a + s * c[2] * e)

        D[:, i] = (8 * (f(0.5) - f(-0.5)) - (f(1) - f(-1))) / (6 * h) if c[0] else (f(1) - f(-1)) / (2 * h)
    return D


def test_tangent_against_differences_of_the_residual():
    """A tree with every joint kind on a spinning, accelerating, translating ground under gravity: a hub on a
    spring revolute joint, a beam fixed to it turned by 0.4 rad, a second beam on a revolute joint at the
    first one's tip, a rigid part on a free joint at a point of the second beam.  The tangent's v and a
    parts against central differences of unit step (exact: the residual is quadratic in v and a; measured
    4e-9 of each column's largest entry), the q part against Richardson differences of step 1e-4 (measured
    1e-5, the differences' round-off on rows of 5e7 N)."""
    scene = load_scene(EX1, ["beam.basis='fe'", "beam.elements=3", "body.length=5.0", "probes.tip.s=5.0"])
    first, second = body_beam(scene), body_beam(scene)
    ground = motions.SpinUp(2.0, 5.0).with_base(ConstantAcceleration([0.3, -0.2, 0.1]))
    hub = RigidPart(3.0, np.array([[5.0, 0.1, 0.2], [0.1, 4.0, 0.3], [0.2, 0.3, 10.0]]), center=[0.1, 0.2, -0.05])
    box = RigidPart(2.0, np.diag([1.0, 2.0, 3.0]), center=[0.3, 0, 0.1])
    members = [("hub", hub, Revolute([0, 0, 1], np.eye(3), "spin", torque=Spring(100.0, 5.0, 0.1)), -1,
                point([0.5, 0.2, 0])),
               ("arm1", first, Fixed(motions.axis_rotation([0, 0, 1], 0.4)), 0, point([0.3, 0, 0])),
               ("arm2", second, Revolute([0, 0, 1], np.eye(3), "elbow", torque=Spring(1e3, 1.0, 0.0)), 1,
                first.attachment({"boundary": "tip"})),
               ("box", box, Free(motions.axis_rotation([1, 1, 0] / np.sqrt(2), 0.3), "box"), 2,
                second.attachment([2.5, 0, 0]))]
    system = SystemModel(members, ground, gravity=[0, -9.81, -1.0])
    n = system.ndof
    q, v, a = np.random.default_rng(1).normal(size=(3, n)) * 0.1
    t = 1.3
    for c, h, bound in (((1, 0, 0), 1e-4, 5e-5), ((0, 1, 0), 1.0, 2e-8), ((0, 0, 1), 1.0, 2e-8)):
        J = system.evaluate(t, q, v, a, *c)[1]
        D = differenced_tangent(system, t, q, v, a, c, h)
        assert np.all(np.abs(J - D).max(axis=0) <= bound * np.abs(D).max(axis=0) + 1e-12)


def test_rotor_with_a_prescribed_hub_each_blade_is_the_single_blade_run():
    """Three of Example 1's beams clamped to a rigid hub at r = 0.5 m, 120 degrees apart, the hub on a revolute
    joint whose angle follows Eq. (68)'s spin-up: the blades do not interact, and each equals the single
    beam whose root sits 0.5 m from the axis (body.root_radius, ERRATA: root off the axis) under the same
    spin-up, 0-3 s (measured 3.8e-13 m on a deflection of 0.232 m: the order of the arithmetic)."""
    scene = load_scene(EX1)
    motion = build_motion(scene)
    single = BeamModel.from_scene(scene.replace("body.root_radius=0.5"), motion)
    members = [("hub", RigidPart(50.0, np.diag([10.0, 10.0, 20.0])),
                Revolute([0, 0, 1], np.eye(3), "spin", law=motions.SpinUp(6.0, 15.0)), -1, point([0, 0, 0]))]
    for k in range(3):
        phi = 2 * np.pi * k / 3
        members.append((f"blade{k}", body_beam(scene), Fixed(motions.axis_rotation([0, 0, 1], phi)), 0,
                        point([0.5 * np.cos(phi), 0.5 * np.sin(phi), 0.0])))
    system = SystemModel(members, motions.NoMotion())
    a = np.array(run(single, 3.0, 0.01, lambda t, q, v: single.probe(q)[0]))
    b = np.array(run(system, 3.0, 0.01, lambda t, q, v: system.probe(q)))
    assert np.abs(a).max() > 1e-3
    for k in range(3):
        assert np.abs(b[:, k] - a).max() < 1e-12
