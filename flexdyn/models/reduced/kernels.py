"""Compiled kernel of the reduced solid (numba), for the compiled time loop (:mod:`flexdyn.solvers.compiled`).

About a fixed axis ``n`` (``omega = w n``, the motions with a compiled rate law,
:meth:`flexdyn.kinematics.motion.AxisSpin.spin_parameters`) every frame factor of
:meth:`flexdyn.models.solid.SolidModel.frame_factors` is ``w`` or ``w^2`` or ``w'``
times a constant 3x3 matrix, so the reduced frame operators of
:class:`flexdyn.models.reduced.ReducedModel` are constant matrices combined at each
time (Eq. 44 projected):

    C = w C1,   D = w^2 D2 + w' D1,   constant = w^2 h2 + w' h1 - Phi^T Q,

and the residual and combined tangent are those of ``ReducedModel.evaluate``,

    R = C eta' + D eta + constant [+ M eta''] [+ f(eta)],
    J = cq D + cv C [+ ca M] [+ cq df/deta],

with the SVK force of :class:`flexdyn.models.reduced.tensors.ElasticTensors` in
its symmetric compact form: ``f = (K + B eta + T eta eta) eta`` and
``df/deta = K + 2 B eta + 3 T eta eta``, ``B eta`` and ``T eta eta`` from the
pairs ``i <= j`` (``numpy.triu_indices`` order).  The readable numpy form,
``ReducedModel.evaluate``, is the oracle the tests compare the compiled loop with.
"""

import numpy as np

try:
    from numba import njit
except ImportError:  # the Python loop serves without numba
    njit = None

__all__ = ["available", "evaluate", "pack", "largest_displacements"]

available = njit is not None

#: Entries of the header of :func:`pack`: sizes, switches, then the offsets of the arrays in ``data``.
N, PAIRS, INERTIA, ELASTIC, SPIN, MASS, C1, D2, D1, H2, H1, LOAD, K, B, T = range(15)


def _evaluate(t, q, v, a, cq, cv, ca, data, header, r, J):
    """Residual ``r`` and tangent ``J`` of the module docstring at time ``t``, from :func:`pack`'s arrays."""
    n, pairs = header[N], header[PAIRS]
    nn = n * n
    w, wd = spin(data[header[SPIN]:header[SPIN] + 3], t)
    w2 = w * w
    mass = data[header[MASS]:header[MASS] + nn].reshape((n, n))
    C1m = data[header[C1]:header[C1] + nn].reshape((n, n))
    D2m = data[header[D2]:header[D2] + nn].reshape((n, n))
    D1m = data[header[D1]:header[D1] + nn].reshape((n, n))
    h2, h1, load = data[header[H2]:header[H2] + n], data[header[H1]:header[H1] + n], data[header[LOAD]:header[LOAD] + n]
    for i in range(n):
        ri = w2 * h2[i] + wd * h1[i] - load[i]
        for j in range(n):
            c = w * C1m[i, j]
            d = w2 * D2m[i, j] + wd * D1m[i, j]
            ri += c * v[j] + d * q[j]
            J[i, j] = cq * d + cv * c
            if header[INERTIA]:
                ri += mass[i, j] * a[j]
                J[i, j] += ca * mass[i, j]
        r[i] = ri
    if not header[ELASTIC]:
        return
    K_ = data[header[K]:header[K] + nn].reshape((n, n))
    B_ = data[header[B]:header[B] + pairs * n].reshape((pairs, n))
    T_ = data[header[T]:header[T] + pairs * pairs].reshape((pairs, pairs))
    products = np.empty(pairs)  # eta_k eta_l, k <= l
    p = 0
    for k in range(n):
        for l in range(k, n):
            products[p] = q[k] * q[l]
            p += 1
    b_pairs, c_pairs = np.dot(B_, q), np.dot(T_, products)  # BLAS, as ElasticTensors._parts: the P x P product
    b, c = np.empty((n, n)), np.empty((n, n))  # B eta and T eta eta, symmetric
    p = 0
    for i in range(n):
        for j in range(i, n):
            b[i, j] = b[j, i] = b_pairs[p]
            c[i, j] = c[j, i] = c_pairs[p]
            p += 1
    for i in range(n):
        fi = 0.0
        for j in range(n):
            fi += (K_[i, j] + b[i, j] + c[i, j]) * q[j]
            J[i, j] += cq * (K_[i, j] + 2.0 * b[i, j] + 3.0 * c[i, j])
        r[i] += fi


def pack(spin_parameters, mass, coriolis, on_rate2, on_acceleration, h_rate2, h_acceleration, load, tensors,
         inertia=True):
    """``(data, header)`` of :func:`evaluate`.

    Parameters
    ----------
    spin_parameters : (3,) array
        The rate law (:meth:`flexdyn.kinematics.motion.AxisSpin.spin_parameters`).
    mass, coriolis, on_rate2, on_acceleration : (N, N) arrays
        ``M``, ``C1``, ``D2``, ``D1`` of the module docstring.
    h_rate2, h_acceleration, load : (N,) arrays
        ``h2``, ``h1`` and ``Phi^T Q``.
    tensors : ElasticTensors or None
        The elastic force; None when the elastic term is off.
    inertia : bool
        Whether the relative inertia ``M eta''`` is on.
    """
    n = mass.shape[0]
    pairs = n * (n + 1) // 2
    elastic = tensors is not None
    parts = [spin_parameters, mass, coriolis, on_rate2, on_acceleration, h_rate2, h_acceleration, load]
    if elastic:  # the cubic tensor with the multiplicity of its column pairs (ElasticTensors._t)
        parts += [tensors.linear, tensors.quadratic, tensors._t]
    parts = [np.ascontiguousarray(p, dtype=float).ravel() for p in parts]
    offsets = list(np.cumsum([0] + [p.size for p in parts[:-1]]))
    offsets += [-1] * (11 - len(offsets))
    header = np.array([n, pairs, int(inertia), int(elastic), *offsets], dtype=np.int64)
    return np.concatenate(parts), header


def _largest_displacements(Q, nodal, out):
    """``out[k]``: the largest nodal ``|u|`` of ``u = nodal Q[k]`` (rows ``x, y, z`` of each node in turn),
    ``ReducedModel.max_displacement`` for each row of ``Q``."""
    nodes = nodal.shape[0] // 3
    for k in range(Q.shape[0]):
        largest = 0.0
        for g in range(nodes):
            squared = 0.0
            for c in range(3):
                u = 0.0
                for j in range(Q.shape[1]):
                    u += nodal[3 * g + c, j] * Q[k, j]
                squared += u * u
            largest = max(largest, squared)
        out[k] = np.sqrt(largest)


if available:
    from ...kinematics.compiled import spin
    from ...solvers.kernel import KERNEL

    evaluate = njit(KERNEL, cache=True, nogil=True)(_evaluate)
    largest_displacements = njit("void(float64[:, :], float64[:, ::1], float64[::1])", cache=True,
                                 nogil=True)(_largest_displacements)
else:
    evaluate = largest_displacements = None
