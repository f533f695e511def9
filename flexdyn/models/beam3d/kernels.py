"""Compiled element kernel of the 3D beam (numba): the element residuals and their complex-step tangent.

The arithmetic of :meth:`flexdyn.models.beam3d.Beam3DModel.element_residuals` (the readable numpy
form, the oracle the tests compare this kernel with) written as loops over the elements, the
element coordinates perturbed by ``i h`` (the complex step) and the quadrature points: one
compiled call gives every element's residual and the exact ``cq dR/dq + cv dR/dv + ca dR/da``
of its coordinates, without the numpy form's temporary arrays.
"""

import numpy as np

try:
    from numba import njit
except ImportError:  # the numpy form serves without numba
    njit = None

__all__ = ["available", "element_kernel", "nodal_kernel", "advance_kernel", "turn_kernel"]

available = njit is not None
SERIES_BELOW = 1e-2  # as flexdyn.models.beam3d.so3


def _coefficients(x):
    """``(sin p / p, (1 - cos p) / p^2, (p - sin p) / p^3)``, ``p^2 = x`` complex (so3.coefficients)."""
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


def _element(Qe, Ve, Ae, N, dN, w, ref, gamma_ref, kappa_ref, dr0, r0, C, mass, Jm, coriolis, on_d, on_r0, base,
             W, Wd, elastic, relative, rotary, out):
    """The residual (k, 6) of one element (coordinates (k, 6), complex), added into ``out``; ``C`` (nq, 6, 6),
    ``mass`` (nq,) and ``Jm`` (nq, 3, 3): its section at the quadrature points."""
    nq, k = N.shape
    u = np.zeros(3, np.complex128)
    du = np.zeros(3, np.complex128)
    th = np.zeros(3, np.complex128)
    dth = np.zeros(3, np.complex128)
    ud = np.zeros(3, np.complex128)
    udd = np.zeros(3, np.complex128)
    om = np.zeros(3, np.complex128)
    al = np.zeros(3, np.complex128)
    K = np.zeros((3, 3), np.complex128)
    K2 = np.zeros((3, 3), np.complex128)
    step = np.zeros((3, 3), np.complex128)
    Lam = np.zeros((3, 3), np.complex128)
    r1 = np.zeros(3, np.complex128)
    strain = np.zeros(6, np.complex128)
    F = np.zeros(6, np.complex128)
    n = np.zeros(3, np.complex128)
    m = np.zeros(3, np.complex128)
    rn = np.zeros(3, np.complex128)
    f = np.zeros(3, np.complex128)
    moment = np.zeros(3, np.complex128)
    tmp = np.zeros(3, np.complex128)
    tmp2 = np.zeros(3, np.complex128)
    JL = np.zeros((3, 3), np.complex128)
    J = np.zeros((3, 3), np.complex128)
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
        a, b, d = _coefficients(th[0] * th[0] + th[1] * th[1] + th[2] * th[2])
        K[0, 0] = K[1, 1] = K[2, 2] = 0.0
        K[0, 1], K[0, 2], K[1, 2] = -th[2], th[1], -th[0]
        K[1, 0], K[2, 0], K[2, 1] = th[2], -th[1], th[0]
        for i in range(3):
            for j in range(3):
                K2[i, j] = K[i, 0] * K[0, j] + K[i, 1] * K[1, j] + K[i, 2] * K[2, j]
        for i in range(3):
            for j in range(3):
                step[i, j] = a * K[i, j] + b * K2[i, j]  # exp(theta) - I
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
                tmp2[c] = dth[c]
                for j in range(3):
                    tmp2[c] += (-b * K[c, j] + d * K2[c, j]) * dth[j]
            for c in range(3):
                strain[c] = gamma_ref[g, c] + R[0, c] * tmp[0] + R[1, c] * tmp[1] + R[2, c] * tmp[2]
                strain[3 + c] = kappa_ref[g, c] + R[0, c] * tmp2[0] + R[1, c] * tmp2[1] + R[2, c] * tmp2[2]
            for i in range(6):
                F[i] = 0.0
                for j in range(6):
                    F[i] += C[g, i, j] * strain[j]
            for c in range(3):
                n[c] = Lam[c, 0] * F[0] + Lam[c, 1] * F[1] + Lam[c, 2] * F[2]
                m[c] = Lam[c, 0] * F[3] + Lam[c, 1] * F[4] + Lam[c, 2] * F[5]
            _cross(r1, n, rn)
            for j in range(k):
                Nj, dNj = wg * N[g, j], wg * dN[g, j]
                for c in range(3):
                    out[j, c] += dNj * n[c]
                    out[j, 3 + c] += dNj * m[c] - Nj * rn[c]
        for c in range(3):
            f[c] = base[c]
            if relative:
                f[c] += udd[c]
            for j in range(3):
                f[c] += on_d[c, j] * u[j] + coriolis[c, j] * ud[j] + on_r0[c, j] * r0[g, j]
        if rotary:
            for i in range(3):
                for j in range(3):
                    JL[i, j] = Lam[i, 0] * Jm[g, 0, j] + Lam[i, 1] * Jm[g, 1, j] + Lam[i, 2] * Jm[g, 2, j]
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
                out[j, c] += Nj * mass[g] * f[c]
                if rotary:
                    out[j, 3 + c] += Nj * moment[c]


