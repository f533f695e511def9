"""Verification of the solid path in time: the Jacobi integral at constant spin, the
initial deflection, and Example 1 against the beam path.

* At constant spin the Jacobi integral ``T2 - T0 + U`` is conserved by the exact motion
  (Coriolis forces do no work).  The trapezoidal rule conserves quadratic invariants of
  linear systems exactly, so what it leaves is the Green-strain nonlinearity's O(h^2),
  bounded and without drift.
* Example 1 (spin-up to 6 rad/s) on a coarse solid against the converged beam path.
"""

import math

import numpy as np
import pytest
from scipy.sparse.linalg import eigsh, spsolve

import flexdyn
from flexdyn.solvers.integrator import Scheme, StepStats, initial_acceleration, integrate
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.solid.mesh import section

EX1 = "examples/weng1992_ex1.toml"

# A short, coarse Example 1 beam spinning at a constant rate: first mode ~99.4 rad/s,
# centrifugal stiffening and Coriolis coupling of bending and stretching both active.
SHORT = ["body.length=2.0", "probes.tip.s=2.0", "solid.elements=6", "motion.kind=constant",
         "motion.omega=30.0"]
OMEGA, AMPLITUDE = 30.0, 0.01  # rad/s; m of tip deflection (0.5 % of the span)


def static(model, f, q=None):
    """Newton on R(q) = f with v = a = 0 at t = 0; returns q and the tangent there."""
    z = np.zeros(model.ndof)
    q = z.copy() if q is None else q.copy()
    for _ in range(40):
        r, K = model.evaluate(0.0, q, z, z, 1.0, 0.0, 0.0)
        dq = spsolve(K.tocsc(), f - r)
        q += dq
        if np.abs(dq).max() <= 1e-12 * max(np.abs(q).max(), 1e-300):
            return q, model.evaluate(0.0, q, z, z, 1.0, 0.0, 0.0)[1].tocsc()
    raise AssertionError("static Newton did not converge")


def released_first_mode(model):
    """Initial deflection in the first mode about the spinning equilibrium.

    The model is held by the load ``f = w1^2 M phi1`` (phi1 the first mode of the
    tangent at the centrifugal equilibrium, scaled to AMPLITUDE at the tip) and released:
    the nonlinear static solution under f, zero velocity.  The initial acceleration is
    then ``-w1^2 phi1``, so only the first mode starts (a lateral deflection without the
    matching foreshortening, or a released tip load, starts the stiff axial and section
    modes, whose accelerations of 1e6 m/s^2 the trapezoidal predictor cannot follow).
    """
    z = np.zeros(model.ndof)
    q_eq, K = static(model, z)
    M = model.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1].tocsc()
    lam, X = eigsh(K, k=1, M=M, sigma=0.0, v0=np.ones(model.ndof))  # v0: reproducible
    phi = X[:, 0] * AMPLITUDE / model.probe(X[:, 0])[0][1]
    q0, _ = static(model, lam[0] * (M @ phi), q_eq + phi)
    return q_eq, q0, math.sqrt(lam[0]), M


def jacobi_history(steps_per_period, periods):
    scene = flexdyn.load_scene(EX1, overrides=SHORT)
    model = build_model(scene, "solid", build_motion(scene))
    q_eq, q0, w1, M = released_first_mode(model)
    period = 2 * math.pi / w1
    v0 = np.zeros(model.ndof)
    J, T2, tip = [model.jacobi_integral(q0, v0, OMEGA)], [0.0], [model.probe(q0)[0, 1]]
    stats = StepStats()
    for state in integrate(model, Scheme.newmark(), q0, v0, 0.0, periods * period,
                           period / steps_per_period, stats=stats):
        J.append(model.jacobi_integral(state.q, state.v, OMEGA))
        T2.append(0.5 * state.v @ (M @ state.v))
        tip.append(model.probe(state.q)[0, 1])
    return (np.array(J), np.array(T2), np.array(tip), model.jacobi_integral(q_eq, v0, OMEGA), w1,
            stats)


def test_jacobi_integral_bounded_at_constant_spin():
    """20 periods of the first mode at 20 steps per period (trapezoidal rule, default Newton).

    Measured (w1 = 99.45 rad/s, 98.49 without spin): the Jacobi integral's peak-to-peak
    variation is 1.09e-4 of the oscillation energy (the largest kinetic energy, 0.292 J), a
    periodic fluctuation at twice the mode's frequency; its means over each period of the
    mode move by at most 1.6e-7 of that energy in 20 periods; J(0) - J(equilibrium) equals
    the largest kinetic energy to 1.1e-5; the tip swings +-0.0100 m to the end (no numerical
    damping).  Bounds: variation 2.5e-4 (the measured O(h^2) value with room; leaving out
    the centrifugal term on d makes it 8.3e-2, and T2 + U without the centrifugal potential
    varies by 2.4e-2; Coriolis forces do no work, so their check is the tangent test's
    closed-form kron(M, 2 omega~) in test_solid_model.py); period means 2e-6
    (10 times the measured drift, 2 % of the fluctuation); energy balance 1e-3 (samples
    at the quarter periods meet the equilibrium crossings only as closely as the nonlinear
    frequency shift allows); amplitude 1e-3.
    """
    n, periods = 20, 20
    J, T2, tip, J_eq, w1, stats = jacobi_history(n, periods)
    assert stats.step_reductions == 0, stats.failures[:3]
    energy = T2.max()
    assert (J[0] - J_eq) / energy == pytest.approx(1.0, abs=1e-3)
    assert np.ptp(J) / energy < 2.5e-4
    means = J[1:].reshape(periods, n).mean(axis=1)
    assert np.abs(means - means[0]).max() / energy < 2e-6
    last = tip[-2 * n:]  # the last two periods
    assert last.max() == pytest.approx(AMPLITUDE, rel=1e-3)
    assert last.min() == pytest.approx(-AMPLITUDE, rel=1e-3)


