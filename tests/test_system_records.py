"""A system's joints.csv and system.csv (SystemModel.joint_history, system_history), against numbers the
system code did not produce:

- the momenta of a floating chain of rigid parts equal Eq. (58) summed part by part (test_system.momentum);
- with no external load they stay constant to the trapezoidal rule's accuracy, the drift falling by 4
  when the step halves; so does the energy of the chain with a conservative spring;
- a prescribed revolute joint's torque is the closed form: zero at a constant rate, (I_G + m d^2) alpha
  on a spin-up about a principal axis (Eq. 68's acceleration);
- a torque-driven joint's torque is its law.
"""

import numpy as np
import pytest
from test_system import floating_chain, momentum, point, run

from flexdyn.kinematics import motion as motions
from flexdyn.models.rigid import RigidPart
from flexdyn.models.system import SystemModel
from flexdyn.models.system.joints import Fixed, Revolute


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
