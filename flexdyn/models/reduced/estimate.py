"""The reduction error of a scene's reduced solid, estimated: the defaults a first scene runs with.

A basis (:mod:`flexdyn.models.reduced.basis`) holds the lowest ``m`` modes about the
reference state, the static responses to the run's loads and their second Krylov
vectors ``K^-1 M K^-1 f``, and the static derivatives.  Two estimates:

* **a priori, dynamic** (what chooses the modes): a load whose spectrum reaches ``w_e``
  (:func:`excitation`) has the response ``(K - w^2 M)^-1 f = x + w^2 K^-1 M x + w^4 (K^-1 M)^2 x
  + ...``.  With ``x`` and ``K^-1 M x`` in the basis, the first term left out is ``w^4 (K^-1 M)^2
  x``; on the M-orthogonal complement of the first ``m`` modes ``K^-1 M`` has norm at most
  ``1 / w_(m+1)^2``, so the part outside the basis is at most ``(w_e / w_(m+1))^4`` of ``x``
  (``(w_e / w_(m+1))^2`` without the load vectors, ``reduced.derivatives = "none"``).  The
  body's own quadratic forces (the membrane-bending coupling: a bending mode's foreshortening,
  its Coriolis force in the plane of rotation) oscillate at twice the lowest frequency ``w_1``;
  the basis holds their static responses (the static derivatives) but not their dynamic
  correction, so they leave ``(2 w_1 / w_(m+1))^2``.  The larger of the two is the estimate.
  Near an internal resonance (``2 w_1`` near another frequency: the steel blade of
  ``benchmarks/scenes/steel_blade_gravity.toml``, flap 26.6 rad/s and lag 54.2 rad/s at speed)
  the error is about ten times the estimate (measured: 0.26 of the in-plane peak at 4 modes, where it
  is 0.025), hence :data:`DYNAMIC_SHARE`;
* **a posteriori** (what the run reports, :class:`RunEstimate`): at :data:`SAMPLES` recorded
  states ``(t_k, q_k, q'_k)`` and the one farthest from rest, with the reduced model's own
  acceleration ``q''_k``, the expanded state ``u = Phi q`` leaves the full solid's residual
  ``r_k = R(t_k, Phi q_k, Phi q'_k, Phi q''_k)`` (``Phi^T r_k = 0``: what the reduction leaves
  out); the full solid's Newton correction ``e_k = K^-1 r_k`` (``K`` its tangent at the
  basis's reference state, one factorization) is the displacement left out.  That is the error
  of one state; a frequency error ``dw`` leaves the correction ``2 dw / w`` of an oscillation at
  ``w`` while its phase drifts by ``dw T`` over the run's length ``T``, so the correction is taken
  ``1 + w T / 2`` times, ``w`` the component's own rate (its peak velocity over its peak
  displacement).  Reported per probe, ``max_k |e_k(probe)| (1 + w T / 2)`` per body-frame
  component against that component's peak over the run (the measure of a history's drift), from
  the rows ``Y^T r_k`` (``Y = K^-T P^T``, :mod:`flexdyn.models.reduced.probe_rows`: a few
  constant arrays, which a saved model holds, so that the full solid is not assembled), and for a
  scene without probes over the field, ``max_k |e_k|_M / max |u|_M`` (the full corrections).  (The
  bound ``|M^-1 r_k|_M / w_(m+1)^2`` would need no factorization, but the residual of a solid lives in its stiff through-thickness
  directions, where it overstates the correction a thousandfold.)  It tracks the error but can
  understate it several-fold (``benchmarks/bench_reduced_defaults.py`` measures both);

``summary.json`` reports both (``reduction.estimate``) and their larger, the a-priori one taken
``1 / DYNAMIC_SHARE`` times (the amplification measured near an internal resonance); a run warns
when that exceeds ``reduced.tolerance``, and ``reduced.modes = 0`` (the default) takes the fewest
modes, from :data:`FEWEST_MODES`, whose a-priori estimate is within :data:`DYNAMIC_SHARE` of the
tolerance (:func:`chooser`), so that a default basis warns only from the run's residual or when
:data:`~flexdyn.models.reduced.basis.MAX_MODES` modes do not reach the tolerance.  The a-priori part
is conservative on a stiff body with small deflections (Example 1 on 4 modes about rest: 13 %
where it is off by 1.1e-4 of the peak).
"""

