"""The geometrically exact 3D beam as a body of a system (Beam3DModel.frame_rows, .attachment, and the system's
accept moving its sections), each against a number the system code did not produce:

- the wrench on its frame at rest against the closed form of a uniform rod in a spinning, accelerating frame;
- the tangent of a tree with two 3D beams (the second on a revolute joint at the first one's deformed tip)
  against differences of the residual;
- Example 1 as one body on a fixed joint is the single-body run to round-off;
- a torque-driven hub with a 3D beam blade against the hub model of the planar beam (issue 21's hub scene);
- Example 1 split in two 5 m bodies at the first one's deformed tip against the unsplit beam;
- a rotor with a prescribed hub and three coned blades under gravity: each blade is the single-blade run.
"""

import numpy as np
import pytest
from test_system import EX1, HUB, differenced_tangent, point, run

from flexdyn.cli import main
from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.motion import FrameState
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.kinematics.translation import ConstantAcceleration
from flexdyn.models.beam3d import Beam3DModel
from flexdyn.models.hub import HubBeamModel
from flexdyn.models.protocol import FRAME_TERMS
from flexdyn.models.rigid import RigidPart
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Revolute, Spring
from flexdyn.scene.scene import load_scene


def body_beam3d(scene, *overrides):
    """A scene's 3D beam as a system body: every frame term, its frame at rest until the system moves it."""
    return Beam3DModel.from_scene(scene.replace(*overrides), motions.NoMotion(), frame_terms=FRAME_TERMS)


def test_wrench_at_rest_is_the_rods_closed_form():
    """Example 1's rod (rho A = 1.2 kg/m, L = 10 m, no rotary inertia), undeformed and at rest in a frame spinning
    at w about z with rate w' and origin acceleration a0: F = m a0 + m L/2 (w' e_y - w^2 e_x), M = m L/2 e_x x a0
    + w' rho A L^3/3 e_z (measured 1.1e-16 relative: the quadrature is exact on these polynomials)."""
    body = body_beam3d(load_scene(EX1), "terms.drop=['rotary_inertia']")
    w, wd, a0 = 1.7, -0.6, np.array([0.3, -0.4, 2.0])
    z = np.zeros(body.ndof)
    W = body.frame_rows(FrameState(0.0, np.array([0, 0, w]), np.array([0, 0, wd]), np.eye(3), a0), z, z, z,
                        0.0, 0.0, 0.0, tangent=False).wrench
    m, L = 1.2 * 10.0, 10.0
    F = m * a0 + m * L / 2 * np.array([-w * w, wd, 0.0])
    M = m * L / 2 * np.cross([1.0, 0, 0], a0) + np.array([0, 0, wd * 1.2 * L ** 3 / 3])
    expected = np.concatenate([F, M])
    assert np.abs(W - expected).max() < 1e-15 * np.abs(expected).max()


def test_frame_rows_mass_partials_are_one_symmetric_mass_matrix():
    """system.csv reads a body's mass matrix on the speeds (r_0', omega, q') from its frame rows at (cq, cv, ca) =
    (0, 0, 1): the rows' partials by (omega', a0) must be the transposes of the wrench's by q'', and dr/dq''
    symmetric, at an accepted state (theta = 0, a random deformation and a random frame state).  Measured largest
    gaps relative to max |dr/dq''|: 1.0e-15 and 6.5e-17."""
    body = body_beam3d(load_scene(EX1, ["beam3d.elements=2"]))
    rng = np.random.default_rng(5)
    q, v = rng.normal(size=(2, body.ndof)) * 1e-2
    q.reshape(-1, 6)[:, 3:] = 0.0
    w, wd, e = rng.normal(size=(3, 3))
    fr = body.frame_rows(FrameState(0.0, w, wd, np.eye(3), e), q, v, np.zeros(body.ndof), 0.0, 0.0, 1.0)
    scale = np.abs(fr.J).max()
    assert np.abs(fr.r_frame[:, 3:9] - fr.wrench_J[[3, 4, 5, 0, 1, 2]].T).max() < 1e-14 * scale
    assert np.abs(fr.J - fr.J.T).max() < 1e-15 * scale


