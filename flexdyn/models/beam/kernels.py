"""Compiled kernel of the beam residual and tangent (numba), for small systems.

With a few dozen coordinates a step costs microseconds of arithmetic and tens
of microseconds of Python and numpy call overhead, so the beam path evaluates
Eq. (67) in one compiled call.  The readable numpy form,
``BeamModel.evaluate_reference``, is the oracle the tests compare this kernel
with.
"""

import numpy as np

from ..protocol import BEAM_FRAME

try:
    from numba import njit
except ImportError:  # the numpy path of BeamModel serves without numba
    njit = None

__all__ = ["available", "beam_arrays", "evaluate", "evaluate_packed", "evaluate_spin", "pack", "largest_displacements"]

available = njit is not None


def _evaluate(q, v, a, w, wd, cq, cv, ca, matrices, loads, nu, Du, Dv, wEA, r, J):
    """Residual ``r`` and tangent ``J`` of Eq. (67), written in place.

    ``matrices``: linear stiffness, centrifugal softening, Euler stiffness, mass,
    gyroscopic, and a sixth, the structural damping ``C`` (:mod:`flexdyn.models.damping`), when the run
    is damped; ``loads``: Euler, centrifugal and applied load vectors.  The
    coordinates are ordered ``u`` (the first ``nu``) then ``v_b, v_s``; ``Du``
    and ``Dv`` map those blocks to ``u'`` and ``v'`` at the quadrature points;
    ``nu = -1`` means no axial nonlinearity (linear strain).  With ``cq = cv = ca = 0``
    the residual alone: ``J`` is left as it is.
    """
    n = q.size
    w2 = w * w
    tangent = cq != 0.0 or cv != 0.0 or ca != 0.0
    for i in range(n):
        ri = wd * loads[0, i] - w2 * loads[1, i] - loads[2, i]
        if tangent:
            for j in range(n):
                kij = matrices[0, i, j] - w2 * matrices[1, i, j] + wd * matrices[2, i, j]
                ri += kij * q[j] + matrices[3, i, j] * a[j] + w * matrices[4, i, j] * v[j]
                J[i, j] = cq * kij + cv * w * matrices[4, i, j] + ca * matrices[3, i, j]
        else:
            for j in range(n):
                kij = matrices[0, i, j] - w2 * matrices[1, i, j] + wd * matrices[2, i, j]
                ri += kij * q[j] + matrices[3, i, j] * a[j] + w * matrices[4, i, j] * v[j]
        r[i] = ri
    if matrices.shape[0] > 5:  # damped: r += C v, J += cv C
        for i in range(n):
            ri = 0.0
            for j in range(n):
                ri += matrices[5, i, j] * v[j]
                if tangent:
                    J[i, j] += cv * matrices[5, i, j]
            r[i] += ri
    if nu < 0:
        return
    nq, nv = Du.shape[0], Dv.shape[1]
    for g in range(nq):  # explicit loops: BLAS calls cost more than the arithmetic at this size
        du = 0.0
        for j in range(nu):
            du += Du[g, j] * q[j]
        dv = 0.0
        for j in range(nv):
            dv += Dv[g, j] * q[nu + j]
        stretch = 1.0 + du
        force = wEA[g] * (du + 0.5 * du * du + 0.5 * dv * dv)
        c11 = cq * (wEA[g] * stretch * stretch + force)
        c12 = cq * wEA[g] * stretch * dv
        c22 = cq * (wEA[g] * dv * dv + force)
        if not tangent:
            for i in range(nu):
                r[i] += Du[g, i] * force * stretch
            for i in range(nv):
                r[nu + i] += Dv[g, i] * force * dv
            continue
        for i in range(nu):
            bi = Du[g, i]
            r[i] += bi * force * stretch
            for j in range(nu):
                J[i, j] += bi * c11 * Du[g, j]
            for j in range(nv):
                J[i, nu + j] += bi * c12 * Dv[g, j]
        for i in range(nv):
            bi = Dv[g, i]
            r[nu + i] += bi * force * dv
            for j in range(nu):
                J[nu + i, j] += bi * c12 * Du[g, j]
            for j in range(nv):
                J[nu + i, nu + j] += bi * c22 * Dv[g, j]


#: Compiled at import (or loaded from numba's cache) so that runs time only their own work.
_SIGNATURE = ("void(float64[::1], float64[::1], float64[::1], float64, float64, float64, float64, float64, "
              "float64[:, :, ::1], float64[:, ::1], int64, float64[:, ::1], float64[:, ::1], "
              "float64[::1], float64[::1], float64[:, ::1])")
evaluate = njit(_SIGNATURE, cache=True, nogil=True)(_evaluate) if available else None


def _evaluate_packed(t, q, v, a, cq, cv, ca, data, header, r, J):
    """:func:`_evaluate` at time ``t`` with its arrays and the spin law packed by :func:`pack`.

    The signature of a kernel the compiled time loop calls
    (:data:`flexdyn.solvers.kernel.KERNEL`).
    """
    law = data[header[9]:header[9] + 3]
    w, wd = spin(law, t)
    evaluate_spin(w, wd, q, v, a, cq, cv, ca, data, header, r, J)
    if header[10] >= 0:
        _add_frame_load(angle(law, t), data[header[10]:], r)


