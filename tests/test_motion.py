"""Base motions: Eq. (68) in closed form, consistency of rate, acceleration and angle."""

import math

import numpy as np
import pytest

from flexdyn.kinematics.motion import CallableSpin, ConstantSpin, NoMotion, SpinUp, TabulatedSpin


def central(f, t, h=1e-5):
    return (f(t + h) - f(t - h)) / (2 * h)


@pytest.mark.parametrize("t", [0.0, 0.7, 3.0, 7.5, 14.9, 15.0, 15.1, 40.0])
def test_spinup_matches_eq68_and_is_consistent(t):
    m = SpinUp(6.0, 15.0)
    expected = 6.0 if t >= 15 else 6.0 / 15 * (t - 15 / (2 * math.pi) * math.sin(2 * math.pi * t / 15))
    assert m.rate(t) == pytest.approx(expected, abs=1e-14)
    if t > 0:
        assert central(m.angle, t) == pytest.approx(m.rate(t), rel=1e-8, abs=1e-9)
        assert central(m.rate, t, 1e-6) == pytest.approx(m.acceleration(t), abs=1e-6)


def test_spinup_angle_closed_form_at_end():
    # int_0^Ts omega dt = omega_s Ts / 2 (the sine term integrates to zero over a period)
    assert SpinUp(6.0, 15.0).angle(15.0) == pytest.approx(45.0, rel=1e-14)


def test_attitude_is_a_rotation_with_A_dot_equal_minus_omega_tilde_A():
    m = SpinUp(2.0, 5.0, axis=(1.0, 2.0, 2.0))
    t = 3.3
    A = m.attitude(t)
    assert np.allclose(A @ A.T, np.eye(3), atol=1e-14)
    w = m.omega(t)
    W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    A_dot = (m.attitude(t + 1e-6) - m.attitude(t - 1e-6)) / 2e-6
    assert np.allclose(A_dot, -W @ A, atol=1e-8)


def test_constant_and_no_motion_flags():
    assert ConstantSpin(3.0).spinning and not ConstantSpin(3.0).accelerating
    assert not NoMotion().spinning and NoMotion().omega(1.0).tolist() == [0, 0, 0]
    assert not SpinUp(0.0, 15.0).spinning


def test_table_reproduces_a_cubic_and_its_derivative(tmp_path):
    # a natural cubic spline through samples of a straight line is that line
    t = np.linspace(0.0, 10.0, 11)
    path = tmp_path / "omega.csv"
    path.write_text("t,omega\n" + "\n".join(f"{a},{0.5 * a + 1.0}" for a in t))
    m = TabulatedSpin.from_csv(path)
    assert m.rate(3.7) == pytest.approx(2.85, abs=1e-12)
    assert m.acceleration(3.7) == pytest.approx(0.5, abs=1e-12)
    assert m.angle(4.0) == pytest.approx(0.25 * 16 + 4.0, abs=1e-12)
    assert m.rate(12.0) == pytest.approx(6.0) and m.acceleration(12.0) == 0.0
    assert m.angle(12.0) == pytest.approx(0.25 * 100 + 10.0 + 6.0 * 2.0, abs=1e-12)


def test_table_rejects_bad_files(tmp_path):
    path = tmp_path / "w.csv"
    path.write_text("time,w\n0,1\n1,2\n")
    with pytest.raises(ValueError, match="columns 't' and 'omega'"):
        TabulatedSpin.from_csv(path)
    with pytest.raises(ValueError, match="increase"):
        TabulatedSpin([0.0, 0.0], [1.0, 2.0])


def test_callable_angle_is_integrated():
    m = CallableSpin(lambda t: 2.0 * t, lambda t: 2.0)
    assert m.angle(3.0) == pytest.approx(9.0, rel=1e-10)