from functools import lru_cache

import numpy as np

from ...kinematics.motion import AxisSpin
from ...kinematics.moving_axis import spin_axis
from ...solvers.linear import factorize
from .probe_rows import ProbeRows, reference_tangent

__all__ = ["scene_speed", "excitation", "dynamic_error", "chooser", "RunEstimate", "FEWEST_MODES", "SAMPLES",
           "DYNAMIC_SHARE", "LARGEST", "SMALLEST"]

#: The fewest modes a chosen basis takes (the default before the choice: a floor, not a target).
FEWEST_MODES = 4
#: Recorded states the residual estimate samples, evenly spaced over the run (and the one farthest from rest).
SAMPLES = 8
#: Most unknowns of the full solid for which a run estimates its residual (one factorization of its tangent).
LARGEST = 50_000
#: Probe components whose peak is below this share of the probes' largest are not counted in ``error``.
SMALLEST = 0.01
#: Share of ``reduced.tolerance`` the a-priori estimate may take when the modes are chosen: the ten-fold
#: amplification measured near an internal resonance (module docstring).
DYNAMIC_SHARE = 0.1
#: Times sampled over a run for its speed (refined between the samples) and its excitation.
TIMES = 501


@lru_cache(maxsize=16)
def _rates(motion, end):
    """``(t, w, w')``: the frame's angular velocity and acceleration (body components) at :data:`TIMES` times
    (kept for the motion object and the end: a run asks for its fingerprint, its basis and its estimate)."""
    t = np.linspace(0.0, float(end), TIMES)
    return t, np.array([motion.omega(s) for s in t]), np.array([motion.omega_dot(s) for s in t])


def scene_speed(motion, end, terms):
    """The speed (rad/s) the basis is taken at when ``reduced.speed`` is not given: the rate about the
    motion's spin axis of largest magnitude over ``[0, end]`` (the end of a spin-up, a slew's peak),
    signed; 0 for a motion without a spin axis, without the centrifugal terms, or without a run length."""
    axis = spin_axis(motion)
    if axis is None or end is None or not set(terms) & {"centrifugal_r0", "centrifugal_d"}:
        return 0.0
    t, w, _ = _rates(motion, end)
    rate = w @ axis
    i = int(np.argmax(np.abs(rate)))
    if 0 < i < len(t) - 1:  # the peak between the samples
        from scipy.optimize import minimize_scalar  # here: scipy.optimize takes 0.3 s to import

        peak = minimize_scalar(lambda s: -abs(motion.omega(s) @ axis), bounds=(t[i - 1], t[i + 1]), method="bounded",
                               options={"xatol": 1e-10 * max(float(end), 1.0)})
        return float(motion.omega(peak.x) @ axis) if -peak.fun > abs(rate[i]) else float(rate[i])
    return float(rate[i])


def excitation(solid, end):
    """The highest angular frequency ``w_e`` (rad/s) of the loads the run puts on the body: the
    bandwidth of the frame's angular acceleration, ``max |w''| / max |w'|`` (pi / T_s for Eq. 68's
    spin-up over ``T_s``, the spin rate for a precession whose ``w`` turns in the body), and, when
    gravity, a dead load or the base's acceleration is not along a fixed spin axis, the largest spin
    rate (an inertial direction turns in the body at that rate)."""
    if end is None:
        return 0.0
    t, w, wd = _rates(solid.motion, end)
    size = np.linalg.norm(wd, axis=1).max()
    bandwidth = np.linalg.norm(np.gradient(wd, t, axis=0), axis=1).max() / size if size > 0 else 0.0
    inertial = [solid.gravity[None]] if "gravity" in solid.terms else []
    inertial += [] if solid.dead_load is None else [solid.dead_load]  # nodal forces, inertial components
    if "base_translation" in solid.terms:
        inertial += [np.array([solid.motion.origin(s)[2] for s in t[::25]])]
    F = np.concatenate(inertial) if inertial else np.zeros((0, 3))
    axis = solid.motion.axis if isinstance(solid.motion, AxisSpin) else None
    across = F if axis is None else np.cross(axis, F)
    turning = F.size > 0 and np.abs(across).max() > 1e-12 * np.abs(F).max()
    return float(max(bandwidth, np.linalg.norm(w, axis=1).max() if turning else 0.0))