def test_tangent_of_a_tree_of_3d_beams_against_differences():
    """A hub on a spring revolute joint on a spinning, accelerating, translating ground under gravity; a coarse
    3D beam fixed to it turned by 0.4 rad about z and 0.2 rad about x; a second one on a revolute joint about
    y at the first one's deformed tip (the attachment on the rotation group), tip loads on both.  The
    tangent's v and a parts against central differences of unit step (the residual is quadratic in v and a),
    the q part against Richardson differences of step 1e-4 (measured largest gaps relative to the largest
    entry: q 5.3e-13, v 1.0e-11, a 1.0e-12; the differences' round-off on residuals of 1.3e6)."""
    scene = load_scene(EX1, ["beam3d.elements=1", "beam3d.degree=2", "body.length=5.0", "probes.tip.s=5.0",
                             "loads.tip_force=[1.0, 2.0, -3.0]", "loads.tip_moment=[0.5, -0.2, 0.1]"])
    first, second = body_beam3d(scene), body_beam3d(scene)
    ground = motions.SpinUp(2.0, 5.0).with_base(ConstantAcceleration([0.3, -0.2, 0.1]))
    hub = RigidPart(3.0, np.array([[5.0, 0.1, 0.2], [0.1, 4.0, 0.3], [0.2, 0.3, 10.0]]), center=[0.1, 0.2, -0.05])
    turn = motions.axis_rotation([0, 0, 1], 0.4) @ motions.axis_rotation([1, 0, 0], 0.2)
    members = [("hub", hub, Revolute([0, 0, 1], np.eye(3), "spin", torque=Spring(100.0, 5.0, 0.1)), -1,
                point([0.5, 0.2, 0])),
               ("arm1", first, Fixed(turn), 0, point([0.3, 0, 0])),
               ("arm2", second, Revolute([0, 1, 0], np.eye(3), "elbow", torque=Spring(1e3, 1.0, 0.0)), 1,
                first.attachment({"boundary": "tip"}))]
    system = SystemModel(members, ground, gravity=[0, -9.81, -1.0])
    assert len(system.members[2].attach_index) == 6
    q, v, a = np.random.default_rng(2).normal(size=(3, system.ndof)) * 0.05
    t = 1.3
    for c, h, bound in (((1, 0, 0), 1e-4, 2e-12), ((0, 1, 0), 1.0, 5e-11), ((0, 0, 1), 1.0, 5e-12)):
        J = system.evaluate(t, q, v, a, *c)[1]
        D = differenced_tangent(system, t, q, v, a, c, h)
        assert np.abs(J - D).max() <= bound * np.abs(D).max()


def test_one_beam3d_on_a_fixed_joint_is_the_single_body_run():
    """Example 1 (spin-up of Eq. 68), 0-1 s: the tip history equal to round-off (measured 0 m: the same
    arithmetic, the system's accept moving the sections as the single body's; bound 1e-12 m)."""
    scene = load_scene(EX1)
    motion = build_motion(scene)
    single = Beam3DModel.from_scene(scene, motion)
    system = SystemModel([("beam", body_beam3d(scene), Fixed(np.eye(3)), -1, point([0, 0, 0]))], motion)
    a = np.array(run(single, 1.0, 0.01, lambda t, q, v: single.probe(q)[0]))
    b = np.array(run(system, 1.0, 0.01, lambda t, q, v: system.probe(q)[0]))
    assert np.abs(a).max() > 1e-2
    assert np.abs(a - b).max() < 1e-12


