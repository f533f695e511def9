"""Compiled kernel of a system of bodies (numba): :meth:`SystemModel.evaluate` for the compiled time loop.

The trees it covers are those of the rotor and of the hub scene: rigid, reduced and planar-beam bodies
on fixed and revolute joints (a torque law, a spring and damper, or a prescribed angle law), each joint
on a point of a rigid parent or of the ground, the ground turning about a fixed axis at a compiled rate
law (no translation), gravity folded into its acceleration.  :meth:`SystemModel.compiled_kernel` says
why another system steps on the Python loop.

The kernel takes the steps of the readable form, :meth:`flexdyn.models.system.SystemModel.evaluate`
with the bodies' :meth:`~flexdyn.models.protocol.Body.frame_rows`, which the tests compare it with:

1. the tree composed (:func:`flexdyn.models.system.kinematics.compose`) at the state and, for the
   tangent, at the states ``q +- STEP``, ``(v, a) +- (cv, ca)`` of each kinematic coordinate, whose
   frame states give their derivatives ``Ds`` as there;
2. each body's rows, the wrench on its frame (Eq. 51 on the frame's partial velocities) and their
   derivatives, written out exactly (the readable form takes the reduced body's by central differences
   of unit step, exact for its polynomials of degree two): :func:`_rigid_wrench` (Eq. 59, the rigid
   body's and the rigid part of a reduced body's), :func:`_reduced` and :func:`_beam`;
3. ``R = sum_b (E_b^T r_b + P_b^T W_b) + R_drives`` and the bordered tangent, dense.

:func:`pack` lays out ``(data, header)``: a header of :data:`GLOBAL` entries, one record of
:data:`RECORD` entries per body (its kind and coordinates, its joint's), the kinematic coordinates, then
each body's own header; in ``data`` the ground, the joints and the bodies' arrays.  A body's arrays come
from its :meth:`~flexdyn.models.protocol.Body.frame_kernel` (:func:`flexdyn.models.rigid.rigid_arrays`,
:func:`flexdyn.models.reduced.kernels.reduced_arrays`, :func:`flexdyn.models.beam.kernels.beam_arrays`).
"""

import numpy as np

from .. import hub_kernels
from ..beam import kernels as beam_kernels
from ..reduced import kernels as reduced_kernels
from ..protocol import BEAM_FRAME as BEAM, REDUCED_FRAME as REDUCED, RIGID_FRAME as RIGID
from .kinematics import STEP  # the central-difference step of the composition's derivatives, as the readable form's

try:
    from numba import njit
except ImportError:  # the Python loop serves without numba
    njit = None

#: whether the kernel can run here (numba, and the bodies' own kernels)
available = njit is not None and beam_kernels.available and reduced_kernels.available

__all__ = ["available", "evaluate", "pack", "RIGID", "REDUCED",
           "BEAM", "FIXED", "REVOLUTE", "PRESCRIBED", "NO_DRIVE", "SPRING"]


#: Body kinds.
#: Joint kinds: fixed, revolute on a coordinate, revolute on a prescribed angle law.
FIXED, REVOLUTE, PRESCRIBED = 0, 1, 2
#: Drives of a revolute joint: none, the hub's torque laws (:data:`flexdyn.models.hub_kernels.CONSTANT`,
#: ``TABLE``, ``PD``), a spring and damper (stiffness, damping, angle0).
NO_DRIVE, SPRING = -1, 3
#: Global header entries: bodies, kinematic coordinates, where their list starts (in the header).
MEMBERS, KINEMATIC, KINEMATIC_AT = 0, 1, 2
GLOBAL = 4
#: A body's record: its kind, its joint's kind, its parent (-1: the ground), its first coordinate and
#: their number, the joint's coordinate (-1: none) and its column among the kinematic ones, where the
#: joint's and the body's arrays start in ``data`` and the body's header in ``header``.
KIND, JOINT, PARENT, START, SIZE, COORDINATE, COLUMN, JOINT_DATA, BODY_DATA, BODY_HEADER = range(10)
RECORD = 10
#: A joint's arrays: the orientation ``R_o`` (child -> attachment, row-major, 9), the axis (3), the
#: attachment point (3), the drive's kind and its table's length, then the drive's values.
DRIVE_VALUES = 17


# -- the pieces, in plain Python for numba ----------------------------------------------------


def _cross(x, y, out):
    out[0] = x[1] * y[2] - x[2] * y[1]
    out[1] = x[2] * y[0] - x[0] * y[2]
    out[2] = x[0] * y[1] - x[1] * y[0]


def _skew(x, out):
    """``out = [x~]``."""
    out[0, 0], out[0, 1], out[0, 2] = 0.0, -x[2], x[1]
    out[1, 0], out[1, 1], out[1, 2] = x[2], 0.0, -x[0]
    out[2, 0], out[2, 1], out[2, 2] = -x[1], x[0], 0.0


