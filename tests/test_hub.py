"""A hub with its own inertia and a torque law on the beam path (flexdyn.hub).

Checks: the coupled tangent against finite differences; the rigid limit of a
stiff beam under a constant torque against ``theta = tau t^2 / (2 J)``; the
energy balance (work of the hub torque = change of kinetic plus elastic
energy) and, torque-free, the conservation of energy and angular momentum, at
the trapezoidal rule's second order; the beam's response to the hub's own
speed history prescribed through the existing path; scenes and the example.
"""

import numpy as np
import pytest
from beam_helpers import AREA, E, G, INERTIA, KAPPA, RHO, span, table1_section
from helpers import assert_tangent
from test_examples import ROOT, load

import flexdyn
from flexdyn.kinematics import motion as motions
from flexdyn.models.beam.model import BeamModel, Section
from flexdyn.errors import SceneError
from flexdyn.analysis.drivers import simulate_hub
from flexdyn.models.hub import HubBeamModel
from flexdyn.models.torque import TorqueLaw
from flexdyn.solvers.integrator import Scheme, integrate

EX1 = motions.SpinUp(6.0, 15.0)
SCENE = ROOT / "examples" / "hub_torque_spinup.toml"


def hub_model(basis="modes", n=8, section=None, torque=None, hub_inertia=10.0, initial_speed=0.0, root=0.0,
              tip_force=(0.0, 0.0), line_load=(0.0, 0.0)):
    """Example 1's beam on a 10 kg m^2 hub; by default the PD law of hub_torque_spinup.toml."""
    frame = motions.ConstantSpin(initial_speed)
    frame.spinning = frame.accelerating = True
    beam = BeamModel(span(basis, n, 10.0), section or table1_section(), frame, root_offset=root,
                     probes={"tip": 10.0}, tip_force=tip_force, line_load=line_load)
    model = HubBeamModel(beam, hub_inertia, torque, initial_speed)
    if torque is None:
        model.torque = TorqueLaw("pd", reference=EX1, kp=1.6e4, kd=5e3, feedforward=hub_inertia + model.beam_inertia)
    return model


@pytest.mark.parametrize("basis", ["fe", "modes"])
def test_coupled_tangent_matches_finite_differences(basis):
    """Every block, the hub row and column included, at a deflected, moving state off the axis."""
    model = hub_model(basis, 4, root=0.5, tip_force=(30.0, -20.0), line_load=(2.0, 5.0))
    rng = np.random.default_rng(0)
    state = [0.01 * rng.normal(size=model.ndof) for _ in range(3)]
    state[0][-1], state[1][-1], state[2][-1] = 0.3, 3.0, 0.5
    assert_tangent(model, 2.0, state, 1e-5, slice(-1, None))


def test_stiff_beam_turns_like_a_rigid_body():
    """Constant torque on a beam 10^4 times stiffer: ``theta(5 s) = tau t^2 / (2 (J_hub + rho A L^3/3 + rho I L))``.

    Measured relative error 7.5e-3 with Table 1's stiffness (the beam lags
    behind the hub), 1.4e-5 at 100 times and 7.6e-7 at 10^4 times the stiffness.
    """
    stiff = Section(RHO, 1e4 * E, 1e4 * G, AREA, INERTIA, KAPPA)
    model = hub_model(n=6, section=stiff, torque=TorqueLaw("constant", 50.0))
    run = simulate_hub(model, Scheme.newmark(), 5.0, 0.005)
    rigid = 10.0 + RHO * AREA * 10.0 ** 3 / 3 + RHO * INERTIA * 10.0
    assert run["theta"][-1] == pytest.approx(50.0 * 5.0 ** 2 / (2 * rigid), rel=2e-6)


def test_energy_balance_of_the_torque_driven_spin_up():
    """``E(t) - E(0) = W(t)`` along the PD spin-up of Example 1, to second order in the step.

    Measured max |E - E(0) - W| = 1.33e-2 J and 3.32e-3 J at h = 0.02 and 0.01 s
    (E reaches 7383 J); the hub speed follows Eq. (68) within 2.8e-4 rad/s.
    """
    errors = []
    for step in (0.02, 0.01):
        run = simulate_hub(hub_model(), Scheme.newmark(), 20.0, step)
        errors.append(np.abs(run["energy"] - run["energy"][0] - run["work"]).max())
        reference = np.array([EX1.rate(t) for t in run["t"]])
        assert np.abs(run["omega"] - reference).max() < 5e-4
    assert errors[1] < 1e-6 * run["energy"].max()
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)


