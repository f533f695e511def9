"""The reduced solid on the compiled time loop (flexdyn.models.reduced.kernels) against the Python loop.

The Python loop (``run(..., compiled=False)``: ``ReducedModel.evaluate`` with
flexdyn.solvers.integrator and flexdyn.solvers.newton) is the readable oracle,
itself verified against the full solid in test_reduced.py; the compiled loop
must give the same history to round-off and the same counts, on Example 1's
spin-up (omega and omega' both varying), at a constant spin about a tilted axis,
and when the state check fails; the runs it cannot compile say why.
"""

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.reduced import ReducedModel
from flexdyn.models.protocol import VectorSpaceDefaults
from flexdyn.models.registry import build_model

from helpers import assert_same_runs, on_both_loops

SCENE = "examples/weng1992_ex1.toml"
SMALL = ["solid.elements=4", "output.plot=false"]  #: Example 1's reduced model on 4 hex2 elements


def both(overrides):
    """The reduced runs of Example 1 with ``overrides`` on the compiled loop and on the Python loop."""
    return on_both_loops(flexdyn.load_scene(SCENE, overrides=[*SMALL, *overrides]), model="reduced")


def assert_same(compiled, python):
    assert_same_runs(compiled, python, 1e-11 * np.abs(python.probes["tip"]).max())


@pytest.mark.parametrize("kind, quadrature", [("newmark", "exact"), ("energy", "exact"), ("hht", "ecsw")])
def test_example1_same_history(kind, quadrature):
    """The first 3 s of Example 1's spin-up on the reduced model (17 coordinates), three integrators,
    the exact tensors and ECSW's."""
    compiled, python = both(["time.end=3.0", "time.step=0.01", f'integrator.kind="{kind}"',
                             f'reduced.quadrature="{quadrature}"'])
    assert compiled.summary["status"] == "ok" and compiled.summary["steps"] == 300
    assert_same(compiled, python)


def test_constant_spin_about_a_tilted_axis():
    """ConstantSpin about a tilted axis (every component of omega), generalized-alpha, a deflected start."""
    compiled, python = both(['motion.kind="constant"', "motion.omega=3.0", "motion.axis=[0.3, -0.2, 1.0]",
                             "time.end=0.5", 'integrator.kind="generalized-alpha"', 'initial.shape="cantilever"',
                             "initial.amplitude=0.2"])
    assert compiled.summary["status"] == "ok"
    assert_same(compiled, python)


@pytest.mark.parametrize("motion", [["time.end=1.0"], ['motion.kind="constant"', "motion.omega=2.0",
                                                      "motion.axis=[0.3, -0.2, 1.0]", "time.end=0.5"]])
def test_dead_load_same_history(motion):
    """A tip force fixed in inertial space (loads.frame = "inertial") on Example 1's spin-up and on a constant
    spin about a tilted axis: the compiled loop turns it by the angle as the Python loop by A(t)."""
    overrides = ["loads.tip_force=[0.0, 2.0, 0.5]", 'loads.frame="inertial"', "time.step=0.01", *motion]
    scene = flexdyn.load_scene(SCENE, overrides=[*SMALL, *overrides])
    assert not isinstance(build_model(scene, "reduced", build_motion(scene)).compiled_kernel(), str)
    compiled, python = both(overrides)
    assert compiled.summary["status"] == "ok" and compiled.summary["loop"] == "compiled"
    assert_same(compiled, python)


@pytest.mark.parametrize("load", [["loads.gravity=[0.0, -9.81, 3.0]"], ["motion.base_acceleration=[0.3, 0.2, -0.4]"],
                                  ["loads.gravity=[0.0, 0.0, -9.81]", "motion.base_acceleration=[0.1, 0.0, 0.0]",
                                   "loads.tip_force=[0.0, 2.0, 0.5]", 'loads.frame="inertial"']])
def test_gravity_and_base_acceleration_same_history(load):
    """Gravity and a constant base acceleration (inertial, so turning in the body frame as a dead load does),
    alone and with a dead tip force, on Example 1's spin-up: the compiled loop as the Python loop."""
    overrides = [*load, "time.end=1.0", "time.step=0.01"]
    compiled, python = both(overrides)
    assert compiled.summary["status"] == "ok" and compiled.summary["loop"] == "compiled"
    assert python.summary["loop"].startswith("python")
    assert_same(compiled, python)


def test_a_failed_state_check_fails_at_the_same_step(monkeypatch):
    """When ``check_state`` fires (here from t = 0.505 s on, a stand-in for an inverted element), the
    compiled loop fails at the step the Python loop fails at, with its message, counts and history."""
    def check(model, t, q):
        return f"inadmissible at t = {t:.6g} s" if t > 0.5 else None

    monkeypatch.setattr(ReducedModel, "check_state", check)
    monkeypatch.setattr(ReducedModel, "first_inadmissible", VectorSpaceDefaults.first_inadmissible)
    compiled, python = both(["time.end=1.0", "time.step=0.005"])
    assert compiled.summary["status"] == "failed"
    assert compiled.summary["message"].startswith("inadmissible at t = 0.505 s")
    assert_same(compiled, python)
    assert compiled.final_state.t == python.final_state.t == pytest.approx(0.505)
    q_compiled, q_python = compiled.final_state.q, python.final_state.q
    assert np.abs(q_compiled - q_python).max() < 1e-11 * np.abs(q_python).max()


def test_first_inadmissible_is_the_full_solids_inverted_element():
    """The block check of the compiled loop (the gradient bound over all rows, then ``det F`` where the
    bound proves nothing) finds the first state at which the full solid, on the expanded field
    ``Phi q``, reports an element turned inside out (``SolidModel.check_state``)."""
    scene = flexdyn.load_scene(SCENE, overrides=SMALL)
    model = build_model(scene, "reduced", build_motion(scene))
    direction = np.random.default_rng(3).standard_normal(model.ndof)
    direction /= np.abs(direction) @ model._gradient_norms  # the bound is 1 at unit amplitude
    amplitudes = np.linspace(0.0, 20.0, 401)
    t, Q = amplitudes / 10.0, amplitudes[:, None] * direction
    full = [i for i in range(len(Q)) if model.solid.check_state(t[i], model.expand(Q[i]))]
    assert full and full[0] > 10  # admissible at first (bound < 0.5 up to row 10), inverted later
    i, message = model.first_inadmissible(t, Q)
    assert i == full[0] and "inside out" in message
    assert model.first_inadmissible(t[:i], Q[:i]) is None


@pytest.mark.parametrize("overrides, reason", [
    (['motion.kind="slew"', "motion.slew_angle=1.0"], "the motion Slew has no compiled form"),
    (["base.kind=\"harmonic\"", "base.amplitude=[0.01, 0.0, 0.0]", "base.frequency=[2.0, 0.0, 0.0]"],
     "base motion HarmonicBase has no compiled form"),
])
def test_fallback_reasons(overrides, reason):
    """What the kernel does not compile runs on the Python loop, and the model says why."""
    scene = flexdyn.load_scene(SCENE, overrides=[*SMALL, *overrides])
    model = build_model(scene, "reduced", build_motion(scene))
    assert reason in model.compiled_kernel()