@pytest.mark.slow
def test_torque_driven_hub_with_a_3d_blade_is_the_planar_hub_model():
    """examples/hub_torque_spinup.toml 0-4 s: a rigid hub (J_zz = 10 kg m^2) on a revolute joint driven by the hub's
    PD law, a 3D beam fixed to it, against the hub model of the planar beam (flexdyn.models.hub, the hub angle a
    coordinate of its own).  No hub model carries the 3D beam, so the two differ by the planar beam's own
    model error, which falls as the cube of the deflection delta (Example 1 on its prescribed spin-up, 0-4 s:
    3.36e-4 m at delta = 0.343 m, 1.06e-6 m at 0.0513 m (spin-up time 30 s), exponent 3.03; the 3D beam's
    discretization error 1e-11 m, 4 against 8 elements): measured here 3.35e-4 m = 8.1e-3 delta^3 on the tip
    (delta 0.346 m) and 5.5e-7 rad on a hub angle of 0.682 rad."""
    scene = load_scene(HUB)
    hub = HubBeamModel.from_scene(scene, build_motion(scene))
    joint = Revolute([0, 0, 1], np.eye(3), "spin", torque=hub.torque)
    system = SystemModel([("hub", RigidPart(1.0, np.diag([5.0, 5.0, 10.0])), joint, -1, point([0, 0, 0])),
                          ("beam", body_beam3d(scene), Fixed(np.eye(3)), 0, point([0, 0, 0]))], motions.NoMotion())
    a = np.array([np.r_[hub.probe(q)[0], q[-1]] for _, q, _ in run(hub, 4.0, 0.01)])
    b = np.array([np.r_[system.probe(q)[0], q[0]] for _, q, _ in run(system, 4.0, 0.01)])
    delta = np.abs(b[:, 1]).max()
    assert delta > 0.3 and a[-1, 3] > 0.6
    assert np.abs(a[:, :3] - b[:, :3]).max() < 0.01 * delta ** 3
    assert np.abs(a[:, 3] - b[:, 3]).max() < 1e-6 * a[-1, 3]


def coned_rotor_gaps(end=1.0, step=0.01, cone=5.0, gravity=-0.5):
    """Three of Example 1's 3D beams (one element of degree 4) clamped to a rigid hub at r = 0.5 m, 120 degrees
    apart, each coned by ``cone`` degrees out of the plane of rotation, the hub's angle following Eq. (68)'s
    spin-up, gravity along the spin axis: each blade's tip against the single beam on the same spin-up whose
    reference line runs from the root 0.5 m off the axis along the coned direction (body.reference_line),
    with the same gravity.  Returns the single beam's largest tip displacement (u, v, w) and each blade's gap."""
    beta = np.radians(cone)
    scene = load_scene(EX1, ["beam3d.elements=1"])
    line = f"body.reference_line=[[0, 0, 0, 0], [{float(10 * np.cos(beta))!r}, 0, {float(10 * np.sin(beta))!r}, 0]]"
    single_scene = scene.replace(line, "body.root_radius=0.5", f"loads.gravity=[0, 0, {gravity}]")
    single = Beam3DModel.from_scene(single_scene, build_motion(single_scene))
    coning = motions.axis_rotation([0, 1, 0], -beta)
    members = [("hub", RigidPart(50.0, np.diag([10.0, 10.0, 20.0])),
                Revolute([0, 0, 1], np.eye(3), "spin", law=motions.SpinUp(6.0, 15.0)), -1, point([0, 0, 0]))]
    for k in range(3):
        phi = 2 * np.pi * k / 3
        members.append((f"blade{k}", body_beam3d(scene), Fixed(motions.axis_rotation([0, 0, 1], phi) @ coning), 0,
                        point([0.5 * np.cos(phi), 0.5 * np.sin(phi), 0.0])))
    system = SystemModel(members, motions.NoMotion(), gravity=[0, 0, gravity])
    a = np.array(run(single, end, step, lambda t, q, v: single.probe(q)[0]))
    b = np.array(run(system, end, step, lambda t, q, v: system.probe(q) @ coning.T))
    return np.abs(a).max(axis=0), [np.abs(b[:, k] - a).max() for k in range(3)]


@pytest.mark.slow
def test_rotor_of_coned_3d_blades_each_blade_is_the_single_blade_run():
    """The rotor of :func:`coned_rotor_gaps`, 0-1 s: the blades flap (w, under gravity and the coning) and lag
    (v, under the spin-up), do not interact, and each equals the single coned beam to round-off (measured
    5.8e-16 m on tip displacements w 0.211 m, v 0.023 m)."""
    tip, gaps = coned_rotor_gaps()
    assert tip[2] > 0.1 and tip[1] > 1e-2
    assert max(gaps) < 1e-14


