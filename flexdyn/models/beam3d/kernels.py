"""Compiled kernels of the 3D beam (numba): its residual, tangent and accept on packed arrays.

The arithmetic of :meth:`flexdyn.models.beam3d.Beam3DModel.element_residuals` (the readable numpy
form, the oracle the tests compare these kernels with) written as loops over the elements and
their quadrature points.  The residual takes real arithmetic; the tangent is the complex-step
derivative of each element's residual (Squire & Trapp 1998), the element coordinates perturbed by
``i h`` one at a time: exact to round-off for any ``cq dR/dq + cv dR/dv + ca dR/da``.  The same
element function serves both (numba compiles it for float and for complex arguments).

Everything a kernel reads is one float array ``data`` with the index array ``header``
(:func:`pack`): the element's shape functions and quadrature, the undeformed line, the sections at
each quadrature point (a 6x6 stiffness ``C`` and a 6x6 mass matrix ``M`` per point, section frame:
``M[0, 0]`` the mass per length, ``M[3:, 3:]`` the mass moments about the mass centre, ``centre`` the
mass centre's offset ``c`` from the line), the loads, the frame terms' switches, the motion's rate law,
and the sections' reference attitudes and strains of the last accepted step, which :func:`accept`
moves in place.  The model keeps its own reference arrays as
views of ``data``, so that both time loops move the one state.

- :func:`evaluate_frame`: the residual and tangent in a frame state given (angular velocity, its
  rate, the origin's acceleration less gravity, and the turn of dead loads);
- :func:`evaluate_packed`: the same at a time ``t``, the frame from the motion's compiled rate
  law (the kernel of the compiled time loop, :data:`flexdyn.solvers.kernel.KERNEL`);
- :func:`accept`: :meth:`Beam3DModel.accept` (:data:`flexdyn.solvers.kernel.ACCEPT`).
"""

import numpy as np

try:
    from numba import njit
except ImportError:  # the numpy form serves without numba
    njit = None

__all__ = ["available", "pack", "moving", "evaluate_frame", "evaluate_packed", "accept", "STEP", "FRAME_SIZE"]

available = njit is not None
SERIES_BELOW = 1e-2  # as flexdyn.models.beam3d.so3
STEP = 1e-30  #: the complex step (any size below ~1e-20 gives the derivative to round-off)
FRAME_SIZE = 18  #: a frame state of evaluate_frame: omega, omega', base (body components), dead-load turn (3x3)

#: The arrays of ``data``, in order (:func:`pack`).
ARRAYS = ("N", "dN", "w", "dr0", "r0", "C", "M", "ref", "gamma_ref", "kappa_ref", "nodes_ref", "probe_ref",
          "probe_N", "line_weights", "loads", "switches", "gravity", "law", "axis", "path", "centre")
#: ``header``: sizes, flags, the arrays' offsets in ``data``, then the connectivity and the probes' elements.
NE, K, NQ, NN, NP, ELASTIC, RELATIVE, ROTARY, APPLIED, DEAD, GRAVITY, ATTITUDE, OFFSET, OFFSETS = range(14)
CONNECTIVITY = OFFSETS + len(ARRAYS)
_N, _DN, _W, _DR0, _R0, _C, _M, _REF, _GAMMA, _KAPPA, _NODES, _PROBES, _PROBE_N, _LINE, _LOADS, _SWITCHES, \
    _G, _LAW, _AXIS, _PATH, _CENTRE = range(len(ARRAYS))


def pack(arrays, connectivity, probe_elements, flags):
    """``(data, header, views)``: the float arrays ``arrays`` (a dict of :data:`ARRAYS`) in one array, the
    header of their sizes, ``flags`` (the dict of ``elastic, relative, rotary, applied, dead, gravity,
    attitude, offset``: booleans; ``offset``: the mass centre off the line) and offsets, and the views of
    ``data`` shaped as the arrays given."""
    parts = [np.ascontiguousarray(arrays[name], dtype=float) for name in ARRAYS]
    offsets = np.cumsum([0] + [p.size for p in parts[:-1]])
    data = np.concatenate([p.ravel() for p in parts])
    ne, k = connectivity.shape
    header = np.array([ne, k, parts[0].shape[0], parts[13].size, len(probe_elements),
                       *(int(bool(flags[f])) for f in ("elastic", "relative", "rotary", "applied", "dead",
                                                        "gravity", "attitude", "offset")),
                       *offsets, *np.ravel(connectivity), *np.ravel(probe_elements)], dtype=np.int64)
    views = {name: data[o:o + p.size].reshape(p.shape) for name, o, p in zip(ARRAYS, offsets, parts)}
    return data, header, views


