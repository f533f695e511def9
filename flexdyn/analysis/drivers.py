"""Drivers that integrate one model and record the histories its checks need.

:func:`simulate_hub` follows a hub's angle, rate, torque and energy balance
(:mod:`flexdyn.models.hub`); :func:`simulate_rigid` a rigid body's attitude,
momenta and energy (:mod:`flexdyn.models.rigid`).  A scene's run is
:func:`flexdyn.analysis.simulate.run`.
"""

import numpy as np

from ..solvers.integrator import Scheme, integrate

__all__ = ["simulate_hub", "simulate_rigid"]


def simulate_hub(model, scheme, t_end, step, q0=None, tolerance=1e-10):
    """Integrate a hub model (:class:`flexdyn.models.hub.HubBeamModel`); histories of the hub and the energy balance.

    Returns
    -------
    dict
        ``t``, ``theta`` (rad), ``omega`` (rad/s), ``torque`` (N m), ``probes``
        (n, n_probes, 3 body-frame displacements, m), ``energy`` (J, kinetic plus
        elastic), ``work`` (J, of the hub torque and the body-fixed loads, by the
        trapezoidal rule on the step's end points, the quadrature of the trapezoidal scheme),
        ``angular_momentum`` (N m s, about the axis).
    """
    q0 = np.zeros(model.ndof) if q0 is None else np.asarray(q0, dtype=float)
    v0 = model.initial_velocity()
    out = {key: [] for key in ("t", "theta", "omega", "torque", "probes", "energy", "work", "angular_momentum")}
    power = []

    def record(t, q, v):
        tau = model.torque(t, q[-1], v[-1])[0]
        power.append(tau * v[-1] + model.load_power(q, v))
        work = out["work"][-1] + 0.5 * (t - out["t"][-1]) * (power[-1] + power[-2]) if out["t"] else 0.0
        values = (t, q[-1], v[-1], tau, model.probe(q), model.energy(q, v), work, model.angular_momentum(q, v))
        for key, value in zip(out, values):
            out[key].append(value)

    record(0.0, q0, v0)
    for state in integrate(model, scheme, q0, v0, 0.0, t_end, step, tolerance):
        record(state.t, state.q, state.v)
    return {key: np.array(value) for key, value in out.items()}


def simulate_rigid(body, velocity, t_end, step, scheme=None, tolerance=1e-12, every=1):
    """Integrate a rigid body from rest position with the given initial speeds; sampled histories.

    Parameters
    ----------
    body : flexdyn.models.rigid.RigidBody
        The body, at its initial attitude and position (its reference moves as it runs).
    velocity : array_like
        Initial speeds ``(r_G', omega)``, or ``omega`` when pinned.
    t_end, step : float
        End time and step (s).
    scheme : flexdyn.solvers.integrator.Scheme, optional
        Default: the trapezoidal rule (Newmark beta = 1/4, gamma = 1/2).
    every : int
        Keep every n-th step.

    Returns
    -------
    dict
        ``t`` (n,), ``attitude`` (n, 3, 3), ``omega`` (n, 3) body angular
        velocity, ``energy`` (n,) kinetic plus potential, ``momentum`` and
        ``angular_momentum`` (n, 3) inertial components (about the origin).
    """
    scheme = scheme or Scheme.newmark()
    q0, v0 = np.zeros(body.ndof), np.asarray(velocity, dtype=float)
    if not body.pinned:
        q0[:3] = body.position
    out = {key: [] for key in ("t", "attitude", "omega", "energy", "momentum", "angular_momentum")}

    def record(t, q, v):
        out["t"].append(t)
        out["attitude"].append(body.attitude(q))
        out["omega"].append(v[-3:].copy())
        out["energy"].append(body.kinetic_energy(q, v) + body.potential_energy(q))
        out["momentum"].append(body.linear_momentum(q, v))
        out["angular_momentum"].append(body.angular_momentum(q, v))

    record(0.0, q0, v0)
    for k, state in enumerate(integrate(body, scheme, q0, v0, 0.0, t_end, step, tolerance), start=1):
        if k % every == 0:
            record(state.t, state.q, state.v)
    return {key: np.array(value) for key, value in out.items()}