def _mv(A, x, out):
    """``out = A x`` (3x3)."""
    for i in range(3):
        out[i] = A[i, 0] * x[0] + A[i, 1] * x[1] + A[i, 2] * x[2]


def _mm(A, B, out):
    """``out = A B`` (3x3; loops: a BLAS call costs more than the arithmetic at this size)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]


def _mtv(A, x, out):
    """``out = A^T x`` (3x3)."""
    for i in range(3):
        out[i] = A[0, i] * x[0] + A[1, i] * x[1] + A[2, i] * x[2]


def _rigid_wrench(m, first, inertia, w, wd, e, W, Ws, tangent):
    """Eq. (59) at the frame origin (:func:`flexdyn.models.rigid.eq59_wrench`): ``W = (F, M)``,

        F = m e + w' x s + w x (w x s),   M = I w' + w x I w + s x e,

    ``s`` the first moment ``m c`` (kg m), ``I`` the inertia dyadic about the origin (body components);
    with ``tangent`` ``Ws = dW/d(w, w', e)`` (6, 9)."""
    scratch = np.empty(42)  # one allocation: ws, t, Iw, Iwd, u, then S, [w~], [Iw~]
    ws, t, Iw, Iwd, u = scratch[0:3], scratch[3:6], scratch[6:9], scratch[9:12], scratch[12:15]
    _cross(w, first, ws)
    _cross(w, ws, t)
    _cross(wd, first, u)
    for i in range(3):
        W[i] = m * e[i] + u[i] + t[i]
    _mv(inertia, w, Iw)
    _mv(inertia, wd, Iwd)
    _cross(w, Iw, t)
    _cross(first, e, u)
    for i in range(3):
        W[3 + i] = Iwd[i] + t[i] + u[i]
    if not tangent:
        return
    S, Wk, IwK = scratch[15:24].reshape((3, 3)), scratch[24:33].reshape((3, 3)), scratch[33:42].reshape((3, 3))
    _skew(first, S)
    _skew(w, Wk)
    _skew(Iw, IwK)
    ds = w[0] * first[0] + w[1] * first[1] + w[2] * first[2]
    for i in range(3):
        for j in range(3):
            Ws[i, j] = (ds if i == j else 0.0) + w[i] * first[j] - 2.0 * first[i] * w[j]
            Ws[i, 3 + j] = -S[i, j]
            Ws[i, 6 + j] = m if i == j else 0.0
            Ws[3 + i, j] = Wk[i, 0] * inertia[0, j] + Wk[i, 1] * inertia[1, j] + Wk[i, 2] * inertia[2, j] - IwK[i, j]
            Ws[3 + i, 3 + j] = inertia[i, j]
            Ws[3 + i, 6 + j] = S[i, j]


def _rigid(data, w, wd, e, W, Ws, tangent):
    """A rigid body (:func:`rigid_arrays`): Eq. (59) less its constant torque."""
    _rigid_wrench(data[0], data[1:4], data[4:13].reshape((3, 3)), w, wd, e, W, Ws, tangent)
    for i in range(3):
        W[3 + i] -= data[13 + i]


def _eps(X, out):
    """``eps : X = (X_12 - X_21, X_20 - X_02, X_01 - X_10)``."""
    out[0] = X[1, 2] - X[2, 1]
    out[1] = X[2, 0] - X[0, 2]
    out[2] = X[0, 1] - X[1, 0]


def _reduced(data, hb, q, v, a, cq, cv, ca, w, wd, e, tangent, r, J, W, WJ, rs, Ws):
    """A reduced body (:func:`reduced_arrays`; :meth:`flexdyn.models.reduced.ReducedModel.frame_rows`).

    With ``Y q = G_cd y`` (the reduced mass operators, ``G_dc = G_cd^T``), the rows are
    ``r = sum_cd (2 [w~])_cd G_cd v + ([w~]^2 + [w'~])_cd (G_cd q + h_cd) + b^T e - Phi^T Q + M q'' + f(q)``,
    the wrench that of the free solid: Eq. (59) with the deformed first moment ``s = s0 + b q`` and
    inertia ``I = tr(P) 1 - P`` (``P = P0 + E(q) + E(q)^T + Q(q, q)``), plus
    ``F += 2 w x b q' + b q'' - F_load`` and ``M += 2 (w tr C - C^T w) + eps : D - M0 - M1 q``
    (``C = E(q')^T + Q(q, q')``, ``D = E(q'')^T + Q(q, q'')``).  Their derivatives: by ``q_j`` with
    ``Y_j = E(e_j) + Q(e_j, q)`` (``dP = Y_j + Y_j^T``, ``dC/dq'_j = dD/dq''_j = Y_j^T``), by the frame
    state directly."""
    n, inertia_on, elastic_on, pairs = hb[0], hb[1], hb[2], hb[3]
    nn = n * n
    m = data[hb[4]]
    s0, P0 = data[hb[5]:hb[5] + 3], data[hb[6]:hb[6] + 9].reshape((3, 3))
    F_load, M0 = data[hb[7]:hb[7] + 3], data[hb[8]:hb[8] + 3]
    M1, b = data[hb[9]:hb[9] + 3 * n].reshape((3, n)), data[hb[10]:hb[10] + 3 * n].reshape((3, n))
    h, G = data[hb[11]:hb[11] + 9 * n].reshape((9, n)), data[hb[12]:hb[12] + 9 * nn].reshape((9, n, n))
    mass, load = data[hb[13]:hb[13] + nn].reshape((n, n)), data[hb[14]:hb[14] + n]
    Wm, Wd = np.empty((3, 3)), np.empty((3, 3))
    _skew(w, Wm)
    _skew(wd, Wd)
    W2 = np.empty((3, 3))
    _mm(Wm, Wm, W2)
    cor, ond = np.empty(9), np.empty(9)  # the frame factors 2 [w~] and [w~]^2 + [w'~], row-major
    for c in range(3):
        for d in range(3):
            cor[3 * c + d] = 2.0 * Wm[c, d]
            ond[3 * c + d] = W2[c, d] + Wd[c, d]
    Gq, Gv, Ga = np.empty((9, n)), np.empty((9, n)), np.empty((9, n))
    for cd in range(9):
        for i in range(n):
            x, y, z = 0.0, 0.0, 0.0
            for j in range(n):
                g = G[cd, i, j]
                x += g * q[j]
                y += g * v[j]
                z += g * a[j]
            Gq[cd, i], Gv[cd, i], Ga[cd, i] = x + h[cd, i], y, z  # Gq holds G_cd q + h_cd
    for i in range(n):
        ri = b[0, i] * e[0] + b[1, i] * e[1] + b[2, i] * e[2] - load[i]
        for cd in range(9):
            ri += cor[cd] * Gv[cd, i] + ond[cd] * Gq[cd, i]
        if inertia_on:
            for j in range(n):
                ri += mass[i, j] * a[j]
        r[i] = ri
    if tangent:
        for i in range(n):
            for j in range(n):
                x = 0.0
                for cd in range(9):
                    x += G[cd, i, j] * (cq * ond[cd] + cv * cor[cd])
                J[i, j] = x + (ca * mass[i, j] if inertia_on else 0.0)
    if elastic_on:
        K_ = data[hb[15]:hb[15] + nn].reshape((n, n))
        B_ = data[hb[16]:hb[16] + pairs * n].reshape((pairs, n))
        T_ = data[hb[17]:hb[17] + pairs * pairs].reshape((pairs, pairs))
        add_elastic(q, cq if tangent else 0.0, K_, B_, T_, r, J)
    # the wrench
    s, bv, ba = np.empty(3), np.empty(3), np.empty(3)
    for c in range(3):
        s[c], bv[c], ba[c] = s0[c], 0.0, 0.0
        for j in range(n):
            s[c] += b[c, j] * q[j]
            bv[c] += b[c, j] * v[j]
            ba[c] += b[c, j] * a[j]
    Eq, Ev, Ea, Qqq, Qqv, Qqa = np.zeros(9), np.zeros(9), np.zeros(9), np.zeros(9), np.zeros(9), np.zeros(9)
    for cd in range(9):
        for j in range(n):
            Eq[cd] += h[cd, j] * q[j]
            Ev[cd] += h[cd, j] * v[j]
            Ea[cd] += h[cd, j] * a[j]
            Qqq[cd] += q[j] * (Gq[cd, j] - h[cd, j])
            Qqv[cd] += q[j] * Gv[cd, j]
            Qqa[cd] += q[j] * Ga[cd, j]
    P, C, D = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    for c in range(3):
        for d in range(3):
            P[c, d] = P0[c, d] + Eq[3 * c + d] + Eq[3 * d + c] + Qqq[3 * c + d]
            C[c, d] = Ev[3 * d + c] + Qqv[3 * c + d]
            D[c, d] = Ea[3 * d + c] + Qqa[3 * c + d]
    trace = P[0, 0] + P[1, 1] + P[2, 2]
    inertia = -P
    for c in range(3):
        inertia[c, c] += trace
    _rigid_wrench(m, s, inertia, w, wd, e, W, Ws, tangent)
    t, Ctw, eD, Mq = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    _cross(w, bv, t)
    _mtv(C, w, Ctw)
    _eps(D, eD)
    trC = C[0, 0] + C[1, 1] + C[2, 2]
    for c in range(3):
        Mq[c] = 0.0
        for j in range(n):
            Mq[c] += M1[c, j] * q[j]
        W[c] += 2.0 * t[c] + ba[c] - F_load[c]
        W[3 + c] += 2.0 * (w[c] * trC - Ctw[c]) + eD[c] - M0[c] - Mq[c]
    if not tangent:
        return
    S = np.empty((3, 3))
    _skew(bv, S)
    for c in range(3):
        for d in range(3):
            Ws[c, d] -= 2.0 * S[c, d]
            Ws[3 + c, d] += 2.0 * ((trC if c == d else 0.0) - C[d, c])
    Y, dI, Gvj, bj = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)), np.empty(3)
    x1, x2, x3, x4, x5 = np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    for j in range(n):
        for c in range(3):
            bj[c] = b[c, j]
            for d in range(3):
                Y[c, d] = Gq[3 * c + d, j]  # h_cd,j + (G_cd q)_j
                Gvj[c, d] = Gv[3 * c + d, j]
                D[c, d] = Ga[3 * c + d, j]  # dD/dq_j
        trY = Y[0, 0] + Y[1, 1] + Y[2, 2]
        for c in range(3):
            for d in range(3):
                dI[c, d] = (2.0 * trY if c == d else 0.0) - Y[c, d] - Y[d, c]
        # dW/dq_j
        _cross(wd, bj, x1)
        _cross(w, bj, x2)
        _cross(w, x2, x3)
        for c in range(3):
            WJ[c, j] = cq * (x1[c] + x3[c]) + cv * 2.0 * x2[c] + ca * bj[c]
        _cross(bj, e, x1)  # dM/dq_j = bj x e + dI w' + w x dI w + 2 (w tr Gv_j - Gv_j^T w) + eps : Ga_j - M1_j
        _mv(dI, wd, x2)
        _mv(dI, w, x3)
        _cross(w, x3, x4)
        _mtv(Gvj, w, x3)
        _eps(D, x5)
        trG = Gvj[0, 0] + Gvj[1, 1] + Gvj[2, 2]
        for c in range(3):
            WJ[3 + c, j] = cq * (x1[c] + x2[c] + x4[c] + 2.0 * (w[c] * trG - x3[c]) + x5[c] - M1[c, j])
        _mv(Y, w, x2)  # dM/dq'_j = 2 (w tr Y - Y w), dM/dq''_j = eps : Y^T = -eps : Y
        _eps(Y, x1)
        for c in range(3):
            WJ[3 + c, j] += cv * 2.0 * (w[c] * trY - x2[c]) - ca * x1[c]
    Ek, unit, EW, WE = np.empty((3, 3)), np.zeros(3), np.empty((3, 3)), np.empty((3, 3))
    for k in range(3):  # the rows by w_k (2 [e_k~], [e_k~][w~] + [w~][e_k~]), by w'_k ([e_k~]) and by e_k (b_k)
        unit[:] = 0.0
        unit[k] = 1.0
        _skew(unit, Ek)
        _mm(Ek, Wm, EW)
        _mm(Wm, Ek, WE)
        for i in range(n):
            x, y = 0.0, 0.0
            for c in range(3):
                for d in range(3):
                    x += 2.0 * Ek[c, d] * Gv[3 * c + d, i] + (EW[c, d] + WE[c, d]) * Gq[3 * c + d, i]
                    y += Ek[c, d] * Gq[3 * c + d, i]
            rs[i, k], rs[i, 3 + k], rs[i, 6 + k] = x, y, b[k, i]


