"""The rigid-body special case, Eq. (59), on the rotation group, against closed forms.

Torque-free bodies keep their inertial angular momentum and kinetic energy to
the trapezoidal rule's second order; the intermediate-axis flip has the period
of the elliptic-function solution of Euler's equations; a symmetric top
precesses at the closed-form rates (torque-free in the body frame, and the
steady precession of a heavy top about a pivot).
"""

import numpy as np
import pytest
from helpers import fd_jacobian
from test_examples import load

from flexdyn.solvers.integrator import Scheme
from flexdyn.kinematics.rotations import rotation, tangent_operator
from flexdyn.analysis.drivers import simulate_rigid as simulate
from flexdyn.models.rigid import RigidBody

ATTITUDE = rotation(np.array([0.7, -1.9, 2.4]))  # an arbitrary starting attitude (a 3.2 rad turn)


def free_body(**kw):
    """A free body whose reference point G is off the centre of mass, with gravity and loads."""
    return RigidBody(2.5, np.diag([1.0, 2.0, 3.0]) + 0.2, center=(0.1, -0.2, 0.3), attitude=ATTITUDE,
                     position=(1.0, 2.0, -1.0), **kw)


def test_tangent_operator_is_the_derivative_of_the_exponential():
    """``exp(psi + e) = exp(psi) exp(T(psi) e)`` to second order in ``e``, at a large and a tiny psi."""
    rng = np.random.default_rng(0)
    for psi in (np.array([1.2, -0.4, 2.0]), np.array([1e-7, 2e-7, -1e-7])):
        e = 1e-6 * rng.normal(size=3)
        lhs = rotation(psi + e)
        rhs = rotation(psi) @ rotation(tangent_operator(psi) @ e)
        assert np.abs(lhs - rhs).max() < 1e-11


@pytest.mark.parametrize("pinned", [False, True])
def test_tangent_matches_finite_differences(pinned):
    """Each block of the combined tangent against central differences of the residual."""
    body = RigidBody(2.5, np.diag([1.0, 2.0, 3.0]) + 0.2, center=(0.1, -0.2, 0.3), attitude=ATTITUDE,
                     gravity=(0.0, 0.0, -9.81), force=(1.0, 2.0, 3.0), torque=(0.1, 0.2, 0.3), pinned=pinned)
    rng = np.random.default_rng(1)
    state = [0.5 * rng.normal(size=body.ndof) for _ in range(3)]
    for which, coefficients in enumerate(np.eye(3)):
        J = body.evaluate(0.0, *state, *coefficients)[1]
        D = fd_jacobian(body, 0.0, state, which, 1e-6)
        assert np.abs(J - D).max() < 1e-7 * max(1.0, np.abs(J).max())


def drifts(step, revolutions=20):
    """Largest relative drift of inertial linear and angular momentum and energy of a free body."""
    body = free_body()
    spin = 2 * np.pi
    run = simulate(body, [0.3, -0.2, 0.1, 0.05 * spin, spin, 0.1 * spin], revolutions, step)
    P, L, E = run["momentum"], run["angular_momentum"], run["energy"]
    return (np.abs(P - P[0]).max() / np.linalg.norm(P[0]), np.abs(L - L[0]).max() / np.linalg.norm(L[0]),
            np.abs(E - E[0]).max() / E[0])


def test_torque_free_body_conserves_momentum_and_energy_at_second_order():
    """A free body tumbling for 20 turns near its intermediate axis, G off the centre of mass.

    The inertial linear momentum, the angular momentum about the origin and the
    kinetic energy are conserved to the scheme's accuracy: each drift falls by
    4 when the step halves (measured: P 5.4e-2 and 1.3e-2, L 7.9e-1 and 2.0e-1,
    E 2.6e-3 and 6.7e-4 at h = 0.02 and 0.01, h omega = 0.13 and 0.06).  With G
    off the centre of mass the discrete ``r_G'`` and ``A^T (omega x c)`` drift
    apart by a phase error that grows with the number of turns, and the drift
    of the momentum, times the growing lever arm of the translating body, is
    most of the drift of L about the origin; about a fixed pivot (the flip
    test) L drifts by 7.8e-4 at h = 0.01.
    """
    coarse, fine = drifts(0.02), drifts(0.01)
    for k, bound in enumerate((2e-2, 0.25, 1e-3)):
        assert fine[k] < bound
        assert coarse[k] / fine[k] == pytest.approx(4.0, rel=0.1)