def dynamic_error(excitation_rate, frequencies, next_frequency, derivatives):
    """The a-priori estimate of the module docstring: the larger of ``(w_e / w_(m+1))^4`` (the frame loads,
    with their Krylov vectors; squared without them) and, with the static derivatives,
    ``(2 w_1 / w_(m+1))^2`` (the quadratic forces of the lowest mode)."""
    if np.isinf(next_frequency):
        return 0.0
    if not next_frequency > 0:
        return np.inf
    loads = (excitation_rate / next_frequency) ** (2 if derivatives == "none" else 4)
    quadratic = 0.0
    if derivatives == "static" and len(frequencies):
        quadratic = (2.0 * abs(frequencies[0]) / next_frequency) ** 2
    return float(max(loads, quadratic))


def chooser(excitation_rate, tolerance, derivatives):
    """``modes(frequencies)`` for :func:`flexdyn.models.reduced.basis.build_basis`: the fewest modes, at
    least :data:`FEWEST_MODES`, whose :func:`dynamic_error` is within ``DYNAMIC_SHARE tolerance`` (all
    but the last of those given when none is)."""
    def choose(frequencies):
        for m in range(FEWEST_MODES, len(frequencies)):
            error = dynamic_error(excitation_rate, frequencies[:m], frequencies[m], derivatives)
            if error <= DYNAMIC_SHARE * tolerance:
                return m
        return len(frequencies) - 1
    return choose