def moving(header):
    """The slice of ``data`` that :func:`accept` moves: the reference attitudes and strains of the quadrature
    points, the nodes' and the probes' attitudes (``ref`` to ``probe_ref`` of :data:`ARRAYS`, consecutive)."""
    return slice(int(header[OFFSETS + _REF]), int(header[OFFSETS + _PROBE_N]))


def _coefficients(x):
    """``(sin p / p, (1 - cos p) / p^2, (p - sin p) / p^3)``, ``p^2 = x`` real or complex (so3.coefficients)."""
    if abs(x) < SERIES_BELOW:
        x2 = x * x
        return (1.0 - x / 6.0 + x2 / 120.0 - x2 * x / 5040.0 + x2 * x2 / 362880.0,
                0.5 - x / 24.0 + x2 / 720.0 - x2 * x / 40320.0 + x2 * x2 / 3628800.0,
                1.0 / 6.0 - x / 120.0 + x2 / 5040.0 - x2 * x / 362880.0 + x2 * x2 / 39916800.0)
    p = np.sqrt(x)
    s = np.sin(p)
    return s / p, (1.0 - np.cos(p)) / x, (p - s) / (x * p)


def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


def _maps(th, step, T):
    """``exp(theta) - I`` and ``T(theta)`` of one rotation vector (real or complex), written into ``step`` and
    ``T``: ``a K + b K^2`` and ``I - b K + d K^2`` with ``K = theta~``, ``K^2 = theta theta^T - x I``."""
    x = th[0] * th[0] + th[1] * th[1] + th[2] * th[2]
    a, b, d = _coefficients(x)
    for i in range(3):
        for j in range(3):
            K2 = th[i] * th[j] - (x if i == j else 0.0)
            step[i, j] = b * K2
            T[i, j] = (1.0 if i == j else 0.0) + d * K2
    step[0, 1] -= a * th[2]
    step[0, 2] += a * th[1]
    step[1, 2] -= a * th[0]
    step[1, 0] += a * th[2]
    step[2, 0] -= a * th[1]
    step[2, 1] += a * th[0]
    T[0, 1] += b * th[2]
    T[0, 2] -= b * th[1]
    T[1, 2] += b * th[0]
    T[1, 0] -= b * th[2]
    T[2, 0] += b * th[1]
    T[2, 1] -= b * th[0]


