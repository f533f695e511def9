"""General rigid motions of the body frame: exactness, consistency and the scene keys that build them."""

import math

import numpy as np
import pytest

from flexdyn.errors import SceneError
from flexdyn.kinematics.motion import ConstantSpin, Slew, SpinUp
from flexdyn.kinematics.rotations import skew
from flexdyn.kinematics.moving_axis import CallableMotion, Precession, TabulatedRotation
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.kinematics.translation import HarmonicBase, TabulatedBase
from flexdyn.scene import scene_from_dict

BASE = {"material": {"density": 3e3, "young": 7e10, "shear": 2.5e10},
        "body": {"length": 10.0, "area": 4e-4, "inertia": 2e-7}, "time": {"end": 1.0, "step": 0.01}}


def scene(tmp_path=".", **sections):
    data = {**BASE, **sections}
    return scene_from_dict(data, base_dir=str(tmp_path))


def central(f, t, h=1e-5):
    return (f(t + h) - f(t - h)) / (2 * h)


def assert_consistent(m, t, tol=1e-8):
    """``A' = -[w~] A`` and ``omega' = d omega/dt`` against central differences."""
    A = m.attitude(t)
    assert np.allclose(A @ A.T, np.eye(3), atol=1e-12)
    assert np.abs(central(m.attitude, t) + skew(m.omega(t)) @ A).max() < tol
    assert np.abs(central(m.omega, t) - m.omega_dot(t)).max() < tol * max(1.0, np.abs(m.omega_dot(t)).max())


@pytest.mark.parametrize("t", [0.3, 1.5, 4.0])
def test_precession_is_consistent(t):
    assert_consistent(Precession(6.0, (0, 0, 1), (0, 1, 0), 0.5, ramp=2.0, spinup_time=3.0), t)
    assert_consistent(Precession(-2.0, (1, 1, 0), (0.2, 0.3, 1.0), 0.7), t)


def test_precession_of_a_yawing_rotor_in_closed_form():
    # spin W about body z, yaw p about inertial Y, both steady: omega = (p sin Wt, p cos Wt, W),
    # omega' = W p (cos Wt, -sin Wt, 0) (the rotating yaw rate seen from the rotor)
    W, p, t = 3.0, 0.4, 0.77
    m = Precession(W, (0, 0, 1), (0, 1, 0), p)
    assert np.allclose(m.omega(t), [p * math.sin(W * t), p * math.cos(W * t), W], atol=1e-15)
    assert np.allclose(m.omega_dot(t), [W * p * math.cos(W * t), -W * p * math.sin(W * t), 0.0], atol=1e-14)
    assert m.accelerating


def test_precession_ramp_follows_eq68():
    m, profile = Precession(0.0, (0, 0, 1), (1, 0, 0), 0.5, ramp=2.0), SpinUp(0.5, 2.0)
    for t in (0.5, 1.0, 3.0):
        assert m.omega(t) == pytest.approx([profile.rate(t), 0.0, 0.0], abs=1e-15)


def test_table3_attitude_against_the_closed_form_precession(tmp_path):
    """The integrated attitude of a tabulated omega against the closed form of the motion sampled.

    Samples every 5 ms of a coning motion (spin 6 rad/s, precession 0.5 rad/s spun up over 1 s);
    the spline's interpolation error in omega, O(h^4), dominates the DOP853 integration's (measured:
    3e-10 to 7e-10 inside; the natural end condition, omega'' = 0, costs 5e-8 within the last samples).
    """
    exact = Precession(6.0, (0, 0, 1), (0, 1, 0), 0.5, ramp=1.0, spinup_time=1.5)
    t = np.arange(0.0, 4.0 + 1e-12, 0.005)
    w = np.array([exact.omega(a) for a in t])
    path = tmp_path / "w.csv"
    np.savetxt(path, np.column_stack([t, w]), delimiter=",", header="t,wx,wy,wz", comments="")
    m = TabulatedRotation.from_csv(path)
    errors = [np.abs(m.attitude(a) - exact.attitude(a)).max() for a in (0.5, 1.7, 2.9, 3.8)]
    assert max(errors) < 2e-9
    assert np.abs(m.omega_dot(2.2) - exact.omega_dot(2.2)).max() < 1e-5
    assert_consistent(m, 2.2, tol=1e-7)


def test_callable_motion_integrates_its_attitude():
    exact = Precession(6.0, (0, 0, 1), (0, 1, 0), 0.5, ramp=1.0, spinup_time=1.5)
    m = CallableMotion(exact.omega, exact.omega_dot, horizon=3.0)
    assert max(np.abs(m.attitude(a) - exact.attitude(a)).max() for a in (0.5, 1.7, 3.0)) < 1e-9
    with pytest.raises(ValueError, match="integrated up to"):
        m.attitude(3.5)
    with pytest.raises(ValueError, match="horizon"):
        CallableMotion(exact.omega, exact.omega_dot)


def test_slew_is_rest_to_rest():
    m = Slew(math.pi / 2, 10.0, (0, 1, 0))
    assert m.rate(0.0) == m.rate(10.0) == m.acceleration(10.0) == 0.0
    assert m.angle(10.0) == pytest.approx(math.pi / 2, abs=1e-15)
    assert m.rate(5.0) == pytest.approx(math.pi / 10, rel=1e-14)  # twice the mean rate at mid-slew
    assert np.allclose(m.attitude(20.0).T @ [1, 0, 0], [0, 0, -1], atol=1e-15)  # x turned to -Z
    assert_consistent(m, 3.3)


