"""The reduced solid (--model reduced) against the full solid in time, under the frame loads beyond a spin.

Each case runs the full solid and the reduced model on the same mesh and step and states the largest
error of the reduced tip history against the solid's peak:

* base motion: the shaken cantilever (examples/shaken_cantilever.toml, base.kind = "harmonic");
* gravity: Example 1's spin-up with loads.gravity in the plane of rotation, so that the load turns in
  the body frame once a revolution;
* a precession: the yawing blade (examples/yawing_blade.toml), whose gyroscopic (Euler) load about the
  axis k x s is not about the spin axis: the basis answers every direction of w and w'
  (flexdyn.models.reduced.basis.FrameAxes), where the one about the spin axis alone left 200 times
  the error;
* a dead load: a tip force fixed in inertial space, turned into the body frame by A(t);
* a table3 motion (the blade's precession sampled every 5 ms) and a Python callable motion, which the
  reduced model refused with an AttributeError before: both run, and match the solid.
"""

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.moving_axis import CallableMotion, Precession
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.reduced import FrameAxes, ReducedModel
from flexdyn.models.registry import build_model

from test_reduced import EXAMPLES

BLADE = EXAMPLES / "yawing_blade.toml"


def _errors(scene, motion=None):
    """``(errors, reduced)``: the largest error of each reduced tip component over the run, relative to
    the solid's peak of that component (None for a component the solid leaves at round-off), and the
    reduced run."""
    full = flexdyn.run(scene, model="solid", motion=motion)
    reduced = flexdyn.run(scene, model="reduced", motion=motion)
    assert full.status == reduced.status == "ok"
    a, b = full.probes["tip"], reduced.probes["tip"]
    peaks = np.abs(a).max(axis=0)
    errors = [float(np.abs(a[:, c] - b[:, c]).max() / peaks[c]) if peaks[c] > 1e-9 * peaks.max() else None
              for c in range(3)]
    return errors, reduced


@pytest.mark.slow
def test_base_motion_against_the_full_solid():
    """The shaken cantilever on 8 hex2 elements over 3 s at h = 0.02 s (rotary inertia and shear are the
    solid's own): the reduced tip v within 1.5e-6 of the solid's peak (measured 9.9e-7; 9.6e-7 over 5 s)."""
    scene = flexdyn.load_scene(EXAMPLES / "shaken_cantilever.toml", **{
        "solid.elements": 8, "terms.drop": [], "time.step": 0.02, "time.end": 3.0, "output.plot": False})
    errors, _ = _errors(scene)
    assert errors[0] is None and errors[2] is None  # the shaking is along y: u, w at round-off
    assert errors[1] < 1.5e-6


@pytest.mark.slow
def test_gravity_against_the_full_solid():
    """Example 1's spin-up under gravity 1 m/s^2 along inertial -Y, 8 hex2 elements, h = 0.02 s, 4 s:
    the reduced tip u and v within 6e-4 of the solid's peaks (measured 4.2e-4 and 3.8e-4; over 6 s, 4.8e-4
    and 3.7e-4 at a 0.54 m peak deflection: the static derivatives' large-deflection error)."""
    scene = flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml", **{
        "solid.elements": 8, "time.step": 0.02, "time.end": 4.0, "loads.gravity": [0.0, -1.0, 0.0],
        "output.plot": False})
    errors, reduced = _errors(scene)
    assert "gravity" in reduced.summary["terms"]
    assert errors[0] < 6e-4 and errors[1] < 6e-4


@pytest.mark.slow
def test_dead_load_against_the_full_solid():
    """Example 1's cantilever at a constant 2 rad/s from rest with a 2 N tip force fixed along inertial Y
    (loads.frame = "inertial"), 4 hex2 elements, h = 0.02 s, 1.6 s (3.2 rad of turn): the reduced tip u
    and v within 7e-3 and 3.5e-3 of the solid's peaks (measured 5.9e-3 and 2.9e-3; 8 elements over 3 s,
    3.8e-3 and 1.9e-3).  The same force as a follower load moves the tip by the whole peak (measured
    1.01 of it on the solid), so the load is turned, not dropped."""
    def scene(frame):
        return flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml", **{
            "solid.elements": 4, "time.step": 0.02, "time.end": 1.6, "motion.kind": "constant",
            "motion.omega": 2.0, "loads.tip_force": [0.0, 2.0, 0.0], "loads.frame": frame, "output.plot": False})
    errors, reduced = _errors(scene("inertial"))
    assert errors[0] < 7e-3 and errors[1] < 3.5e-3
    follower = flexdyn.run(scene("body"), model="reduced")
    tip = reduced.probes["tip"][:, 1]
    assert np.abs(follower.probes["tip"][:, 1] - tip).max() > 0.9 * np.abs(tip).max()


def _blade(**overrides):
    return flexdyn.load_scene(BLADE, **{"output.plot": False, **overrides})