def _element(Qe, Ve, Ae, N, dN, w, ref, gamma_ref, kappa_ref, dr0, r0, C, M, centre, coriolis, on_d, on_r0, base, W,
             Wd, elastic, relative, rotary, offset, out, vec, mat, six):
    """The residual (k, 6) of one element (coordinates (k, 6)) added into ``out``: real, or complex for a
    complex step.  ``C, M`` (nq, 6, 6): the sections at the quadrature points, ``centre`` (nq, 3) their mass
    centres (read with ``offset``); ``vec`` (18, 3), ``mat`` (5, 3, 3) and ``six`` (2, 6): scratch of the
    arguments' type."""
    nq, k = N.shape
    u, du, th, dth, ud, udd, om, al = vec[0], vec[1], vec[2], vec[3], vec[4], vec[5], vec[6], vec[7]
    r1, n, m, rn, f, moment, tmp, tmp2 = vec[8], vec[9], vec[10], vec[11], vec[12], vec[13], vec[14], vec[15]
    Lc, Lcf = vec[16], vec[17]
    T, step, Lam, JL, J = mat[0], mat[1], mat[2], mat[3], mat[4]
    strain, F = six[0], six[1]
    for g in range(nq):
        for c in range(3):
            u[c] = du[c] = th[c] = dth[c] = ud[c] = udd[c] = om[c] = al[c] = 0.0
        for j in range(k):
            Nj, dNj = N[g, j], dN[g, j]
            for c in range(3):
                u[c] += Nj * Qe[j, c]
                du[c] += dNj * Qe[j, c]
                th[c] += Nj * Qe[j, 3 + c]
                dth[c] += dNj * Qe[j, 3 + c]
                ud[c] += Nj * Ve[j, c]
                udd[c] += Nj * Ae[j, c]
                om[c] += Nj * Ve[j, 3 + c]
                al[c] += Nj * Ae[j, 3 + c]
        _maps(th, step, T)  # exp(theta) - I and T(theta)
        R = ref[g]
        for i in range(3):
            for j in range(3):
                Lam[i, j] = R[i, j] + step[i, 0] * R[0, j] + step[i, 1] * R[1, j] + step[i, 2] * R[2, j]
        wg = w[g]
        for c in range(3):
            r1[c] = dr0[g, c] + du[c]
        if elastic:
            for c in range(3):  # du + (exp(theta) - I)^T r1, and T(theta) theta'
                tmp[c] = du[c] + step[0, c] * r1[0] + step[1, c] * r1[1] + step[2, c] * r1[2]
                tmp2[c] = T[c, 0] * dth[0] + T[c, 1] * dth[1] + T[c, 2] * dth[2]
            for c in range(3):
                strain[c] = gamma_ref[g, c] + R[0, c] * tmp[0] + R[1, c] * tmp[1] + R[2, c] * tmp[2]
                strain[3 + c] = kappa_ref[g, c] + R[0, c] * tmp2[0] + R[1, c] * tmp2[1] + R[2, c] * tmp2[2]
            Cg = C[g]
            for i in range(6):
                F[i] = 0.0
                for j in range(6):
                    F[i] += Cg[i, j] * strain[j]
            for c in range(3):
                n[c] = Lam[c, 0] * F[0] + Lam[c, 1] * F[1] + Lam[c, 2] * F[2]
                m[c] = Lam[c, 0] * F[3] + Lam[c, 1] * F[4] + Lam[c, 2] * F[5]
            _cross(r1, n, rn)
            for j in range(k):
                Nj, dNj = wg * N[g, j], wg * dN[g, j]
                for c in range(3):
                    out[j, c] += dNj * n[c]
                    out[j, 3 + c] += dNj * m[c] - Nj * rn[c]
        mass = M[g, 0, 0]
        for c in range(3):
            f[c] = base[c]
            if relative:
                f[c] += udd[c]
            for j in range(3):
                f[c] += on_d[c, j] * u[j] + coriolis[c, j] * ud[j] + on_r0[c, j] * r0[g, j]
        if offset:  # the mass centre x + Lambda c: its acceleration's further terms, and the moment Lambda c x m f
            for c in range(3):
                Lc[c] = Lam[c, 0] * centre[g, 0] + Lam[c, 1] * centre[g, 1] + Lam[c, 2] * centre[g, 2]
            _cross(om, Lc, tmp)
            for c in range(3):
                for j in range(3):
                    f[c] += on_d[c, j] * Lc[j] + coriolis[c, j] * tmp[j]
            if relative:
                _cross(om, tmp, tmp2)
                _cross(al, Lc, tmp)
                for c in range(3):
                    f[c] += tmp[c] + tmp2[c]
            _cross(Lc, f, Lcf)
        if rotary:
            for i in range(3):
                for j in range(3):
                    JL[i, j] = Lam[i, 0] * M[g, 3, 3 + j] + Lam[i, 1] * M[g, 4, 3 + j] + Lam[i, 2] * M[g, 5, 3 + j]
            for i in range(3):
                for j in range(3):
                    J[i, j] = JL[i, 0] * Lam[j, 0] + JL[i, 1] * Lam[j, 1] + JL[i, 2] * Lam[j, 2]
            _cross(W, om, tmp)
            for c in range(3):
                tmp[c] += Wd[c] + al[c]
                tmp2[c] = W[c] + om[c]
            for c in range(3):
                moment[c] = J[c, 0] * tmp[0] + J[c, 1] * tmp[1] + J[c, 2] * tmp[2]
                rn[c] = J[c, 0] * tmp2[0] + J[c, 1] * tmp2[1] + J[c, 2] * tmp2[2]
            _cross(tmp2, rn, tmp)
            for c in range(3):
                moment[c] += tmp[c]
        for j in range(k):
            Nj = wg * N[g, j]
            for c in range(3):
                out[j, c] += Nj * mass * f[c]
                if rotary:
                    out[j, 3 + c] += Nj * moment[c]
                if offset:
                    out[j, 3 + c] += Nj * mass * Lcf[c]