def test_torque_free_hub_conserves_energy_and_angular_momentum():
    """A hub spinning at 2 rad/s with no torque and the beam released from a 0.2 m tip deflection.

    The hub speed swings between 1.68 and 2.32 rad/s; energy and ``H`` drift by
    2.5e-5 and 1.2e-5 (h = 0.02), 6.4e-6 and 3.3e-6 (h = 0.01).
    """
    model = hub_model(n=6, torque=TorqueLaw("constant", 0.0), initial_speed=2.0)
    q0 = model.initial_displacement("cantilever", 0.2)
    drift = []
    for step in (0.02, 0.01):
        run = simulate_hub(model, Scheme.newmark(), 10.0, step, q0=q0)
        assert run["omega"].max() - run["omega"].min() > 0.5  # the beam really drives the hub
        drift.append([np.abs(x - x[0]).max() / x[0] for x in (run["energy"], run["angular_momentum"])])
    for coarse, fine in zip(*drift):
        assert fine < 1e-5
        assert coarse / fine == pytest.approx(4.0, rel=0.15)


def test_beam_rows_match_the_prescribed_path_with_the_hubs_speed_history():
    """The hub run's omega(t), splined and prescribed to a plain BeamModel, gives the same tip v (2e-7 m)."""
    from scipy.interpolate import CubicSpline

    run = simulate_hub(hub_model(), Scheme.newmark(), 20.0, 0.005)
    rate = CubicSpline(run["t"], run["omega"])
    beam = BeamModel(span("modes", 8, 10.0), table1_section(),
                     motions.CallableSpin(rate, rate.derivative(), rate.antiderivative()), probes={"tip": 10.0})
    zero = np.zeros(beam.ndof)
    tip = [0.0] + [beam.probe(s.q)[0, 1] for s in integrate(beam, Scheme.newmark(), zero, zero, 0.0, 20.0, 0.005)]
    assert np.abs(np.array(tip) - run["probes"][:, 0, 1]).max() < 1e-6


def test_scene_runs_through_the_common_entry_point(tmp_path):
    """``flexdyn.run`` on the scene: the tip as the hub run gives it, and ``rigid.csv`` with the hub's history:
    at 20 s the hub angle is Eq. (68)'s ``omega_s (T_s/2 + 5 s)`` = 75 rad to the PD law's lag."""
    result = flexdyn.run(flexdyn.load_scene(SCENE), out=tmp_path)
    assert result.status == "ok" and "hub" in result.summary["terms"]
    assert result.summary["dofs"] == hub_model().ndof
    assert np.abs(result.probes["tip"][:, 1]).max() == pytest.approx(0.5736, abs=2e-4)
    rigid = np.genfromtxt(tmp_path / "rigid.csv", delimiter=",", names=True)
    assert rigid.dtype.names == ("t", "theta", "omega", "torque", "energy")
    assert rigid["theta"][-1] == pytest.approx(75.0, abs=1e-4)
    assert rigid["torque"].max() == pytest.approx(329.9, abs=0.1)


@pytest.mark.parametrize("override, key", [
    (["loads.gravity=[0.0, -9.81, 0.0]"], "loads.gravity"),
    (["hub.torque=\"table\""], "hub.torque_table"),
    (["hub.torque=\"table\"", "hub.torque_table=\"missing.csv\""], "hub.torque_table"),
])
def test_bad_hub_scenes_name_the_key(override, key):
    with pytest.raises(SceneError) as error:
        flexdyn.run(flexdyn.load_scene(SCENE, override))
    assert error.value.key == key


def test_solid_path_refuses_a_torque_driven_hub():
    with pytest.raises(SceneError) as error:
        flexdyn.run(flexdyn.load_scene(SCENE), model="solid")
    assert error.value.key == "hub.torque"


def test_torque_table(tmp_path):
    """A table of a constant torque turns the hub as the constant law does."""
    table = tmp_path / "torque.csv"
    table.write_text("t,torque\n0,100\n5,100\n")
    overrides = ["time.end=2.0", "hub.torque=\"table\"", f"hub.torque_table=\"{table}\""]
    tabled = flexdyn.run(flexdyn.load_scene(SCENE, overrides))
    constant = flexdyn.run(flexdyn.load_scene(SCENE, overrides[:1] + ["hub.torque=\"constant\"", "hub.torque_value=100.0"]))
    assert np.abs(tabled.probes["tip"] - constant.probes["tip"]).max() < 1e-12
    assert np.abs(constant.probes["tip"][:, 1]).max() > 1e-3