@pytest.mark.slow
def test_precession_against_the_full_solid():
    """The yawing blade over its spin-up and yaw ramp (2 s): the reduced flap w within 1.2e-6 of the
    solid's peak and the lag v within 2.5e-6 (measured 7.8e-7 and 1.5e-6; over 3.5 s with the frame
    loads about the spin axis alone, as before, the flap's error was 1.6e-4)."""
    errors, reduced = _errors(_blade(**{"time.end": 2.0}))
    assert errors[2] < 1.2e-6 and errors[1] < 2.5e-6
    assert reduced.summary["reduction"]["frame_axes"]["rates"] == np.eye(3).tolist()


@pytest.mark.slow
def test_table3_and_callable_motions_run_and_match_the_solid(tmp_path):
    """The blade's precession given as a table of body-frame w (motion.kind = "table3") and as a Python
    callable, over 1.5 s: both reduced runs end ok and within 1.2e-6 of the solid's flap peak (measured
    7.8e-7 and 7.9e-7)."""
    exact = Precession(5.0, (0, 0, 1), (0, 1, 0), 0.5, ramp=1.0, spinup_time=1.0)
    t = np.arange(0.0, 2.0 + 1e-12, 0.005)
    np.savetxt(tmp_path / "w.csv", np.column_stack([t, [exact.omega(s) for s in t]]), delimiter=",",
               header="t,wx,wy,wz", comments="")
    table = _blade(**{"time.end": 1.5, "motion.kind": "table3", "motion.table": str(tmp_path / "w.csv")})
    errors, reduced = _errors(table)
    assert errors[2] < 1.2e-6
    assert reduced.summary["reduction"]["kinds"]["load"] > 4  # more than the two about one axis, doubled
    callable_motion = CallableMotion(exact.omega, exact.omega_dot, exact.attitude)
    errors, _ = _errors(_blade(**{"time.end": 1.5}), motion=callable_motion)
    assert errors[2] < 1.2e-6


def test_frame_axes_of_the_motions():
    """A fixed-axis spin answers its axis; a table of w the directions its rows span; the Python API
    without a run length, all three."""
    spin = FrameAxes.of(build_motion(_blade(**{"motion.kind": "spinup", "motion.axis": [0.0, 0.6, 0.8]})))
    np.testing.assert_allclose(spin.rates, [[0.0, 0.6, 0.8]])
    planar = CallableMotion(lambda t: np.array([np.sin(t), 2 * np.cos(t), 0.0]),
                            lambda t: np.array([np.cos(t), -2 * np.sin(t), 0.0]), lambda t: np.eye(3))
    axes = FrameAxes.of(planar, 3.0)
    assert axes.rates.shape == (2, 3) and np.abs(axes.rates[:, 2]).max() < 1e-12
    assert len(axes.factors()) == 3 + 2  # the symmetric factors of the plane, the two Euler factors
    assert FrameAxes.of(planar).rates.shape == (3, 3)


def test_a_basis_about_a_speed_needs_a_spin_axis():
    scene = _blade(**{"reduced.speed": 3.0, "solid.elements": 2})
    motion = CallableMotion(lambda t: np.array([0.0, 0.0, 3.0]), lambda t: np.zeros(3), lambda t: np.eye(3))
    solid = build_model(scene, "solid", motion)
    with pytest.raises(flexdyn.errors.SceneError, match="spin axis") as error:
        ReducedModel.build(solid, 2, speed=3.0)
    assert error.value.key == "reduced.speed"


@pytest.mark.slow
@pytest.mark.parametrize("scene, overrides, tolerance", [
    # measured u 8.4e-6 (the radial stretch, 6e-7 m at its peak), v 1.69e-6, w 5.8e-7
    # (benchmarks/bench_reduced_accuracy.py's 4-mode row)
    (BLADE, {}, (1.2e-5, 2.5e-6, 1e-6)),
    # measured u 3.98e-5, v and w 1.6e-5; over 0-12 s the same (the table's 4-mode row)
    (EXAMPLES / "satellite_slew.toml", {"time.end": 6.0}, (5e-5, 2.5e-5, 2.5e-5)),
])
def test_manoeuvres_on_four_modes_at_speed_against_the_full_solid(scene, overrides, tolerance):
    """A point of the error-against-coordinates table (benchmarks/bench_reduced_accuracy.py): the yawing
    blade's precession (0-3.5 s) and the satellite's slew (0-6 s: the slew and a second of ringing) on
    4 modes with the basis at the scene's speed (5 rad/s; the slew's peak rate 0.24 rad/s), each tip
    component's history against its peak on the full solid, same mesh and step."""
    scene = flexdyn.load_scene(scene, **{"output.plot": False, "reduced.modes": 4, **overrides})
    errors, reduced = _errors(scene)
    assert reduced.summary["reduction"]["speed"] > 0
    assert all(e < tol for e, tol in zip(errors, tolerance))