def _beam(data, hb, q, v, a, cq, cv, ca, omega, alpha, e, tangent, r, J, W, WJ, rs, Ws):
    """A planar beam (:func:`beam_arrays`; :meth:`flexdyn.models.beam.BeamModel.frame_rows`, whose formulas
    these are): its rows at ``w = omega_z``, ``w' = alpha_z`` (:func:`flexdyn.models.beam.kernels.evaluate_spin`)
    plus ``B^T e``, and the wrench on its frame."""
    n = hb[0]
    w, wd = omega[2], alpha[2]
    beam_spin(w, wd, q, v, a, cq, cv, ca, data, hb, r, J)
    M = data[hb[4]:hb[4] + 5 * n * n].reshape((5, n, n))  # K, S, E, mass, G (beam.kernels)
    loads = data[hb[5]:hb[5] + 3 * n].reshape((3, n))  # euler, centrifugal, applied
    B = data[hb[11]:hb[11] + 2 * n].reshape((2, n))
    constants, arm = data[hb[12]:hb[12] + 7], data[hb[13]:hb[13] + n]
    m, J0, Fx, Fy, moment = constants[0], constants[3], constants[4], constants[5], constants[6]
    scratch = np.empty(6 + 5 * n)  # one allocation: s, B q', B q'', p = c + S q, g = e + E q, then S q', E^T q'', G q'
    s, Bv, Ba = scratch[0:2], scratch[2:4], scratch[4:6]
    p, g = scratch[6:6 + n], scratch[6 + n:6 + 2 * n]
    s[0], s[1] = constants[1], constants[2]
    Bv[:] = 0.0
    Ba[:] = 0.0
    p[:] = loads[1]
    g[:] = loads[0]
    inertia, pv, ga, armq = J0, 0.0, 0.0, 0.0
    for i in range(n):
        r[i] += B[0, i] * e[0] + B[1, i] * e[1]
        for k in range(2):
            s[k] += B[k, i] * q[i]
            Bv[k] += B[k, i] * v[i]
            Ba[k] += B[k, i] * a[i]
        for j in range(n):
            p[i] += M[1, i, j] * q[j]
            g[i] += M[2, i, j] * q[j]
    for i in range(n):
        inertia += (loads[1, i] + p[i]) * q[i]  # J0 + 2 c.q + q.S q
        pv += p[i] * v[i]
        ga += g[i] * a[i]
        armq += arm[i] * q[i]
    W[0] = m * e[0] + Ba[0] - 2.0 * w * Bv[1] - wd * s[1] - w * w * s[0] - Fx
    W[1] = m * e[1] + Ba[1] + 2.0 * w * Bv[0] + wd * s[0] - w * w * s[1] - Fy
    W[2], W[3], W[4] = m * e[2], s[1] * e[2], -s[0] * e[2]
    W[5] = wd * inertia + 2.0 * w * pv + ga + s[0] * e[1] - s[1] * e[0] - moment - armq
    if not tangent:
        return
    Sv, Eta, Gv = scratch[6 + 2 * n:6 + 3 * n], scratch[6 + 3 * n:6 + 4 * n], scratch[6 + 4 * n:6 + 5 * n]
    Sv[:] = 0.0
    Eta[:] = 0.0
    Gv[:] = 0.0
    for i in range(n):
        for j in range(n):
            Sv[i] += M[1, i, j] * v[j]
            Eta[i] += M[2, j, i] * a[j]
            Gv[i] += M[4, i, j] * v[j]
    for j in range(n):
        b0, b1 = B[0, j], B[1, j]
        WJ[0, j] = cq * (-wd * b1 - w * w * b0) - cv * 2.0 * w * b1 + ca * b0
        WJ[1, j] = cq * (wd * b0 - w * w * b1) + cv * 2.0 * w * b0 + ca * b1
        WJ[2, j] = 0.0
        WJ[3, j] = cq * e[2] * b1
        WJ[4, j] = -cq * e[2] * b0
        WJ[5, j] = (cq * (2.0 * wd * p[j] + 2.0 * w * Sv[j] + Eta[j] - arm[j] + e[1] * b0 - e[0] * b1)
                    + cv * 2.0 * w * p[j] + ca * g[j])
        for k in range(9):
            rs[j, k] = 0.0
        rs[j, 2], rs[j, 5], rs[j, 6], rs[j, 7] = Gv[j] - 2.0 * w * p[j], g[j], b0, b1
    Ws[:, :] = 0.0
    Ws[0, 2], Ws[1, 2] = -2.0 * Bv[1] - 2.0 * w * s[0], 2.0 * Bv[0] - 2.0 * w * s[1]
    Ws[0, 5], Ws[1, 5] = -s[1], s[0]
    Ws[0, 6] = Ws[1, 7] = Ws[2, 8] = m
    Ws[3, 8], Ws[4, 8] = s[1], -s[0]
    Ws[5, 2], Ws[5, 5], Ws[5, 6], Ws[5, 7] = 2.0 * pv, inertia, -s[1], s[0]


