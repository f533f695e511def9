"""The reduced solid's defaults on a first scene (flexdyn.models.reduced.estimate): the basis at the scene's
own speed, the modes chosen by reduced.tolerance, the run's error estimate and its warning.

The speeds and the excitation are checked against the closed forms of the rate laws (Eq. 68's spin-up,
the slew's profile), the choice of the modes against the rule worked by hand, and the default reduced run
of a steel blade a new user wrote (spun up with gravity along the axis) against the full solid on the
same mesh and step.
"""

import math

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.motion import ConstantSpin, Slew, SpinUp
from flexdyn.kinematics.moving_axis import Precession
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.reduced.estimate import DYNAMIC_SHARE, FEWEST_MODES, chooser, dynamic_error, excitation, scene_speed
from flexdyn.models.registry import build_model

EX1 = "examples/weng1992_ex1.toml"
BLADE = "benchmarks/scenes/steel_blade_gravity.toml"
SPIN_TERMS = ("centrifugal_r0", "centrifugal_d", "coriolis")


@pytest.mark.parametrize("motion, end, speed", [
    (SpinUp(6.0, 15.0), 20.0, 6.0),  # the steady rate after the spin-up
    (SpinUp(6.0, 15.0), 7.5, 3.0),  # halfway up: Eq. 68 gives omega_s / 2 at T_s / 2
    (SpinUp(-4.0, 1.0), 2.0, -4.0),  # signed
    (Slew(0.6, 5.0, (0.0, 1.0, 1.0)), 12.0, 2 * 0.6 / 5.0),  # the slew's peak rate 2 theta / T at T / 2
    (Precession(5.0, (0, 0, 1), (0, 1, 0), 0.5, 1.0, 1.0), 3.5, 5.0),  # the spin about the spin axis
])
def test_the_scene_speed_is_the_largest_rate_about_the_spin_axis(motion, end, speed):
    assert scene_speed(motion, end, SPIN_TERMS) == pytest.approx(speed, rel=1e-6)


def test_no_speed_without_the_centrifugal_terms_or_a_run_length():
    assert scene_speed(SpinUp(6.0, 15.0), 20.0, ("coriolis", "elastic")) == 0.0
    assert scene_speed(SpinUp(6.0, 15.0), None, SPIN_TERMS) == 0.0


def _solid(overrides):
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", *overrides])
    return scene, build_model(scene, "solid", build_motion(scene))


@pytest.mark.parametrize("overrides, rate", [
    # Eq. 68: w' = (W / T)(1 - cos 2 pi t / T), w'' = (W / T)(2 pi / T) sin: max w'' / max w' = pi / T
    (["motion.spinup_time=15.0"], math.pi / 15.0),
    # a constant spin drives nothing that varies, unless an inertial load turns in the body: then its rate
    (['motion.kind="constant"', "motion.omega=3.0"], 0.0),
    (['motion.kind="constant"', "motion.omega=3.0", "loads.gravity=[0.0, 0.0, -9.81]"], 0.0),  # along the axis
    (['motion.kind="constant"', "motion.omega=3.0", "loads.gravity=[0.0, -9.81, 0.0]"], 3.0),
])
def test_the_excitation_of_the_rate_laws(overrides, rate):
    _, solid = _solid(overrides)
    assert excitation(solid, 20.0) == pytest.approx(rate, rel=1e-3, abs=1e-9)


def test_the_modes_are_the_fewest_within_the_tolerance():
    """The rule by hand on the frequencies 1, 2, ..., 12 rad/s (w_e = 0.5, derivatives "static"): the quadratic
    term (2 w_1 / w_(m+1))^2 = 4 / (m + 1)^2 falls to 0.1 * 0.05 = 5e-3 at m + 1 >= 28.3; the load term
    (0.5 / (m + 1))^4 at m + 1 >= 2.7.  Over 12 frequencies none reaches it: the most, 11; with
    tolerance 1.0 (share 0.1): 4 / (m + 1)^2 <= 0.1 from m + 1 = 7, so 6 modes; never fewer than 4."""
    w = np.arange(1.0, 13.0)
    assert dynamic_error(0.5, w[:6], w[6], "static") == pytest.approx(4 / 49)
    assert dynamic_error(0.5, w[:6], w[6], "loads") == pytest.approx((0.5 / 7) ** 4)
    assert chooser(0.5, 0.05, "static")(w) == 11
    assert chooser(0.5, 1.0, "static")(w) == 6
    assert chooser(0.5, 1e3, "static")(w) == FEWEST_MODES