def _add_frame_load(theta, frame, r):
    """``r += rho A (A r_G'' - A g)`` in-plane (``BeamModel.frame_acceleration``) at the frame angle ``theta``.

    ``frame``: the rotation axis, the origin's acceleration and gravity (inertial, zero when their
    term is off) and the two rows of ``BeamModel._translation``.
    """
    n = r.size
    A = attitude(frame[0:3], theta)
    e = A @ frame[3:6] - A @ frame[6:9]
    for i in range(n):
        r[i] += e[0] * frame[9 + i] + e[1] * frame[9 + n + i]


def _evaluate_spin(w, wd, q, v, a, cq, cv, ca, data, header, r, J):
    """:func:`_evaluate` at the frame rate ``w`` and its rate ``wd`` with the arrays packed by :func:`pack`
    (what a hub whose speed is a coordinate calls)."""
    n, nq, nu, ndu = header[0], header[1], header[2], header[3]
    count = (header[5] - header[4]) // (n * n)  # 5, or 6 with the damping
    matrices = data[header[4]:header[4] + count * n * n].reshape((count, n, n))
    loads = data[header[5]:header[5] + 3 * n].reshape((3, n))
    Du = data[header[6]:header[6] + nq * ndu].reshape((nq, ndu))
    Dv = data[header[7]:header[7] + nq * (n - ndu)].reshape((nq, n - ndu))
    wEA = data[header[8]:header[8] + nq]
    evaluate(q, v, a, w, wd, cq, cv, ca, matrices, loads, nu, Du, Dv, wEA, r, J)


def pack(packed, spin_parameters, frame=None):
    """``(data, header)`` of :func:`_evaluate_packed`: the arrays of ``BeamModel._packed``, the
    spin law (:meth:`flexdyn.kinematics.motion.AxisSpin.spin_parameters`) and the frame loads
    (``frame`` of :func:`_add_frame_load`, None without them) in one float array."""
    matrices, loads, nu, Du, Dv, wEA = packed
    frame = np.zeros(0) if frame is None else np.asarray(frame, dtype=float)
    parts = [matrices, loads, Du, Dv, wEA, spin_parameters, frame]
    offsets = list(np.cumsum([0] + [p.size for p in parts[:-1]]))
    if not frame.size:
        offsets[-1] = -1
    header = np.array([matrices.shape[1], Du.shape[0], nu, Du.shape[1], *offsets], dtype=np.int64)
    return np.concatenate([np.ravel(p) for p in parts]).astype(float), header


def _largest_displacements(Q, D, out):
    """``out[k]``: the largest ``|d|`` over the points of ``d = D Q[k]``, ``D`` holding the ``x`` rows
    of all points, then their ``y`` rows (``BeamModel.max_displacement`` for each row of ``Q``)."""
    points = D.shape[0] // 2
    for k in range(Q.shape[0]):
        largest = 0.0
        for g in range(points):
            dx, dy = 0.0, 0.0
            for j in range(Q.shape[1]):
                dx += D[g, j] * Q[k, j]
                dy += D[points + g, j] * Q[k, j]
            largest = max(largest, dx * dx + dy * dy)
        out[k] = np.sqrt(largest)


if available:
    from ...kinematics.compiled import angle, attitude, spin
    from ...solvers.kernel import KERNEL

    evaluate_spin = njit("void(float64, float64, float64[::1], float64[::1], float64[::1], float64, float64, "
                         "float64, float64[::1], int64[::1], float64[::1], float64[:, ::1])",
                         cache=True, nogil=True)(_evaluate_spin)
    _add_frame_load = njit("void(float64, float64[::1], float64[::1])", cache=True, nogil=True)(_add_frame_load)
    evaluate_packed = njit(KERNEL, cache=True, nogil=True)(_evaluate_packed)
    largest_displacements = njit("void(float64[:, :], float64[:, ::1], float64[::1])", cache=True,
                                 nogil=True)(_largest_displacements)
else:
    evaluate_packed = evaluate_spin = largest_displacements = None


def beam_arrays(packed, translation, mass, first_moment, inertia, load_resultant, load_moment):
    """``(BEAM_FRAME, data, header)`` of a planar beam (:func:`_beam`): its kernel's arrays
    (:func:`flexdyn.models.beam.kernels.pack` of ``BeamModel._packed``), the translation rows ``B`` (2, n),
    ``m``, ``s0`` (body x, y), ``J_0`` and the loads' resultant (2) and moment ``(c, d)`` about ``z``."""
    data, header = pack(packed, np.zeros(3))
    moment, arm = load_moment
    extra = [np.ravel(translation), [mass, first_moment[0], first_moment[1], inertia, *load_resultant, moment], arm]
    offsets = [data.size, data.size + extra[0].size, data.size + extra[0].size + 7]
    return (BEAM_FRAME, np.concatenate([data, *[np.asarray(x, dtype=float).ravel() for x in extra]]),
            np.concatenate([header, offsets]).astype(np.int64))