def split_gap(end=1.0, step=0.01):
    """Example 1 in 3D beams, 0-``end``: the largest gap of the tip displacement (hub frame) between the 10 m beam
    (4 elements of degree 4) and the same beam split in two 5 m bodies (2 elements each: the same nodes), the
    second fixed at the first one's deformed tip section; and the unsplit beam's largest tip displacement."""
    from flexdyn.models.beam3d.so3 import exp_map

    scene = load_scene(EX1, ["beam3d.elements=4"])
    motion = build_motion(scene)
    whole = Beam3DModel.from_scene(scene, motion)
    half = ["body.length=5.0", "probes.tip.s=5.0", "beam3d.elements=2"]
    first, second = body_beam3d(scene, *half), body_beam3d(scene, *half)
    tip = first.attachment({"boundary": "tip"})
    system = SystemModel([("inner", first, Fixed(np.eye(3)), -1, point([0, 0, 0])),
                          ("outer", second, Fixed(np.eye(3)), 0, tip)], motion)
    inner, outer = system.members[0].body_slice, system.members[1].body_slice

    def split_tip(t, q, v):  # the outer tip through the inner tip's deformed section
        q1, q2 = q[inner], q[outer]
        turn = exp_map(tip.G @ q1) @ tip.reference
        return tip.x0 + tip.N @ q1 + turn @ (np.array([5.0, 0.0, 0.0]) + second.probe(q2)[0]) - [10.0, 0.0, 0.0]

    a = np.array(run(whole, end, step, lambda t, q, v: whole.probe(q)[0]))
    b = np.array(run(system, end, step, split_tip))
    return np.abs(a - b).max(), np.abs(a).max()


@pytest.mark.slow
def test_beam3d_split_at_its_deformed_tip_is_the_unsplit_beam():
    """Example 1 (spin-up) in 3D beams, 0-1 s, split at mid-span (the attachment on the rotation group): the
    geometrically exact beam is objective, so the split beam is the unsplit one on the same nodes but for the
    Lie-group time step, which depends on the frame the rotations are taken in at O(h^2).  Measured over 0-2 s:
    gaps 9.05e-12 m at h = 0.01 s and 2.26e-12 m at 0.005 s (ratio 4.0) on a deflection of 0.102 m, whose own
    time error is 2.6e-6 m (h = 0.01 against 0.005); over 0-1 s 4.6e-12 m on 0.0205 m.  A joint at the
    undeformed tip would leave a gap of the order of the deflection."""
    gap, delta = split_gap()
    assert delta > 1e-2
    assert gap < 1e-11


ARM = f"""
[motion]
kind = "spinup"
omega = 6.0
spinup_time = 15.0

[time]
end = 0.05
step = 0.01

[[bodies]]
name = "inner"
model = "beam3d"
scene = "{EX1.as_posix()}"
set = ["body.length=5.0", "probes.tip.s=5.0", "beam3d.elements=1"]

[[bodies]]
name = "outer"
model = "beam3d"
scene = "{EX1.as_posix()}"
set = ["body.length=5.0", "probes.tip.s=5.0", "beam3d.elements=1"]

[[joints]]
name = "root"
kind = "fixed"
parent = "ground"
child = "inner"

[[joints]]
name = "elbow"
kind = "revolute"
parent = "inner"
child = "outer"
at = {{ boundary = "tip" }}
axis = [0.0, 1.0, 0.0]
drive = {{ kind = "spring", stiffness = 1.0e3, damping = 1.0 }}
"""


def test_system_scene_of_3d_beams_runs(tmp_path):
    """`flexdyn run` on a scene of two 3D beam bodies, the second on a revolute joint at the first one's tip
    section: exit 0, each body's probes in history.csv, the elbow in joints.csv, and summary.json says why the
    run stepped on the Python loop."""
    import json

    path = tmp_path / "arm.toml"
    path.write_text(ARM)
    out = tmp_path / "o"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    header = (out / "history.csv").read_text().splitlines()[0].split(",")
    assert {"inner.tip.v", "outer.tip.w"} <= set(header)
    assert "elbow.angle" in (out / "joints.csv").read_text().splitlines()[0]
    assert "3D beam" in json.dumps(json.loads((out / "summary.json").read_text())["loop"])