def _nodal(theta, R, J, cq, tangent, r):
    """``R_theta,j = T(theta_j) R_phi,j`` of the free nodes into ``r`` (n, 6); with ``tangent``, the rows of
    ``J`` (n, 6, ndof) turned likewise and ``cq d(T(theta_j) R_phi,j) / d theta_j`` added (complex step)."""
    n = theta.shape[0]
    h = STEP
    th, step, T = np.empty(3), np.empty((3, 3)), np.empty((3, 3))
    thc, stepc, Tc = np.empty(3, np.complex128), np.empty((3, 3), np.complex128), np.empty((3, 3), np.complex128)
    rows = np.zeros((3, J.shape[2]))
    for node in range(n):
        for c in range(3):
            th[c] = theta[node, c]
        _maps(th, step, T)
        for c in range(3):
            r[node, c] = R[node, c]
            r[node, 3 + c] = T[c, 0] * R[node, 3] + T[c, 1] * R[node, 4] + T[c, 2] * R[node, 5]
        if not tangent:
            continue
        for c in range(3):
            for col in range(J.shape[2]):
                rows[c, col] = T[c, 0] * J[node, 3, col] + T[c, 1] * J[node, 4, col] + T[c, 2] * J[node, 5, col]
        for c in range(3):
            for col in range(J.shape[2]):
                J[node, 3 + c, col] = rows[c, col]
        if cq != 0.0:
            for d in range(3):
                for c in range(3):
                    thc[c] = th[c]
                thc[d] += 1j * h
                _maps(thc, stepc, Tc)
                for c in range(3):
                    change = (Tc[c, 0] * R[node, 3] + Tc[c, 1] * R[node, 4] + Tc[c, 2] * R[node, 5]).imag / h
                    J[node, 3 + c, 6 * node + 3 + d] += cq * change


def _turn(theta, frames):
    """``frames[i] <- exp(theta_i) frames[i]`` (n, 3, 3) in place."""
    th, step, T, new = np.zeros(3), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    for i in range(theta.shape[0]):
        for c in range(3):
            th[c] = theta[i, c]
        _maps(th, step, T)
        R = frames[i]
        for a in range(3):
            for b in range(3):
                new[a, b] = R[a, b] + step[a, 0] * R[0, b] + step[a, 1] * R[1, b] + step[a, 2] * R[2, b]
        for a in range(3):
            for b in range(3):
                R[a, b] = new[a, b]


def _array(data, header, which, shape):
    """The array ``which`` (an index of :data:`ARRAYS`) of ``data``, shaped."""
    start = header[OFFSETS + which]
    size = 1
    for s in shape:
        size *= s
    return data[start:start + size].reshape(shape)


def _skew(x, out):
    out[0, 0] = out[1, 1] = out[2, 2] = 0.0
    out[0, 1], out[0, 2], out[1, 2] = -x[2], x[1], -x[0]
    out[1, 0], out[2, 0], out[2, 1] = x[2], -x[1], x[0]


