"""A system's joints.csv and system.csv (SystemModel.joint_history, system_history), against numbers the
system code did not produce:

- the momenta and energy of a floating chain of rigid parts equal Eq. (58) and T summed part by part;
- with no external load they stay constant to the trapezoidal rule's accuracy, the drift falling by 4
  when the step halves (the chain's spring conservative);
- so do h_z and the energy of a hub free to turn with two flexible beams, and its energy is kept to
  round-off by the energy-conserving step (integrator.kind = "energy");
- each body kind's mass partials (what the momenta and energy are read from) form one symmetric matrix;
- a prescribed revolute joint's torque is the closed form: zero at a constant rate, (I_G + m d^2) alpha
  on a spin-up about a principal axis (Eq. 68's acceleration).
"""

import numpy as np
import pytest
import scipy.sparse as sp
from test_system import EX1, body_beam, floating_chain, momentum, point, run

from flexdyn.kinematics import motion as motions
from flexdyn.models.rigid import RigidPart
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Revolute
from flexdyn.scene.scene import load_scene
from flexdyn.solvers.integrator import Scheme, integrate


def kinetic(system, q, v):
    """Kinetic energy of a system of rigid parts, part by part from its frame (RigidPart.kinetic_energy)."""
    T = 0.0
    for m, pose in zip(system.members, system.poses(0.0, q, v, np.zeros_like(q))):
        T += m.body.kinetic_energy(pose.omega[0], pose.A[0] @ pose.rd[0])
    return T


def test_system_row_is_the_momenta_and_energy_part_by_part():
    """Along a tumbling run of the floating chain: P, H (Eq. 58 per part) and T + k theta^2 / 2 equal the
    system.csv row to round-off (measured 2e-15 relative)."""
    system = floating_chain()
    for t, q, v in run(system, 0.4, 0.02)[::5]:
        P, H, energy = np.split(np.array(system.system_history(t, q, v)), [3, 6])
        P0, H0 = momentum(system, q, v)
        theta = q[system.members[1].joint_slice][0]
        assert np.abs(P - P0).max() < 1e-12 * np.abs(P0).max()
        assert np.abs(H - H0).max() < 1e-12 * np.abs(H0).max()
        assert energy[0] == pytest.approx(kinetic(system, q, v) + 0.5 * 40.0 * theta ** 2, rel=1e-12)


@pytest.mark.slow
def test_free_floating_system_keeps_momenta_and_energy_in_system_csv():
    """No external load, conservative spring, 0-2 s: system.csv's px..hz and energy drift at second order
    (trapezoidal rule), relative to each group's largest value.  Measured at h = 0.02, 0.01: P 1.16e-4,
    2.90e-5; H 2.22e-4, 5.62e-5; energy 1.93e-4, 4.83e-5 (ratios 4.0)."""
    drifts = []
    for step in (0.02, 0.01):
        system = floating_chain()
        rows = np.array(run(system, 2.0, step, lambda t, q, v: system.system_history(t, q, v)))
        drift = np.abs(rows - rows[0]).max(axis=0)
        drifts.append(tuple(drift[s].max() / np.abs(rows[0, s]).max() for s in (slice(0, 3), slice(3, 6), 6)))
    for coarse, fine in zip(*drifts):
        assert coarse / fine == pytest.approx(4.0, rel=0.1)
    assert max(drifts[1]) < 6e-5


def spinning_part(law, d=0.3):
    """A rigid part (m = 4 kg, I_G = diag(0.2, 0.3, 0.5)) with its centre at d on x, on a revolute joint about
    z with the angle law ``law``; its inertia about the frame origin by the parallel-axis theorem."""
    m, IG, c = 4.0, np.diag([0.2, 0.3, 0.5]), np.array([d, 0.0, 0.0])
    part = RigidPart(m, IG + m * ((c @ c) * np.eye(3) - np.outer(c, c)), center=c)
    joint = Revolute([0, 0, 1], np.eye(3), "spin", law=law)
    return SystemModel([("part", part, joint, -1, point([0, 0, 0]))], motions.NoMotion()), m * d * d + 0.5


def test_prescribed_constant_rate_needs_no_torque():
    """A part, balanced or not, at a constant rate about z (its principal axis through the joint): the
    torque column is zero (centripetal forces pass through the axis); measured 0 N m."""
    for d in (0.0, 0.3):
        system, _ = spinning_part(motions.ConstantSpin(2.0), d)
        q, v = system.initial_state()
        row = system.joint_history(0.7, q, v)
        assert row[1] == 2.0 and abs(row[2]) < 1e-12


def test_prescribed_spinup_torque_is_inertia_times_acceleration():
    """Eq. (68)'s spin-up (omega 6 rad/s, T 15 s): the torque is (I_G,zz + m d^2) alpha(t),
    alpha = omega / T (1 - cos 2 pi t / T), to round-off (measured 1e-16 relative)."""
    system, Izz = spinning_part(motions.SpinUp(6.0, 15.0))
    q, v = system.initial_state()
    for t in (1.0, 4.0, 7.5, 12.0):
        alpha = 6.0 / 15.0 * (1.0 - np.cos(2.0 * np.pi * t / 15.0))
        assert system.joint_history(t, q, v)[2] == pytest.approx(Izz * alpha, rel=1e-12)


def test_joint_columns():
    """joints.csv's header: angle, rate, torque of a revolute joint; twelve columns of a free joint."""
    system = floating_chain()
    assert system.joint_columns[:6] == ("bus.x", "bus.y", "bus.z", "bus.rx", "bus.ry", "bus.rz")
    assert system.joint_columns[12:15] == ("hinge.angle", "hinge.rate", "hinge.torque")
    assert len(system.joint_columns) == 27
    q, v = system.initial_state()
    assert len(system.joint_history(0.0, q, v)) == 27