def test_example_script(tmp_path):
    """Hub and prescribed peak tip v within 2 mm (the PD hub lags by 2e-4 rad), energy balance to 1e-6,
    peak torques 329.9 (PD) and 328.6 N m (prescribed: the constraint's reaction)."""
    summary = load("hub_spinup").main(["--out", str(tmp_path)])
    assert (tmp_path / "hub_spinup.png").stat().st_size > 10_000
    assert summary["peak_tip_v_hub"] == pytest.approx(summary["peak_tip_v_prescribed"], abs=2e-3)
    assert summary["max_angle_lag"] < 5e-4
    assert summary["energy_balance_max"] < 1e-6 * summary["energy_max"]
    assert summary["peak_torque"] == pytest.approx(summary["peak_torque_prescribed"], rel=0.01)


def test_modes_refuse_a_torque_driven_hub():
    """No silent answer: the steady state that modes linearize about is a prescribed spin."""
    from flexdyn.analysis.modes import modes

    with pytest.raises(SceneError) as error:
        modes(flexdyn.load_scene(SCENE), omegas="0:2:3")
    assert error.value.key == "hub.torque"


def test_numpy_form_of_the_hub_model_matches_the_compiled_kernel():
    """``BeamModel.evaluate_in_frame`` through numba and through the numpy oracle, at a hub state."""
    model = hub_model("fe", 4, root=0.5)
    rng = np.random.default_rng(0)
    state = [0.01 * rng.normal(size=model.ndof) for _ in range(3)]
    state[1][-1] = 3.0
    r1, J1 = model.evaluate(2.0, *state, 0.3, 0.2, 1.0)
    model.beam.compiled = False
    r2, J2 = model.evaluate(2.0, *state, 0.3, 0.2, 1.0)
    assert np.abs(r1 - r2).max() < 1e-13 * np.abs(r1).max()
    assert np.abs(J1 - J2).max() < 1e-13 * np.abs(J1).max()


def test_follower_loads_turn_a_stiff_beam_like_a_rigid_body_and_do_the_work():
    """A body-fixed tip force ``F_y = 20 N`` (a follower load, Eqs. 36, 39) and a 5 N/m line load on a
    free hub, root 0.5 m off the axis.  With the beam 10^4 times stiffer than Table 1's the moment
    ``F_y (R + L) + f_y ((R + L)^2 - R^2)/2`` turns it as a rigid body, ``theta = M t^2 / (2 J)``
    (to 1e-6 at 5 s).  With Table 1's beam, set vibrating by the suddenly applied loads, the work
    of the loads balances the energy: max |E - E(0) - W| = 5.1e-3 J and 1.06e-3 J at h = 0.01 and
    0.005 s (of 6216 J; 3.5e-2 J at 0.02 s: the under-resolved vibration converges faster than h^2)."""
    root, L, F, f = 0.5, 10.0, 20.0, 5.0
    loads = {"tip_force": (0.0, F), "line_load": (0.0, f), "root": root, "torque": TorqueLaw("constant", 0.0)}
    stiff = Section(RHO, 1e4 * E, 1e4 * G, AREA, INERTIA, KAPPA)
    run = simulate_hub(hub_model(n=6, section=stiff, **loads), Scheme.newmark(), 5.0, 0.005)
    J = 10.0 + RHO * AREA * ((root + L) ** 3 - root ** 3) / 3 + RHO * INERTIA * L
    moment = F * (root + L) + f * ((root + L) ** 2 - root ** 2) / 2
    assert run["theta"][-1] == pytest.approx(moment * 5.0 ** 2 / (2 * J), rel=1e-5)
    errors = []
    for step in (0.01, 0.005):
        run = simulate_hub(hub_model(n=6, **loads), Scheme.newmark(), 5.0, step)
        errors.append(np.abs(run["energy"] - run["energy"][0] - run["work"]).max())
    assert errors[1] < 3e-7 * run["energy"].max()
    assert errors[0] / errors[1] > 3.5