def test_the_default_basis_is_at_the_scene_speed_with_the_modes_chosen():
    """Example 1 by default: the reference state is the steady spin at 6 rad/s (the steady state among the
    vectors) and the modes are chosen; reduced.speed = 0 and reduced.modes still take the basis at rest
    with the modes given."""
    scene, solid = _solid([])
    model = build_model(scene, "reduced", build_motion(scene))
    assert model.recipe["speed"] == 6.0 and "steady" in model.basis.kinds
    modes = model.recipe["modes"]
    assert modes >= FEWEST_MODES and modes == model.basis.kinds.count("mode") == len(model.basis.frequencies)
    assert model.basis.next_frequency > model.basis.frequencies[-1]
    rest = build_model(scene.replace(**{"reduced.speed": 0.0, "reduced.modes": 3}), "reduced", build_motion(scene))
    assert rest.recipe["speed"] == 0.0 and "steady" not in rest.basis.kinds and rest.recipe["modes"] == 3


def test_the_run_reports_its_estimate_and_warns_above_the_tolerance():
    """summary.json's reduction.estimate after the run (the recorded states sampled), and the warning when
    it exceeds reduced.tolerance; none below it."""
    overrides = ["solid.elements=2", "time.end=2.0", "time.step=0.02", "output.plot=false", "reduced.modes=2"]
    runs = {tol: flexdyn.run(flexdyn.load_scene(EX1, overrides=[*overrides, f"reduced.tolerance={tol}"]),
                             model="reduced", progress=False) for tol in (1e-9, 10.0)}
    estimate = runs[10.0].summary["reduction"]["estimate"]
    assert estimate["samples"] >= 8 and 0 < estimate["residual"] <= estimate["error"] < 10.0
    assert estimate["error"] == max(estimate["residual"], estimate["dynamic"] / DYNAMIC_SHARE)
    assert set(estimate["probes"]) == {"tip"} and len(estimate["probes"]["tip"]) == 3
    assert not any("may be off" in w for w in runs[10.0].summary["warnings"])
    warned = [w for w in runs[1e-9].summary["warnings"] if "may be off" in w]
    assert warned and "reduced.tolerance" in warned[0] and "may be off" in runs[1e-9].summary["message"]


@pytest.mark.slow
def test_a_first_scene_by_default_is_within_five_percent_of_the_full_solid():
    """The steel blade a new user wrote (benchmarks/scenes/steel_blade_gravity.toml: spun up to 20 rad/s in
    2 s, gravity along the axis, 10 hex2 elements, 540 unknowns), every [reduced] key at its default: each
    tip component's history within 3.5 % of its peak on the full solid (measured: u 0.41 %, v 2.83 %, w 0.53 %,
    6 modes at 20 rad/s), and the run does not warn; the former defaults (4 modes at rest) are off by 71 % of
    the in-plane peak, and the run warns (its estimate: 6.3 %, the a-priori part)."""
    scene = flexdyn.load_scene(BLADE, overrides=["output.plot=false"])
    full = flexdyn.run(scene, model="solid", progress=False).probes["tip"]
    peaks = np.abs(full).max(axis=0)
    reduced = flexdyn.run(scene, model="reduced", progress=False)
    assert reduced.summary["reduction"]["modes"] == 6 and reduced.summary["loop"] == "compiled"
    assert np.all(np.abs(reduced.probes["tip"] - full).max(axis=0) / peaks < 0.035)
    former = flexdyn.run(scene.replace(**{"reduced.modes": 4, "reduced.speed": 0.0}), model="reduced", progress=False)
    assert np.abs(former.probes["tip"] - full).max(axis=0)[1] / peaks[1] > 0.5
    assert not any("may be off" in w for w in reduced.summary["warnings"])
    assert any("may be off" in w for w in former.summary["warnings"])