def _axis_rotation(axis, angle, R):
    """``R = I + sin [k~] + (1 - cos) [k~]^2`` (:func:`flexdyn.models.system.kinematics.axis_rotations`), with
    ``[k~]^2 = k k^T - I`` for the unit axis ``k``."""
    s, c = np.sin(angle), 1.0 - np.cos(angle)
    for i in range(3):
        for j in range(3):
            R[i, j] = (1.0 - c if i == j else 0.0) + c * axis[i] * axis[j]
    R[0, 1] -= s * axis[2]
    R[1, 0] += s * axis[2]
    R[0, 2] += s * axis[1]
    R[2, 0] -= s * axis[1]
    R[1, 2] -= s * axis[0]
    R[2, 1] += s * axis[0]


def _drive(t, theta, rate, data, start):
    """``(tau, dtau/dtheta, dtau/drate)`` (N m) of the drive packed at ``data[start:]``."""
    kind, size = int(data[start]), int(data[start + 1])
    if kind == NO_DRIVE:
        return 0.0, 0.0, 0.0
    if kind == SPRING:
        k, c, angle0 = data[start + 2], data[start + 3], data[start + 4]
        return -k * (theta - angle0) - c * rate, -k, -c
    return torque(t, theta, rate, data, start + 2, kind, size)