def _evaluate_frame(frame, q, v, a, cq, cv, ca, data, header, r, J):
    """Residual ``r`` (ndof,) and, unless ``cq = cv = ca = 0``, tangent ``J`` (ndof, ndof) in the frame state
    ``frame`` (:data:`FRAME_SIZE`: omega, omega', the ``base`` of :meth:`Beam3DModel.frame_factors` (the
    origin's ``A r_G''`` less ``A g``, body components, as the switches keep them), the (3, 3) turn of
    the dead loads, row by row)."""
    ne, k, nq, nn, ndof = header[NE], header[K], header[NQ], header[NN], q.size
    tangent = cq != 0.0 or cv != 0.0 or ca != 0.0
    N, dN = _array(data, header, _N, (nq, k)), _array(data, header, _DN, (nq, k))
    w = _array(data, header, _W, (ne, nq))
    dr0, r0 = _array(data, header, _DR0, (ne, nq, 3)), _array(data, header, _R0, (ne, nq, 3))
    C, M = _array(data, header, _C, (ne, nq, 6, 6)), _array(data, header, _M, (ne, nq, 6, 6))
    centre = _array(data, header, _CENTRE, (ne, nq, 3))
    ref = _array(data, header, _REF, (ne, nq, 3, 3))
    gamma_ref, kappa_ref = _array(data, header, _GAMMA, (ne, nq, 3)), _array(data, header, _KAPPA, (ne, nq, 3))
    line, loads = _array(data, header, _LINE, (nn,)), _array(data, header, _LOADS, (3, 3))
    c = _array(data, header, _SWITCHES, (6,))
    elastic, relative, rotary = header[ELASTIC] != 0, header[RELATIVE] != 0, header[ROTARY] != 0
    offset = header[OFFSET] != 0
    W, Wd, base, turn = frame[0:3], frame[3:6], frame[6:9], frame[9:18].reshape((3, 3))
    coriolis, on_d, on_r0 = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    _skew(W, coriolis)  # [W~], then [W~]^2 = W W^T - |W|^2 I and [W'~]
    _skew(Wd, on_r0)
    square = W[0] * W[0] + W[1] * W[1] + W[2] * W[2]
    for i in range(3):
        for j in range(3):
            S2 = W[i] * W[j] - (square if i == j else 0.0)
            on_d[i, j] = c[1] * S2 + c[2] * on_r0[i, j]
            on_r0[i, j] = c[3] * S2 + c[4] * on_r0[i, j]
            coriolis[i, j] *= 2.0 * c[0]
    # the element residuals, real, and with a tangent their complex-step derivatives
    R = np.zeros((nn, 6))
    if tangent:
        for i in range(ndof):
            for j in range(ndof):
                J[i, j] = 0.0
    Qe, Ve, Ae, out = np.empty((k, 6)), np.empty((k, 6)), np.empty((k, 6)), np.empty((k, 6))
    vec, mat, six = np.empty((18, 3)), np.empty((5, 3, 3)), np.empty((2, 6))
    complex_size = k if tangent else 0  # the complex step's scratch
    Qc, Vc = np.empty((complex_size, 6), np.complex128), np.empty((complex_size, 6), np.complex128)
    Ac, outc = np.empty((complex_size, 6), np.complex128), np.empty((complex_size, 6), np.complex128)
    vecc, matc = np.empty((18, 3), np.complex128), np.empty((5, 3, 3), np.complex128)
    sixc, Wc, Wdc = np.empty((2, 6), np.complex128), np.empty(3, np.complex128), np.empty(3, np.complex128)
    for i in range(3):
        Wc[i], Wdc[i] = W[i], Wd[i]
    conn = header[CONNECTIVITY:CONNECTIVITY + ne * k].reshape((ne, k))
    h = STEP
    for e in range(ne):
        for j in range(k):
            node = conn[e, j]
            for i in range(6):
                x = 6 * (node - 1) + i
                Qe[j, i] = q[x] if node > 0 else 0.0
                Ve[j, i] = v[x] if node > 0 else 0.0
                Ae[j, i] = a[x] if node > 0 else 0.0
        out[:, :] = 0.0
        _element(Qe, Ve, Ae, N, dN, w[e], ref[e], gamma_ref[e], kappa_ref[e], dr0[e], r0[e], C[e], M[e], centre[e],
                 coriolis, on_d, on_r0, base, W, Wd, elastic, relative, rotary, offset, out, vec, mat, six)
        for j in range(k):
            for i in range(6):
                R[conn[e, j], i] += out[j, i]
        if not tangent:
            continue
        for j in range(k):
            for i in range(6):
                Qc[j, i], Vc[j, i], Ac[j, i] = Qe[j, i], Ve[j, i], Ae[j, i]
        for jd in range(1 if conn[e, 0] == 0 else 0, k):  # the directions of the free nodes
            col0 = 6 * (conn[e, jd] - 1)
            for cd in range(6):
                Qc[jd, cd] += 1j * h * cq
                Vc[jd, cd] += 1j * h * cv
                Ac[jd, cd] += 1j * h * ca
                outc[:, :] = 0.0
                _element(Qc, Vc, Ac, N, dN, w[e], ref[e], gamma_ref[e], kappa_ref[e], dr0[e], r0[e], C[e], M[e],
                         centre[e], coriolis, on_d, on_r0, base, Wc, Wdc, elastic, relative, rotary, offset, outc,
                         vecc, matc, sixc)
                for j in range(k):
                    node = conn[e, j]
                    if node > 0:
                        for i in range(6):
                            J[6 * (node - 1) + i, col0 + cd] += outc[j, i].imag / h
                Qc[jd, cd], Vc[jd, cd], Ac[jd, cd] = Qe[jd, cd], Ve[jd, cd], Ae[jd, cd]
    # the applied loads, body components (dead ones turned by the attitude)
    if header[APPLIED] != 0:
        for i in range(3):
            line_load = turn[i, 0] * loads[0, 0] + turn[i, 1] * loads[0, 1] + turn[i, 2] * loads[0, 2]
            for node in range(nn):
                R[node, i] -= line[node] * line_load
            R[nn - 1, i] -= turn[i, 0] * loads[1, 0] + turn[i, 1] * loads[1, 1] + turn[i, 2] * loads[1, 2]
            R[nn - 1, 3 + i] -= turn[i, 0] * loads[2, 0] + turn[i, 1] * loads[2, 1] + turn[i, 2] * loads[2, 2]
    rows = J.reshape((nn - 1, 6, ndof)) if tangent else np.zeros((0, 6, 0))
    _nodal(q.reshape((nn - 1, 6))[:, 3:], R[1:], rows, cq, tangent, r.reshape((nn - 1, 6)))