@pytest.mark.parametrize("old, new, key, words", [
    ('at = { boundary = "tip" }', "at = [5.0, 0.1, 0.0]", "joints[1].at", "off the 3D beam's reference line"),
    ('at = { boundary = "tip" }', 'at = { boundary = "middle" }', "joints[1].at", "'root' and 'tip'"),
    ('"beam3d.elements=1"]\n\n[[bodies]]', '"beam3d.elements=1", "supports.root=\'pinned\'"]\n\n[[bodies]]',
     "bodies[0].scene", "supports.root"),
])
def test_bad_3d_beam_body_input_is_exit_2_naming_the_key(tmp_path, capsys, old, new, key, words):
    """A joint off the 3D beam's reference line, a boundary it has not, a body scene value the 3D beam cannot
    represent (the ledger's refusal on the body's kind): exit 2 naming the key."""
    assert old in ARM
    path = tmp_path / "arm.toml"
    path.write_text(ARM.replace(old, new, 1))
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert key in err and words in err


def test_rotor_of_3d_beams_at_rest_has_the_clamped_blades_frequencies(tmp_path):
    """`flexdyn modes examples/rotor3_beam3d.toml` at rest: besides the collective lag mode on the motor's PD
    spring, the two other lag modes and the three flap modes (EI_flap = EI_lag) are the clamped blade's first
    bending mode, 1.8751^2 sqrt(EI / (m L^4)) = 3.79771 rad/s for Euler-Bernoulli; the 3D beam's shear and
    rotary inertia lower it by 4.5e-5 (measured 3.797538 rad/s)."""
    import csv

    rotor = EX1.parent / "rotor3_beam3d.toml"
    assert main(["modes", str(rotor), "--out", str(tmp_path), "--omega", "0:0:1", "--quiet"]) == 0
    with open(tmp_path / "modes.csv", newline="") as f:
        row = {k: float(v) for k, v in next(csv.DictReader(f)).items()}
    clamped = 1.8751040687 ** 2 * np.sqrt(1.4e4 / (1.2 * 10.0 ** 4))
    assert row["w1"] < 0.95 * clamped  # the collective lag mode, on the motor's spring
    for k in range(2, 7):
        assert -6e-5 < row[f"w{k}"] / clamped - 1.0 < -3e-5


def hub_with_coned_beams():
    """A hub free to turn (revolute, no drive) at 1 rad/s with two of Example 1's 3D beams (2 elements) clamped at
    r = 0.5 m and coned by 0.1 rad, under gravity along the axis: they stretch, lag and flap, trading energy
    and angular momentum with the hub (a new object per run: the 3D beams keep their accepted sections)."""
    scene = load_scene(EX1, ["beam3d.elements=2"])
    members = [("hub", RigidPart(50.0, np.diag([5.0, 5.0, 10.0])), Revolute([0, 0, 1], np.eye(3), "spin", rate=1.0),
                -1, point([0, 0, 0]))]
    coning = motions.axis_rotation([0, 1, 0], -0.1)
    for k, phi in enumerate((0.0, np.pi)):
        members.append((f"arm{k}", body_beam3d(scene), Fixed(motions.axis_rotation([0, 0, 1], phi) @ coning), 0,
                        point([0.5 * np.cos(phi), 0.5 * np.sin(phi), 0.0])))
    return SystemModel(members, motions.NoMotion(), gravity=[0, 0, -1.0])


@pytest.mark.slow
def test_hub_with_3d_beams_free_to_turn_keeps_its_angular_momentum():
    """hub_with_coned_beams, 0-0.5 s, trapezoidal rule: system.csv's h_z (the bodies' momenta from their frame
    rows' mass partials) stays constant at second order in the step: measured relative drifts 3.61e-8 and
    9.11e-9 at h = 0.02 and 0.01 s (ratio 3.96) on 927.4 N m s, the same over 0-1 s (where the energy drifts
    1.7e-5 and 1.9e-6 of 476 J)."""
    drifts = []
    for step in (0.02, 0.01):
        system = hub_with_coned_beams()
        rows = np.array(run(system, 0.5, step, lambda t, q, v: system.system_history(t, q, v)))
        drifts.append(np.abs(rows[:, 5] - rows[0, 5]).max() / rows[0, 5])
    assert drifts[0] / drifts[1] == pytest.approx(4.0, rel=0.05)
    assert drifts[1] < 1e-8