def hub_with_beams():
    """A hub free to turn (revolute, no drive) at 1 rad/s with two of Example 1's beams (8 modes) clamped at
    r = 0.5 m, on the ground at rest: the beams stretch and bend under the spin and trade energy with the hub."""
    scene = load_scene(EX1)
    hub = RigidPart(50.0, np.diag([5.0, 5.0, 10.0]))
    members = [("hub", hub, Revolute([0, 0, 1], np.eye(3), "spin", rate=1.0), -1, point([0, 0, 0]))]
    for k, phi in enumerate((0.0, np.pi)):
        members.append((f"arm{k}", body_beam(scene), Fixed(motions.axis_rotation([0, 0, 1], phi)), 0,
                        point([0.5 * np.cos(phi), 0.5 * np.sin(phi), 0.0])))
    return SystemModel(members, motions.NoMotion())


def test_hub_with_beams_free_to_turn_keeps_angular_momentum_and_energy():
    """hub_with_beams, 0-1 s, trapezoidal rule: system.csv's h_z and energy (the beams' kinetic and strain
    energy through their frame rows) stay constant at second order.  Measured relative drifts at h = 0.02,
    0.01: h_z 5.8e-10, 1.4e-10; energy 1.17e-9, 2.77e-10 (ratios 4.15, 4.21)."""
    drifts = []
    for step in (0.02, 0.01):
        system = hub_with_beams()
        rows = np.array(run(system, 1.0, step, lambda t, q, v: system.system_history(t, q, v)))
        assert np.abs(rows[:, :5]).max() < 1e-9 * np.abs(rows[0, 5])  # P and h_x, h_y: zero
        drifts.append((np.abs(rows[:, 5] - rows[0, 5]).max() / rows[0, 5],
                       np.abs(rows[:, 6] - rows[0, 6]).max() / rows[0, 6]))
    for coarse, fine in zip(*drifts):
        assert coarse / fine == pytest.approx(4.0, rel=0.1)
    assert drifts[1][0] < 2e-10 and drifts[1][1] < 4e-10


def test_energy_scheme_keeps_the_energy_of_a_hub_with_beams():
    """hub_with_beams, 0-1 s at h = 0.02 with integrator.kind = "energy" (the AVF step,
    flexdyn.solvers.avf): the energy of system.csv is kept to Newton's tolerance (measured 1.6e-15
    relative; the trapezoidal rule's drift 1.2e-9).  Its coordinates are a vector space (a revolute angle,
    the beams' modes); a free joint's attitude is not, and the floating chain's energy drifts at second
    order under the AVF step too (measured 2.1e-5, 5.3e-6 at h = 0.02, 0.01)."""
    system = hub_with_beams()
    q0, v0 = system.initial_state()
    E0 = system.system_history(0.0, q0, v0)[6]
    energy = [system.system_history(s.t, s.q, s.v)[6] for s in integrate(system, Scheme.energy(), q0, v0, 0.0, 1.0,
                                                                           0.02)]
    assert np.abs(np.array(energy) - E0).max() < 1e-13 * E0


@pytest.mark.parametrize("kind", ["beam", "reduced", "solid"])
def test_frame_rows_mass_partials_are_one_symmetric_mass_matrix(kind):
    """system.csv reads each body's mass matrix on the speeds (r_0', omega, q') from its frame_rows at
    (cq, cv, ca) = (0, 0, 1): the rows' partials by (a0, omega') must be the transposes of the wrench's by
    q'', and dr/dq'' symmetric (the Lagrange rows, unscaled), else T = u.M u / 2 would be wrong (the
    planar beam: its z-turn and in-plane columns only).  Measured largest gaps, relative to max |dr/dq''|:
    beam 0 and 8e-17, reduced 5.5e-14 and 0, solid 0 and 5e-17."""
    from flexdyn.kinematics.motion import FrameState
    from flexdyn.models.protocol import FRAME_TERMS
    from flexdyn.models.reduced import ReducedModel
    from flexdyn.models.solid import SolidModel

    scene = load_scene(EX1, ["solid.elements=6"])
    if kind == "beam":
        body = body_beam(scene)
    else:
        solid = SolidModel.from_scene(scene, motions.NoMotion(), FRAME_TERMS)
        body = solid if kind == "solid" else ReducedModel.from_scene(scene, motions.NoMotion(), frame_terms=FRAME_TERMS)
    rng = np.random.default_rng(5)
    q, v = rng.normal(size=(2, body.ndof)) * 1e-3
    w, wd, e = ([0, 0, 0.7], [0, 0, 0.2], [0.3, -0.1, 0.0]) if kind == "beam" else rng.normal(size=(3, 3))
    fr = body.frame_rows(FrameState(0.0, np.array(w, float), np.array(wd, float), np.eye(3), np.array(e, float)),
                         q, v, np.zeros(body.ndof), 0.0, 0.0, 1.0)
    J = fr.J.toarray() if sp.issparse(fr.J) else np.asarray(fr.J)
    columns = [5, 6, 7] if kind == "beam" else list(range(3, 9))  # omega'_z, a0_x, a0_y on the planar beam
    rows = [5, 0, 1] if kind == "beam" else [3, 4, 5, 0, 1, 2]
    scale = np.abs(J).max()
    assert np.abs(fr.r_frame[:, columns] - fr.wrench_J[rows].T).max() < 1e-12 * scale
    assert np.abs(J - J.T).max() < 1e-12 * scale