def test_harmonic_and_tabulated_base_paths():
    h = HarmonicBase((0.0, 0.01, 0.002), (0.0, 2.0, 5.0))
    t = 0.13
    assert np.allclose(central(h.position, t), h.velocity(t), rtol=1e-8)
    assert np.allclose(h.acceleration(t), -(2 * math.pi * h.frequency) ** 2 * h.position(t), rtol=1e-14)
    times = np.linspace(0.0, 2.0, 41)
    table = TabulatedBase(times, np.column_stack([times ** 3, 0 * times, np.sin(times)]))
    assert table.acceleration(1.0)[0] == pytest.approx(6.0, rel=1e-3)  # natural spline of t^3
    assert np.allclose(central(table.velocity, 1.0), table.acceleration(1.0), rtol=1e-6)


def test_scene_builds_each_kind(tmp_path):
    s = scene(motion={"kind": "precession", "omega": 3.0, "axis": [0, 0, 2], "precession_axis": [0, 1, 0],
                      "precession_rate": 0.4})
    m = build_motion(s)
    assert isinstance(m, Precession) and s.motion.spinup_time is None
    assert np.allclose(m.omega(0.0), [0, 0.4, 3.0])
    m = build_motion(scene(motion={"kind": "constant", "omega": 2.0, "axis": [0, 1, 0]},
                           base={"kind": "harmonic", "amplitude": [0, 0.01, 0], "frequency": [0, 3, 0]},
                           ))
    assert np.allclose(m.omega(1.0), [0, 2.0, 0]) and m.translating
    assert np.allclose(m.frame(0.1).origin, [0, 0.01 * math.sin(0.6 * math.pi), 0])
    assert isinstance(build_motion(scene(motion={"kind": "slew", "slew_angle": 1.0})), Slew)
    (tmp_path / "w.csv").write_text("t,wx,wy,wz\n0,0,0,1\n1,0,0,1\n2,0,0,1\n")
    m = build_motion(scene(tmp_path, motion={"kind": "table3", "table": "w.csv"}))
    assert isinstance(m, TabulatedRotation)
    assert np.allclose(m.attitude(1.5), ConstantSpin(1.0).attitude(1.5), atol=1e-10)
    m = build_motion(scene(motion={"base_acceleration": [1.0, 0, 0], "kind": "none"},
                           base={"kind": "harmonic", "amplitude": [0, 0.01, 0], "frequency": [0, 3, 0]}))
    assert m.path.acceleration(0.0)[0] == 1.0  # the constant acceleration and the shaking add


@pytest.mark.parametrize("motion, key", [
    ({"axis": [0, 0, 0]}, "motion.axis"),
    ({"kind": "precession", "omega": 1.0}, "motion.precession_axis"),
    ({"kind": "precession", "precession_axis": [0, 0, 0]}, "motion.precession_axis"),
    ({"kind": "slew", "slew_axis": [0, 0, 0]}, "motion.slew_axis"),
    ({"kind": "table3"}, "motion.table"),
])
def test_bad_motions_are_scene_errors(motion, key):
    with pytest.raises(SceneError) as error:
        scene(motion=motion)
    assert error.value.key == key


@pytest.mark.parametrize("text, kind, section, message", [
    ("t,wx,wy\n0,1,2\n1,1,2\n", "table3", "motion", "missing wz"),
    ("t,wx,wy,wz\n0,1,2,3\n0,1,2,3\n", "table3", "motion", "increase"),
    ("t,X,Y\n0,0,0\n1,0,0\n", "table", "base", "missing Z"),
    ("t,X,Y,Z\n1,0,0,0\n0,0,1,0\n", "table", "base", "increase"),
])
def test_bad_tables_are_scene_errors(tmp_path, text, kind, section, message):
    (tmp_path / "t.csv").write_text(text)
    with pytest.raises(SceneError, match=message) as error:
        build_motion(scene(tmp_path, **{section: {"kind": kind, "table": "t.csv"}}))
    assert error.value.key == f"{section}.table"


def test_table_end_times_keep_the_tables_slope():
    """A table's first and last times carry the rate's slope (a run ending at the table's last row
    otherwise meets a spurious Euler-load jump there); beyond them the rate is held, the slope 0.
    Closed form: a linear ramp w = a t, which a natural cubic spline reproduces exactly."""
    from flexdyn.kinematics.motion import TabulatedSpin

    a, times = 0.7, np.linspace(0.0, 2.0, 9)
    rotation = TabulatedRotation(times, np.outer(a * times, [0.0, 1.0, 0.0]))
    spin = TabulatedSpin(times, a * times)
    for t in (0.0, 2.0):
        assert np.allclose(rotation.omega_dot(t), [0.0, a, 0.0], rtol=1e-12)
        assert spin.acceleration(t) == pytest.approx(a, rel=1e-12)
    for t in (-0.1, 2.1):
        assert np.array_equal(rotation.omega_dot(t), np.zeros(3))
        assert spin.acceleration(t) == 0.0
