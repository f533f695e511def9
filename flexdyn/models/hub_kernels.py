"""Compiled kernel of the hub model (numba): the beam's rows of Eq. (67) at the hub's rate, then the hub row.

The kernel of :class:`flexdyn.models.hub.HubBeamModel` for the compiled time
loop (:data:`flexdyn.solvers.kernel.KERNEL`); the readable form is
``HubBeamModel.evaluate``, which the tests compare it with.
"""

import numpy as np

from .beam import kernels as beam_kernels
from ..solvers.kernel import KERNEL

__all__ = ["evaluate", "pack", "CONSTANT", "TABLE", "PD"]

#: Torque laws (:class:`flexdyn.models.hub.TorqueLaw`) in the packed arrays.
CONSTANT, TABLE, PD = 0, 1, 2


def _torque(t, theta, w, data, start, kind, size):
    """``(tau, dtau/dtheta, dtau/dw)`` of the torque law packed at ``data[start:]``."""
    if kind == CONSTANT:
        return data[start], 0.0, 0.0
    if kind == TABLE:
        return np.interp(t, data[start:start + size], data[start + size:start + 2 * size]), 0.0, 0.0
    kp, kd, feedforward = data[start], data[start + 1], data[start + 2]
    reference = data[start + 3:start + 6]
    rate, acceleration = spin(reference, t)
    return feedforward * acceleration + kd * (rate - w) + kp * (angle(reference, t) - theta), -kp, -kd


def _evaluate(t, q, v, a, cq, cv, ca, data, header, r, J):
    """Residual and combined tangent of ``HubBeamModel.evaluate``; ``header[11:]`` locates the hub's arrays."""
    nb = header[0]
    w, wd = v[nb], a[nb]
    qe, ve, ae = q[:nb], v[:nb], a[:nb]
    rb, Jb = np.empty(nb), np.empty((nb, nb))
    beam_spin(w, wd, qe, ve, ae, cq, cv, ca, data, header, rb, Jb)
    M = data[header[4]:header[4] + 5 * nb * nb].reshape((5, nb, nb))  # K, S, E, mass, G (beam.kernels)
    loads = data[header[5]:header[5] + 3 * nb].reshape((3, nb))  # e, c, Q
    start = header[11]
    inertia0, moment = data[start], data[start + 1]
    arm = data[start + 2:start + 2 + nb]
    tau, dtau_dtheta, dtau_dw = _torque(t, q[nb], w, data, start + 2 + nb, header[12], header[13])
    Sq, g = np.zeros(nb), loads[0].copy()  # S q, g = e + E q
    Sv, Eta, Gv = np.zeros(nb), np.zeros(nb), np.zeros(nb)  # S v, E^T a, G v
    for i in range(nb):
        for j in range(nb):
            Sq[i] += M[1, i, j] * qe[j]
            g[i] += M[2, i, j] * qe[j]
            Sv[i] += M[1, i, j] * ve[j]
            Eta[i] += M[2, j, i] * ae[j]
            Gv[i] += M[4, i, j] * ve[j]
    p = loads[1] + Sq  # c + S q
    c_q, qSq, pv, ga, armq = 0.0, 0.0, 0.0, 0.0, 0.0
    for i in range(nb):
        c_q += loads[1, i] * qe[i]
        qSq += qe[i] * Sq[i]
        pv += p[i] * ve[i]
        ga += g[i] * ae[i]
        armq += arm[i] * qe[i]
    for i in range(nb):
        r[i] = rb[i]
        for j in range(nb):
            J[i, j] = Jb[i, j]
        J[i, nb] = cv * (Gv[i] - 2.0 * w * p[i]) + ca * g[i]
        J[nb, i] = cq * (2.0 * wd * p[i] + 2.0 * w * Sv[i] + Eta[i] - arm[i]) + cv * 2.0 * w * p[i] + ca * g[i]
    inertia = inertia0 + 2.0 * c_q + qSq  # HubBeamModel.axis_inertia
    r[nb] = wd * inertia + 2.0 * w * pv + ga - tau - moment - armq
    J[nb, nb] = -cq * dtau_dtheta + cv * (2.0 * pv - dtau_dw) + ca * inertia


def pack(beam_packed, inertia, moment, arm, torque):
    """``(data, header)`` of :func:`_evaluate`: the beam's arrays (:func:`flexdyn.models.beam.kernels.pack`),
    then ``J_hub + J_0``, the loads' moment ``moment + arm . q`` and the torque law ``torque``, a pair
    ``(kind, values)``: ``(CONSTANT, [tau])``, ``(TABLE, [times..., torques...])`` or
    ``(PD, [kp, kd, J_ff, *reference spin parameters])``."""
    data, header = beam_kernels.pack(beam_packed, np.zeros(3))
    kind, values = torque
    size = len(values) // 2 if kind == TABLE else 0
    hub = np.concatenate([[inertia, moment], arm, values]).astype(float)
    return (np.concatenate([data, hub]),
            np.concatenate([header, [data.size, kind, size]]).astype(np.int64))


if beam_kernels.available:
    from ..kinematics.compiled import angle, spin

    beam_spin = beam_kernels.evaluate_spin
    _torque = beam_kernels.njit(cache=True, nogil=True)(_torque)
    evaluate = beam_kernels.njit(KERNEL, cache=True, nogil=True)(_evaluate)
else:
    evaluate = None