def test_jacobi_integral_error_is_second_order():
    """The variation of the Jacobi integral over 10 periods at 20 and 40 steps per period:
    measured 1.09e-4 and 2.75e-5 of the oscillation energy, a ratio 3.97 (the trapezoidal
    rule's h^2; bound: between 3.2 and 4.8, i.e. observed order 1.7 to 2.3)."""
    variation = []
    for n in (20, 40):
        J, T2, *_ = jacobi_history(n, 10)
        variation.append(np.ptp(J) / T2.max())
    assert 3.2 < variation[0] / variation[1] < 4.8, variation


def test_initial_deflection_is_a_bending_state():
    """``initial_displacement("cantilever", a)`` is a bending state, as on the beam path.

    Energy (linear strain): the Euler-Bernoulli 3/2 EI a^2 / L^3; a static tip-load shape
    scaled to the same tip deflection has 1.018 times it on 20 hex2 elements (the full
    clamp's -1.8 % in compliance).  Sections shifted without turning (u_y = v(x), the
    first version) carried the shear energy 0.6 G A a^2 / L, 1.107e5 times the bending
    energy.  Bound: within 10 %.

    Initial acceleration (Green strain, a = 0.01 m, no spin): the nonlinear static
    equilibrium under the tip load that gives the deflection starts at 6.0 m/s^2 (the
    released load only); a linear bending field would start at 5.6e4 m/s^2 (its section
    rotation theta has Green strains theta^2 / 2 across the stiff section) and the shifted
    sections at 7.4e6 m/s^2.  Bound: 100 m/s^2.
    """
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=20", "motion.kind=none"])
    green = build_model(scene, "solid", build_motion(scene))
    linear = build_model(scene.replace("terms.strain=linear"), "solid", build_motion(scene))
    a, L = 0.1, scene.body.length
    q = linear.initial_displacement("cantilever", a)
    assert linear.probe(q)[0, 1] == pytest.approx(a, rel=1e-9)
    side, _, _ = section(scene)
    bending = 1.5 * scene.material.young * side**4 / 12 * a**2 / L**3
    energy = linear.strain_energy(q) / bending
    q = green.initial_displacement("cantilever", 0.01)
    z = np.zeros(green.ndof)
    acceleration = np.abs(initial_acceleration(green, 0.0, q, z)).max()
    assert energy == pytest.approx(1.0, rel=0.1) and acceleration < 100.0


# -- Example 1 on the solid path -----------------------------------------------------------

BEAM_PEAK = -0.5753  # m: Example 1's converged peak tip v on the beam path (benchmarks/ex1_convergence.py)


def ex1_peak(elements, clamp):
    scene = flexdyn.load_scene(EX1, overrides=[
        f"solid.elements={elements}", f"solid.clamp={clamp}", "time.step=0.02", "time.end=8.0",
        "output.plot=false"])
    result = flexdyn.run(scene, model="solid")
    assert result.status == "ok"
    v = result.probes["tip"][:, 1]
    i = int(np.argmin(v))
    return v[i], result.t[i]


@pytest.mark.slow
def test_example1_peak_sliding_clamp():
    """Peak tip v of the spin-up (the lag, near t = 6.7 s) with the sliding clamp, 8 and 16
    hex2 elements, step 0.02 s (the step error is 3e-5 m at 8 elements).

    Measured: -0.5595 m (-2.75 %) and -0.5712 m (-0.72 %) against the beam's -0.5753 m, an
    error ratio of 3.8 (32 and 64 elements: -0.5731, -0.5736; limit about -0.5738, 0.26 %
    below the beam: the solid has exact finite rotations, the beam's Eq. 67 moderate ones,
    and at this deflection the elastica lies 0.33 % below the moderate-rotation value, see
    test_cantilever_large_deflection_elastica).  Bounds: below the beam in magnitude, within
    3.5 % and 1 %, ratio above 2.5.
    """
    peaks = [ex1_peak(n, "sliding") for n in (8, 16)]
    errors = np.array([p / BEAM_PEAK - 1 for p, _ in peaks])
    assert all(6.6 < t < 6.85 for _, t in peaks)
    assert np.all(errors < 0)
    assert errors[0] > -0.035 and errors[1] > -0.01
    assert errors[0] / errors[1] > 2.5


@pytest.mark.slow
def test_example1_peak_full_clamp():
    """The same with the full clamp: the clamp's Poisson constraint adds a first-order error.

    Measured: -0.5338 m (-7.2 %) and -0.5563 m (-3.3 %) at 8 and 16 elements, ratio 2.2.
    Bounds: below the beam in magnitude, ratio 1.6 to 2.8 (order 0.7 to 1.5), within 8 % and
    4 %.
    """
    peaks = np.array([ex1_peak(n, "full")[0] for n in (8, 16)])
    errors = peaks / BEAM_PEAK - 1
    assert np.all(errors < 0)
    assert errors[0] > -0.08 and errors[1] > -0.04
    assert 1.6 < errors[0] / errors[1] < 2.8