def _element_kernel(Q, V, A, cq, cv, ca, h, tangent, N, dN, w, ref, gamma_ref, kappa_ref, dr0, r0, C, mass, Jm,
                    coriolis, on_d, on_r0, base, W, Wd, elastic, relative, rotary, R, Jac):
    """Element residuals ``R`` (ne, k, 6) and, with ``tangent``, their complex-step tangents ``Jac``
    (ne, 6k, 6k), written in place; ``Q, V, A``: the element coordinates (ne, k, 6), real; ``C, mass, Jm``
    the sections at the quadrature points (ne, nq, 6, 6), (ne, nq), (ne, nq, 3, 3)."""
    ne, k, _ = Q.shape
    nd = 6 * k
    out = np.zeros((k, 6), np.complex128)
    Qc = np.zeros((k, 6), np.complex128)
    Vc = np.zeros((k, 6), np.complex128)
    Ac = np.zeros((k, 6), np.complex128)
    for e in range(ne):
        for j in range(k):
            for c in range(6):
                Qc[j, c], Vc[j, c], Ac[j, c] = Q[e, j, c], V[e, j, c], A[e, j, c]
        for direction in range(nd if tangent else 1):
            jd, cd = direction // 6, direction % 6
            if tangent:
                Qc[jd, cd] += 1j * h * cq
                Vc[jd, cd] += 1j * h * cv
                Ac[jd, cd] += 1j * h * ca
            out[:, :] = 0.0
            _element(Qc, Vc, Ac, N, dN, w[e], ref[e], gamma_ref[e], kappa_ref[e], dr0[e], r0[e], C[e], mass[e], Jm[e],
                     coriolis, on_d, on_r0, base, W, Wd, elastic, relative, rotary, out)
            if direction == 0:
                for j in range(k):
                    for c in range(6):
                        R[e, j, c] = out[j, c].real
            if tangent:
                for j in range(k):
                    for c in range(6):
                        Jac[e, 6 * j + c, direction] = out[j, c].imag / h
                Qc[jd, cd], Vc[jd, cd], Ac[jd, cd] = Q[e, jd, cd], V[e, jd, cd], A[e, jd, cd]


def _maps(th, step, T):
    """``exp(theta) - I`` and ``T(theta)`` of one rotation vector (complex), written into ``step`` and ``T``."""
    a, b, d = _coefficients(th[0] * th[0] + th[1] * th[1] + th[2] * th[2])
    K = np.zeros((3, 3), np.complex128)
    K[0, 1], K[0, 2], K[1, 2] = -th[2], th[1], -th[0]
    K[1, 0], K[2, 0], K[2, 1] = th[2], -th[1], th[0]
    for i in range(3):
        for j in range(3):
            K2 = K[i, 0] * K[0, j] + K[i, 1] * K[1, j] + K[i, 2] * K[2, j]
            step[i, j] = a * K[i, j] + b * K2
            T[i, j] = (1.0 if i == j else 0.0) - b * K[i, j] + d * K2