class RunEstimate:
    """The a-posteriori estimate of a reduced run (module docstring), from the states it records.

    Parameters
    ----------
    model : ReducedModel
        The reduced model, with its ``solid``, ``basis`` and ``recipe``.
    excitation_rate : float
        ``w_e`` (rad/s) of the run (:func:`excitation`).
    tolerance : float
        ``reduced.tolerance``: the estimate above which the run warns.
    damping : (float, float), optional
        The full solid's Rayleigh ``(alpha, beta)`` (``damping.*``), which its residual holds.
    rows : flexdyn.models.reduced.probe_rows.ProbeRows, optional
        The probes' corrections without the full solid (a saved model's); made from it when needed.
    """

    def __init__(self, model, excitation_rate, tolerance, damping=(0.0, 0.0), rows=None):
        self.model, self.excitation_rate, self.tolerance = model, excitation_rate, tolerance
        self.damping, self.rows = damping, rows
        self.dynamic = dynamic_error(excitation_rate, model.basis.frequencies, model.basis.next_frequency,
                                     model.recipe["derivatives"])
        self._t, self._Q, self._V = [], [], []
        self._facts = None

    def observe(self, t, Q, V):
        """Keep the recorded states (the reduced coordinates: a few numbers a row)."""
        self._t.append(np.asarray(t, float))
        self._Q.append(np.asarray(Q, float))
        self._V.append(np.asarray(V, float))
        self._facts = None

    @property
    def observed(self):
        """Whether any state has been recorded."""
        return bool(self._t)

    def facts(self):
        """``reduction.estimate``: ``error``, the larger of ``residual`` and ``dynamic / DYNAMIC_SHARE``;
        ``residual``, the a-posteriori estimate (the largest of ``probes``, else ``field``); ``probes``
        (per probe, the estimated error of each body-frame component relative to its peak over the run);
        ``field`` (``max_k |K^-1 r_k|_M / max |u|_M``, a scene without probes: None with probes);
        ``dynamic`` (the a-priori estimate the modes are chosen by); ``tolerance``, ``excitation_rad_s``,
        ``next_frequency_rad_s``, ``samples``. The a-posteriori parts are None before any state is recorded or
        past :data:`LARGEST` unknowns."""
        if self._facts is None:
            self._facts = self._estimate()
        return self._facts

    def warning(self):
        """The sentence a run warns with when the estimate exceeds the tolerance, else None."""
        error = self.facts()["error"]
        if error is None or error <= self.tolerance:
            return None
        facts = self.facts()
        residual = "not evaluated" if facts["residual"] is None else f"{100 * facts['residual']:.2g} %"
        return (f"the reduced model may be off by {100 * error:.2g} % of a probe's peak (estimates: the full solid's "
                f"residual at {facts['samples']} recorded states {residual}, the first mode left out "
                f"{100 * facts['dynamic'] / DYNAMIC_SHARE:.2g} %; reduced.tolerance {100 * self.tolerance:g} %): "
                "take more modes (reduced.modes = 0 chooses them) or run the full solid")

    def _estimate(self):
        model, solid = self.model, self.model.solid
        facts = {"error": self.dynamic / DYNAMIC_SHARE, "residual": None, "probes": None, "field": None,
                 "dynamic": self.dynamic, "tolerance": self.tolerance, "excitation_rad_s": self.excitation_rate,
                 "next_frequency_rad_s": model.basis.next_frequency, "samples": 0}
        if not self._t or solid.ndof > LARGEST:
            return facts
        t, Q, V = np.concatenate(self._t), np.concatenate(self._Q), np.concatenate(self._V)
        samples = np.unique(np.r_[np.linspace(0, len(t) - 1, SAMPLES).round().astype(int),
                                  np.argmax(np.linalg.norm(Q, axis=1))])
        zero = np.zeros(model.ndof)
        A = [-np.linalg.solve(model.mass, model.evaluate(t[k], Q[k], V[k], zero, 0.0, 0.0, 0.0, False)[0])
             if "relative_inertia" in model.terms else zero for k in samples]  # the reduced model's own accelerations
        facts["samples"] = len(samples)
        if not model.probe_names:  # the field's norm: the full corrections
            z = np.zeros(solid.ndof)
            lu = factorize(reference_tangent(model))
            M = solid.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1]
            corrections = [lu.solve(solid.residual(t[k], model.expand(Q[k]), model.expand(V[k]), model.expand(a)))
                           for k, a in zip(samples, A)]  # the full solid's Newton corrections
            largest = np.linalg.norm(Q, axis=1).max()
            field = max(float(np.sqrt(max(e @ (M @ e), 0.0))) for e in corrections) / largest if largest > 0 else 0.0
            facts.update(field=field, residual=field)
        else:  # the probes' corrections P K^-1 r, from the rows Y^T (flexdyn.models.reduced.probe_rows)
            if self.rows is None:
                self.rows = ProbeRows.of(model)
            peaks = np.abs(model.probe_history(Q)).max(axis=0)  # (n_probes, 3)
            rates = np.abs(model.probe_history(V)).max(axis=0)
            drift = 1.0 + 0.5 * (t[-1] - t[0]) * rates / np.where(peaks > 0, peaks, 1.0)
            off = np.abs(np.array([self.rows(model, t[k], Q[k], V[k], a, self.damping).reshape(-1, 3)
                                   for k, a in zip(samples, A)])).max(axis=0) * drift
            relative = np.where(peaks > 0, off / np.where(peaks > 0, peaks, 1.0), 0.0)
            counted = peaks >= SMALLEST * peaks.max() if peaks.max() > 0 else np.zeros_like(peaks, bool)
            facts["probes"] = {name: [float(x) for x in relative[i]] for i, name in enumerate(model.probe_names)}
            facts["residual"] = float(relative[counted].max()) if counted.any() else 0.0
        facts["error"] = max(facts["error"], facts["residual"])
        return facts