def _evaluate(t, q, v, a, cq, cv, ca, data, header, r, J):
    """Residual ``r`` and combined tangent ``J`` of :meth:`SystemModel.evaluate` (the module docstring)."""
    tangent = cq != 0.0 or cv != 0.0 or ca != 0.0
    members, nk = header[MEMBERS], header[KINEMATIC]
    kinematic = header[header[KINEMATIC_AT]:header[KINEMATIC_AT] + nk]
    n = r.size
    states = 1 + 4 * nk if tangent else 1
    # the ground (data[0:9]: its axis, its rate law, gravity)
    ground_w, ground_wd = spin(data[3:6], t)
    # the work arrays, carved from three allocations: the small ones, the poses, a body's blocks
    small = np.zeros(114 + nk * (27 + nk))
    ground_A, turn, R = small[0:9].reshape((3, 3)), small[9:18].reshape((3, 3)), small[18:27].reshape((3, 3))
    ground_omega, ground_alpha, ground_a0, x0 = small[27:30], small[30:33], small[33:36], small[36:39]
    t1, t2, e, wr, wdr = small[39:42], small[42:45], small[45:48], small[48:51], small[51:54]
    W = small[54:60]
    at = 60
    Pc, zero = small[at:at + 6 * nk].reshape((6, nk)), small[at + 6 * nk:at + 12 * nk].reshape((6, nk))
    Ds, WDs = small[at + 12 * nk:at + 21 * nk].reshape((9, nk)), small[at + 21 * nk:at + 27 * nk].reshape((6, nk))
    border = small[at + 27 * nk:at + 27 * nk + nk * nk].reshape((nk, nk))
    Ws = small[at + 27 * nk + nk * nk:at + 27 * nk + nk * nk + 54].reshape((6, 9))
    _axis_rotation(data[0:3], angle(data[3:6], t), turn)  # the attitude A = Rot(axis, angle)^T
    for i in range(3):
        for j in range(3):
            ground_A[i, j] = turn[j, i]
    _mv(ground_A, data[6:9], ground_a0)
    for i in range(3):
        ground_omega[i], ground_alpha[i] = ground_w * data[i], ground_wd * data[i]
        ground_a0[i] = -ground_a0[i]
    ms = members * states
    poses = np.empty(ms * (18 + 6 * nk))
    A = poses[0:9 * ms].reshape((members, states, 3, 3))
    omega = poses[9 * ms:12 * ms].reshape((members, states, 3))
    alpha = poses[12 * ms:15 * ms].reshape((members, states, 3))
    a0, P = poses[15 * ms:18 * ms].reshape((members, states, 3)), poses[18 * ms:].reshape((members, states, 6, nk))
    P[:, :, :, :] = 0.0
    for b in range(members):  # 1. the tree composed at each state
        record = header[GLOBAL + RECORD * b:GLOBAL + RECORD * (b + 1)]
        jd, kind, column, coordinate = record[JOINT_DATA], record[JOINT], record[COLUMN], record[COORDINATE]
        orientation, axis = data[jd:jd + 9].reshape((3, 3)), data[jd + 9:jd + 12]
        for i in range(3):
            x0[i] = data[jd + 12 + i]
        theta0, rate0, acceleration0 = 0.0, 0.0, 0.0
        if kind == PRESCRIBED:
            law = data[jd + DRIVE_VALUES:jd + DRIVE_VALUES + 3]
            theta0 = angle(law, t)
            rate0, acceleration0 = spin(law, t)
        elif kind == REVOLUTE:
            theta0, rate0, acceleration0 = q[coordinate], v[coordinate], a[coordinate]
        for st in range(states):
            up = record[PARENT]
            if up < 0:
                pA, pw, pal, pa0, pP = ground_A, ground_omega, ground_alpha, ground_a0, zero
            else:
                pA, pw, pal, pa0, pP = A[up, st], omega[up, st], alpha[up, st], a0[up, st], P[up, st]
            # the attachment at x0: a0 + alpha x x0 + w x (w x x0); P_v - [x0~] P_w
            _cross(pal, x0, t1)
            _cross(pw, x0, t2)
            _cross(pw, t2, e)
            for i in range(3):
                e[i] += pa0[i] + t1[i]
            for c in range(nk):
                Pc[0, c] = pP[0, c] - (x0[1] * pP[5, c] - x0[2] * pP[4, c])
                Pc[1, c] = pP[1, c] - (x0[2] * pP[3, c] - x0[0] * pP[5, c])
                Pc[2, c] = pP[2, c] - (x0[0] * pP[4, c] - x0[1] * pP[3, c])
                Pc[3, c], Pc[4, c], Pc[5, c] = pP[3, c], pP[4, c], pP[5, c]
            # the joint: R = Rot(axis, theta) R_o, w = axis theta', w' = axis theta''
            theta, rate, acceleration = theta0, rate0, acceleration0
            if kind == REVOLUTE:
                if st == 1 + column:
                    theta += STEP
                elif st == 1 + nk + column:
                    theta -= STEP
                elif st == 1 + 2 * nk + column:
                    rate += cv
                    acceleration += ca
                elif st == 1 + 3 * nk + column:
                    rate -= cv
                    acceleration -= ca
                for i in range(3):
                    Pc[3 + i, column] += axis[i]
            if kind == FIXED:
                R[:, :] = orientation
            else:
                _axis_rotation(axis, theta, turn)
                _mm(turn, orientation, R)
            for i in range(3):
                wr[i], wdr[i] = axis[i] * rate, axis[i] * acceleration
            _cross(pw, wr, t1)
            for i in range(3):
                t2[i] = pw[i] + wr[i]
                t1[i] += pal[i] + wdr[i]
            _mtv(R, t2, omega[b, st])
            _mtv(R, t1, alpha[b, st])
            _mtv(R, e, a0[b, st])
            for i in range(3):
                for j in range(3):
                    A[b, st, i, j] = R[0, i] * pA[0, j] + R[1, i] * pA[1, j] + R[2, i] * pA[2, j]
                for c in range(nk):
                    P[b, st, i, c] = R[0, i] * Pc[0, c] + R[1, i] * Pc[1, c] + R[2, i] * Pc[2, c]
                    P[b, st, 3 + i, c] = R[0, i] * Pc[3, c] + R[1, i] * Pc[4, c] + R[2, i] * Pc[5, c]
    for i in range(n):
        r[i] = 0.0
    if tangent:
        J[:, :] = 0.0
    largest = 0
    for b in range(members):
        largest = max(largest, header[GLOBAL + RECORD * b + SIZE])
    blocks = np.empty(largest * (largest + 16))
    for b in range(members):  # 2. each body's rows and wrench, 3. Eq. (51)
        record = header[GLOBAL + RECORD * b:GLOBAL + RECORD * (b + 1)]
        start, size = record[START], record[SIZE]
        qb, vb, ab = q[start:start + size], v[start:start + size], a[start:start + size]
        rb, Jb = blocks[0:size], blocks[size:size + size * size].reshape((size, size))  # every entry written
        WJ = blocks[size * (size + 1):size * (size + 7)].reshape((6, size))  # (J, WJ, rs: with tangent)
        rs = blocks[size * (size + 7):size * (size + 16)].reshape((size, 9))
        bd, hb = data[record[BODY_DATA]:], header[record[BODY_HEADER]:]
        kind = record[KIND]
        if kind == RIGID:
            _rigid(bd, omega[b, 0], alpha[b, 0], a0[b, 0], W, Ws, tangent)
        elif kind == REDUCED:
            _reduced(bd, hb, qb, vb, ab, cq, cv, ca, omega[b, 0], alpha[b, 0], a0[b, 0], tangent, rb, Jb, W, WJ, rs, Ws)
        else:
            _beam(bd, hb, qb, vb, ab, cq, cv, ca, omega[b, 0], alpha[b, 0], a0[b, 0], tangent, rb, Jb, W, WJ, rs, Ws)
        P0 = P[b, 0]
        for i in range(size):
            r[start + i] += rb[i]
        for c in range(nk):
            x = 0.0
            for i in range(6):
                x += P0[i, c] * W[i]
            r[kinematic[c]] += x
        coordinate = record[COORDINATE]
        if record[JOINT] == REVOLUTE:
            tau, dtheta, drate = _drive(t, q[coordinate], v[coordinate], data, record[JOINT_DATA] + 15)
            r[coordinate] -= tau
            if tangent:
                J[coordinate, coordinate] -= cq * dtheta + cv * drate
        if not tangent:
            continue
        for c in range(nk):  # Ds: by central differences in q, exact in (v, a) (degree two)
            for x in range(3):
                Ds[x, c] = (cq * (omega[b, 1 + c, x] - omega[b, 1 + nk + c, x]) / (2.0 * STEP)
                            + 0.5 * (omega[b, 1 + 2 * nk + c, x] - omega[b, 1 + 3 * nk + c, x]))
                Ds[3 + x, c] = (cq * (alpha[b, 1 + c, x] - alpha[b, 1 + nk + c, x]) / (2.0 * STEP)
                                + 0.5 * (alpha[b, 1 + 2 * nk + c, x] - alpha[b, 1 + 3 * nk + c, x]))
                Ds[6 + x, c] = (cq * (a0[b, 1 + c, x] - a0[b, 1 + nk + c, x]) / (2.0 * STEP)
                                + 0.5 * (a0[b, 1 + 2 * nk + c, x] - a0[b, 1 + 3 * nk + c, x]))
        for i in range(size):
            for j in range(size):
                J[start + i, start + j] += Jb[i, j]
            for c in range(nk):
                x = 0.0
                for k in range(9):
                    x += rs[i, k] * Ds[k, c]
                J[start + i, kinematic[c]] += x
        for c in range(nk):
            for j in range(size):
                x = 0.0
                for i in range(6):
                    x += P0[i, c] * WJ[i, j]
                J[kinematic[c], start + j] += x
        for i in range(6):
            for c in range(nk):
                x = 0.0
                for k in range(9):
                    x += Ws[i, k] * Ds[k, c]
                WDs[i, c] = x
        for c1 in range(nk):
            for c2 in range(nk):
                x, y = 0.0, 0.0
                for i in range(6):
                    x += P0[i, c1] * WDs[i, c2]
                    y += (P[b, 1 + c2, i, c1] - P[b, 1 + nk + c2, i, c1]) * W[i]
                border[c1, c2] += x + cq * y / (2.0 * STEP)
    if tangent:
        for c1 in range(nk):
            for c2 in range(nk):
                J[kinematic[c1], kinematic[c2]] += border[c1, c2]