def _nodal_kernel(theta, R, J, cq, h, tangent, r):
    """``R_theta,j = T(theta_j) R_phi,j`` of the free nodes into ``r`` (n, 6); with ``tangent``, the rows of
    ``J`` (n, 6, ndof) turned likewise and ``cq d(T(theta_j) R_phi,j) / d theta_j`` added (complex step)."""
    n = theta.shape[0]
    th = np.zeros(3, np.complex128)
    step = np.zeros((3, 3), np.complex128)
    T = np.zeros((3, 3), np.complex128)
    rows = np.zeros((3, J.shape[2]))
    for node in range(n):
        for c in range(3):
            th[c] = theta[node, c]
        _maps(th, step, T)
        for c in range(3):
            r[node, c] = R[node, c]
            r[node, 3 + c] = (T[c, 0] * R[node, 3] + T[c, 1] * R[node, 4] + T[c, 2] * R[node, 5]).real
        if not tangent:
            continue
        for c in range(3):
            for col in range(J.shape[2]):
                rows[c, col] = (T[c, 0].real * J[node, 3, col] + T[c, 1].real * J[node, 4, col]
                                + T[c, 2].real * J[node, 5, col])
        for c in range(3):
            for col in range(J.shape[2]):
                J[node, 3 + c, col] = rows[c, col]
        if cq != 0.0:
            for d in range(3):
                th[d] += 1j * h
                _maps(th, step, T)
                for c in range(3):
                    change = (T[c, 0] * R[node, 3] + T[c, 1] * R[node, 4] + T[c, 2] * R[node, 5]).imag / h
                    J[node, 3 + c, 6 * node + 3 + d] += cq * change
                th[d] = theta[node, d]


def _advance_kernel(theta, N, dN, ref, gamma_ref, kappa_ref, dr0):
    """:meth:`Beam3DModel.accept` at the quadrature points: with the step's element rotations ``theta``
    (ne, k, 3), ``kappa_ref += Lambda_n^T T theta'``, ``gamma_ref += Lambda_n^T (exp(theta) - I)^T r0'``
    and ``Lambda_n <- exp(theta) Lambda_n``, in place."""
    ne, k, _ = theta.shape
    nq = N.shape[0]
    th = np.zeros(3, np.complex128)
    dth = np.zeros(3)
    step = np.zeros((3, 3), np.complex128)
    T = np.zeros((3, 3), np.complex128)
    new = np.zeros((3, 3))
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
                spatial[c] = (T[c, 0] * dth[0] + T[c, 1] * dth[1] + T[c, 2] * dth[2]).real
                turned[c] = (step[0, c] * dr0[e, g, 0] + step[1, c] * dr0[e, g, 1] + step[2, c] * dr0[e, g, 2]).real
            for c in range(3):
                kappa_ref[e, g, c] += R[0, c] * spatial[0] + R[1, c] * spatial[1] + R[2, c] * spatial[2]
                gamma_ref[e, g, c] += R[0, c] * turned[0] + R[1, c] * turned[1] + R[2, c] * turned[2]
            for i in range(3):
                for j in range(3):
                    new[i, j] = R[i, j] + (step[i, 0] * R[0, j] + step[i, 1] * R[1, j] + step[i, 2] * R[2, j]).real
            for i in range(3):
                for j in range(3):
                    R[i, j] = new[i, j]


def _turn_kernel(theta, frames):
    """``frames[i] <- exp(theta_i) frames[i]`` (n, 3, 3) in place."""
    th = np.zeros(3, np.complex128)
    step = np.zeros((3, 3), np.complex128)
    T = np.zeros((3, 3), np.complex128)
    new = np.zeros((3, 3))
    for i in range(theta.shape[0]):
        for c in range(3):
            th[c] = theta[i, c]
        _maps(th, step, T)
        R = frames[i]
        for a in range(3):
            for b in range(3):
                new[a, b] = R[a, b] + (step[a, 0] * R[0, b] + step[a, 1] * R[1, b] + step[a, 2] * R[2, b]).real
        for a in range(3):
            for b in range(3):
                R[a, b] = new[a, b]


if available:
    _coefficients = njit(cache=True)(_coefficients)
    _cross = njit(cache=True)(_cross)
    _element = njit(cache=True)(_element)
    _maps = njit(cache=True)(_maps)
    element_kernel = njit(cache=True)(_element_kernel)
    nodal_kernel = njit(cache=True)(_nodal_kernel)
    advance_kernel = njit(cache=True)(_advance_kernel)
    turn_kernel = njit(cache=True)(_turn_kernel)
else:  # pragma: no cover
    element_kernel = nodal_kernel = advance_kernel = turn_kernel = None