def test_body_about_its_centre_of_mass_keeps_linear_momentum_exactly():
    """With G at the centre of mass the translation decouples: ``r_G''`` = F/m, momentum to round-off."""
    body = RigidBody(2.5, np.diag([1.0, 2.0, 3.0]), attitude=ATTITUDE, position=(1.0, 2.0, -1.0))
    run = simulate(body, [0.3, -0.2, 0.1, 0.3, 6.0, 0.6], 5.0, 0.02)
    P = run["momentum"]
    assert np.abs(P - P[0]).max() < 1e-12


def test_intermediate_axis_flip_period():
    """Six flips in 20 s; the mean flip period against 2 K(k)/lambda, error of order 2 in h.

    Measured relative errors -2.7e-5 (h = 0.01) and -6.8e-6 (h = 0.005); the
    inertial angular momentum drifts by 7.8e-4 and 2.0e-4, the kinetic energy
    by 3.3e-4 and 8.2e-5 over the 20 turns.
    """
    example = load("rigid_dzhanibekov")
    errors, drift = [], []
    for step in (0.01, 0.005):
        body = RigidBody(1.0, np.diag(example.MOMENTS), pinned=True)
        run = simulate(body, example.OMEGA0, 20.0, step)
        flips = example.flip_times(run["t"], run["omega"][:, 1])
        assert len(flips) == 6
        period = np.mean(np.diff(flips))
        errors.append(period / example.flip_period(example.MOMENTS, example.OMEGA0) - 1.0)
        L, E = run["angular_momentum"], run["energy"]
        drift.append((np.abs(L - L[0]).max() / np.linalg.norm(L[0]), np.abs(E - E[0]).max() / E[0]))
    assert abs(errors[1]) < 1e-5 and max(drift[1]) < 3e-4
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    for coarse, fine in zip(*drift):
        assert coarse / fine == pytest.approx(4.0, rel=0.1)


def test_example_script_writes_its_outputs(tmp_path):
    summary = load("rigid_dzhanibekov").main(["--out", str(tmp_path), "--step", "0.01", "--end", "8"])
    assert (tmp_path / "dzhanibekov.png").stat().st_size > 10_000
    assert summary["flips"] == 2
    assert summary["flip_period_measured"] == pytest.approx(summary["flip_period_closed_form"], rel=1e-4)


def test_torque_free_symmetric_top_precesses_in_the_body_frame():
    """``omega_1 + i omega_2`` turns at ``(J3 - J1)/J1 omega_3`` (Euler's equations with J1 = J2)."""
    J1, J3, w3 = 2.0, 3.0, 5.0
    body = RigidBody(1.0, np.diag([J1, J1, J3]), attitude=ATTITUDE, pinned=True)
    run = simulate(body, [0.5, 0.0, w3], 10.0, 0.005)
    w = run["omega"]
    phase = np.unwrap(np.angle(w[:, 0] + 1j * w[:, 1]))
    rate = (phase[-1] - phase[0]) / run["t"][-1]
    assert rate == pytest.approx((J3 - J1) / J1 * w3, rel=1e-4)
    assert np.abs(w[:, 2] - w3).max() < 1e-10  # omega_3 is a first integral


def heavy_top_precession_error(step):
    """Relative error of the measured precession rate of a heavy top set in steady precession.

    Steady precession at tilt ``theta`` with spin component ``omega_3``:
    ``m g l = Omega (J3 omega_3 - J1 Omega cos theta)``; the slow root.  Also
    returns the largest deviation of the tilt (rad).
    """
    m, g, l, J1, J3 = 1.0, 9.81, 0.5, 0.3, 0.2  # moments about the pivot
    theta, w3 = np.radians(30.0), 30.0
    rate = (J3 * w3 - np.sqrt((J3 * w3) ** 2 - 4 * J1 * m * g * l * np.cos(theta))) / (2 * J1 * np.cos(theta))
    start = rotation(np.array([theta, 0.0, 0.0]))
    omega = start.T @ np.array([0.0, 0.0, rate])
    omega[2] = w3
    body = RigidBody(m, np.diag([J1, J1, J3]), center=(0.0, 0.0, l), attitude=start,
                     gravity=(0.0, 0.0, -g), pinned=True)
    run = simulate(body, omega, 5.0, step)
    axis = run["attitude"][:, :, 2]
    azimuth = np.unwrap(np.arctan2(axis[:, 1], axis[:, 0]))
    tilt = np.arccos(axis[:, 2])
    return (azimuth[-1] - azimuth[0]) / run["t"][-1] / rate - 1.0, np.abs(tilt - theta).max()