# -- the packed arrays ----------------------------------------------------------------------------


def pack(ground_axis, ground_law, gravity, members, kinematic):
    """``(data, header)`` of :func:`evaluate`.

    Parameters
    ----------
    ground_axis, ground_law, gravity : (3,) arrays
        The ground's axis, its rate law (:meth:`flexdyn.kinematics.motion.AxisSpin.spin_parameters`) and
        gravity (m/s^2, inertial).
    members : list of tuple
        In tree order: ``(body, joint_kind, parent, start, size, coordinate, column, orientation, axis, at,
        drive)``, ``body`` a body's ``(kind, data, header)`` (the same tuple for bodies that share one
        object: packed once), ``drive`` ``(kind, size, values)`` (:data:`NO_DRIVE`, the hub's torque
        laws, :data:`SPRING`; a prescribed joint's values are its rate law).
    kinematic : list of int
        The coordinates the kinematics depend on.
    """
    data = [np.concatenate([ground_axis, ground_law, gravity]).astype(float)]
    size = data[0].size
    records, bodies, body_headers = [], {}, []
    head = GLOBAL + RECORD * len(members) + len(kinematic)
    for body, joint, parent, start, n, coordinate, column, orientation, axis, at, drive in members:
        drive_kind, table, values = drive
        joint_data = np.concatenate([np.ravel(orientation), axis, at, [drive_kind, table], values]).astype(float)
        data.append(joint_data)
        joint_at, size = size, size + joint_data.size
        if id(body) not in bodies:
            bodies[id(body)] = (size, head)
            data.append(body[1])
            body_headers.append(body[2])
            size += body[1].size
            head += body[2].size
        body_at, header_at = bodies[id(body)]
        records.append([body[0], joint, parent, start, n, coordinate, column, joint_at, body_at, header_at])
    header = np.concatenate([[len(members), len(kinematic), GLOBAL + RECORD * len(members), 0],
                             np.ravel(records), kinematic, *body_headers]).astype(np.int64)
    return np.concatenate(data), header


if available:
    from ...kinematics.compiled import angle, spin
    from ...solvers.kernel import KERNEL

    add_elastic = reduced_kernels._add_elastic
    beam_spin = beam_kernels.evaluate_spin
    torque = hub_kernels._torque
    _options = {"cache": True, "nogil": True}
    _cross, _skew, _mv, _mm, _mtv, _eps = (njit(**_options)(f) for f in (_cross, _skew, _mv, _mm, _mtv, _eps))
    _rigid_wrench = njit(**_options)(_rigid_wrench)
    _rigid, _reduced, _beam = (njit(**_options)(f) for f in (_rigid, _reduced, _beam))
    _axis_rotation, _drive = njit(**_options)(_axis_rotation), njit(**_options)(_drive)
    evaluate = njit(KERNEL, **_options)(_evaluate)
else:
    evaluate = None