def _evaluate_packed(t, q, v, a, cq, cv, ca, data, header, r, J):
    """:func:`_evaluate_frame` at time ``t``: the frame of the motion's rate law about its fixed axis
    (:func:`flexdyn.kinematics.compiled.spin`), the origin's constant acceleration and gravity turned into
    body components by the attitude; the signature :data:`flexdyn.solvers.kernel.KERNEL`."""
    law, axis = _array(data, header, _LAW, (3,)), _array(data, header, _AXIS, (3,))
    path, gravity = _array(data, header, _PATH, (3,)), _array(data, header, _G, (3,))
    c = _array(data, header, _SWITCHES, (6,))
    rate, acceleration = spin(law, t)
    frame = np.zeros(FRAME_SIZE)
    A = attitude(axis, angle(law, t)) if header[ATTITUDE] != 0 else np.eye(3)
    for i in range(3):
        frame[i] = rate * axis[i]
        frame[3 + i] = acceleration * axis[i]
        frame[6 + i] = c[5] * (A[i, 0] * path[0] + A[i, 1] * path[1] + A[i, 2] * path[2])
        if header[GRAVITY] != 0:
            frame[6 + i] -= A[i, 0] * gravity[0] + A[i, 1] * gravity[1] + A[i, 2] * gravity[2]
        for j in range(3):
            frame[9 + 3 * i + j] = A[i, j] if header[DEAD] != 0 else (1.0 if i == j else 0.0)
    evaluate_frame(frame, q, v, a, cq, cv, ca, data, header, r, J)