def test_heavy_top_steady_precession_rate():
    """Over 5 s (0.7 precession turns, 24 spin turns): the closed-form rate to -4.2e-3 (h = 4 ms) and
    -1.05e-3 (h = 2 ms), second order; the tilt holds to 2e-5 rad."""
    coarse, tilt_coarse = heavy_top_precession_error(0.004)
    fine, tilt_fine = heavy_top_precession_error(0.002)
    assert abs(fine) < 1.5e-3 and tilt_fine < 1e-4
    assert coarse / fine == pytest.approx(4.0, rel=0.1)


def test_pinned_body_with_offset_centre_is_a_compound_pendulum():
    """Small swings of a pinned body under gravity: period ``2 pi sqrt(J_pivot / (m g l))``."""
    m, g, l, J = 2.0, 9.81, 0.4, 0.5
    body = RigidBody(m, np.diag([J, J, J]), center=(0.0, 0.0, -l), attitude=rotation(np.array([1e-3, 0, 0])),
                     gravity=(0.0, 0.0, -g), pinned=True)
    run = simulate(body, [0.0, 0.0, 0.0], 5.0, 0.002)
    angle = run["attitude"][:, 1, 2]  # sine of the swing angle about x
    crossings = np.nonzero(np.sign(angle[:-1]) != np.sign(angle[1:]))[0]
    t = run["t"][crossings]
    period = 2 * np.mean(np.diff(t))
    assert period == pytest.approx(2 * np.pi * np.sqrt(J / (m * g * l)), rel=1e-3)


@pytest.mark.parametrize("scheme", [Scheme.hht(0.05), Scheme.generalized_alpha(0.9), Scheme.generalized_alpha(0.5)],
                         ids=["hht-0.05", "genalpha-0.9", "genalpha-0.5"])
def test_damped_schemes_on_the_group_are_second_order(scheme):
    """HHT and generalized-alpha through the same Lie-group update: the drift of L and E over
    10 turns falls by 4 when the step halves, and the flip period is the closed form's to 2e-5
    (measured at h = 0.005 s: 9.3e-6 HHT, 7.0e-6 and 1.3e-5 generalized-alpha 0.9 and 0.5, over 20 s)."""
    example = load("rigid_dzhanibekov")
    closed = example.flip_period(example.MOMENTS, example.OMEGA0)
    drift, period = [], None
    for step in (0.01, 0.005):
        run = simulate(RigidBody(1.0, np.diag(example.MOMENTS), pinned=True), example.OMEGA0, 10.0, step,
                       scheme=scheme)
        L, E = run["angular_momentum"], run["energy"]
        drift.append((np.abs(L - L[0]).max() / np.linalg.norm(L[0]), np.abs(E - E[0]).max() / E[0]))
        period = np.mean(np.diff(example.flip_times(run["t"], run["omega"][:, 1])))
    assert period == pytest.approx(closed, rel=2e-5)
    for coarse, fine in zip(*drift):
        assert coarse / fine == pytest.approx(4.0, rel=0.1)


def test_step_halving_moves_the_reference_after_every_substep():
    """Newton held to 2 iterations at h = 0.04 s halves most steps; the attitude after 2 s agrees
    with uniform 0.02 s steps to the discretization error (4.4e-3; a substep whose rotation were
    lost would be off by its 0.1-0.2 rad)."""
    from flexdyn.solvers.integrator import StepStats, integrate

    def final(step, iterations, stats):
        body = RigidBody(1.0, np.diag([1.0, 2.0, 3.0]), pinned=True)
        for state in integrate(body, Scheme.newmark(), np.zeros(3), [0.06, 6.28, 0.0], 0.0, 2.0, step, 1e-12,
                               iterations, 6, stats):
            pass
        return body.attitude(state.q)

    halved, uniform = StepStats(), StepStats()
    R1, R2 = final(0.04, 2, halved), final(0.02, 10, uniform)
    assert halved.step_reductions > 100 and uniform.step_reductions == 0
    assert np.abs(R1 - R2).max() < 1e-2