def _advance(theta, N, dN, ref, gamma_ref, kappa_ref, dr0):
    """:meth:`Beam3DModel.accept` at the quadrature points: with the step's element rotations ``theta``
    (ne, k, 3), ``kappa_ref += Lambda_n^T T theta'``, ``gamma_ref += Lambda_n^T (exp(theta) - I)^T r0'``
    and ``Lambda_n <- exp(theta) Lambda_n``, in place."""
    ne, k, _ = theta.shape
    nq = N.shape[0]
    th, dth, step, T, new = np.zeros(3), np.zeros(3), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3))
    spatial = np.zeros(3)
    turned = np.zeros(3)
    for e in range(ne):
        for g in range(nq):
            for c in range(3):
                th[c] = 0.0
                dth[c] = 0.0
                for j in range(k):
                    th[c] += N[g, j] * theta[e, j, c]
                    dth[c] += dN[g, j] * theta[e, j, c]
            _maps(th, step, T)
            R = ref[e, g]
            for c in range(3):
                spatial[c] = T[c, 0] * dth[0] + T[c, 1] * dth[1] + T[c, 2] * dth[2]
                turned[c] = step[0, c] * dr0[e, g, 0] + step[1, c] * dr0[e, g, 1] + step[2, c] * dr0[e, g, 2]
            for c in range(3):
                kappa_ref[e, g, c] += R[0, c] * spatial[0] + R[1, c] * spatial[1] + R[2, c] * spatial[2]
                gamma_ref[e, g, c] += R[0, c] * turned[0] + R[1, c] * turned[1] + R[2, c] * turned[2]
            for i in range(3):
                for j in range(3):
                    new[i, j] = R[i, j] + step[i, 0] * R[0, j] + step[i, 1] * R[1, j] + step[i, 2] * R[2, j]
            for i in range(3):
                for j in range(3):
                    R[i, j] = new[i, j]


def _accept(q, data, header):
    """Move the reference attitudes of ``data`` by the step's rotations ``exp(theta)`` (quadrature points with
    their strains, nodes, probes) and zero ``theta`` in ``q``: the signature :data:`flexdyn.solvers.kernel.ACCEPT`."""
    ne, k, nq, nn, n_probes = header[NE], header[K], header[NQ], header[NN], header[NP]
    conn = header[CONNECTIVITY:CONNECTIVITY + ne * k].reshape((ne, k))
    probe_elements = header[CONNECTIVITY + ne * k:CONNECTIVITY + ne * k + n_probes]
    theta = np.zeros((nn, 3))
    for node in range(1, nn):
        for c in range(3):
            theta[node, c] = q[6 * (node - 1) + 3 + c]
    element_theta = np.empty((ne, k, 3))
    for e in range(ne):
        for j in range(k):
            for c in range(3):
                element_theta[e, j, c] = theta[conn[e, j], c]
    _advance(element_theta, _array(data, header, _N, (nq, k)), _array(data, header, _DN, (nq, k)),
             _array(data, header, _REF, (ne, nq, 3, 3)), _array(data, header, _GAMMA, (ne, nq, 3)),
             _array(data, header, _KAPPA, (ne, nq, 3)), _array(data, header, _DR0, (ne, nq, 3)))
    probe_N = _array(data, header, _PROBE_N, (n_probes, k))
    probe_theta = np.zeros((n_probes, 3))
    for p in range(n_probes):
        for j in range(k):
            for c in range(3):
                probe_theta[p, c] += probe_N[p, j] * element_theta[probe_elements[p], j, c]
    _turn(theta, _array(data, header, _NODES, (nn, 3, 3)))
    _turn(probe_theta, _array(data, header, _PROBES, (n_probes, 3, 3)))
    for node in range(1, nn):
        for c in range(3):
            q[6 * (node - 1) + 3 + c] = 0.0


if available:
    from ...kinematics.compiled import angle, attitude, spin
    from ...solvers.kernel import ACCEPT, KERNEL

    _options = {"cache": True, "nogil": True}
    _coefficients = njit(**_options)(_coefficients)  # each compiled for float and complex arguments
    _cross = njit(**_options)(_cross)
    _element = njit(**_options)(_element)
    _maps = njit(**_options)(_maps)
    _nodal = njit(**_options)(_nodal)
    _turn = njit(**_options)(_turn)
    _array = njit(**_options)(_array)
    _skew = njit(**_options)(_skew)
    _advance = njit(**_options)(_advance)
    evaluate_frame = njit("void(float64[::1], float64[::1], float64[::1], float64[::1], float64, float64, float64, "
                          "float64[::1], int64[::1], float64[::1], float64[:, ::1])", **_options)(_evaluate_frame)
    evaluate_packed = njit(KERNEL, **_options)(_evaluate_packed)
    accept = njit(ACCEPT, **_options)(_accept)
else:  # pragma: no cover
    evaluate_frame = evaluate_packed = accept = None
