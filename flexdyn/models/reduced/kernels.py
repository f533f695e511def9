"""Compiled kernel of the reduced solid (numba), for the compiled time loop (:mod:`flexdyn.solvers.compiled`).

About a fixed axis ``n`` (``omega = w n``, the motions with a compiled rate law,
:meth:`flexdyn.kinematics.motion.AxisSpin.spin_parameters`) every frame factor of
:meth:`flexdyn.models.solid.SolidModel.frame_factors` is ``w`` or ``w^2`` or ``w'``
times a constant 3x3 matrix, so the reduced frame operators of
:class:`flexdyn.models.reduced.ReducedModel` are constant matrices combined at each
time (Eq. 44 projected):

    C = w C1,   D = w^2 D2 + w' D1,   constant = w^2 h2 + w' h1 - Phi^T Q,

with ``Phi^T Q`` the follower loads plus, for a dead load, its projection at the attitude
``A(theta) = P + cos(theta) C + sin(theta) S`` of the angle ``theta`` turned about ``n``:
three reduced vectors ``d_P + cos(theta) d_C + sin(theta) d_S`` (``d_X = sum_cd X_cd D_cd``,
:meth:`flexdyn.models.reduced.ReducedModel.applied_load`); gravity ``g`` and a constant base
acceleration ``a0`` (inertial) enter Eq. (44) as the base term ``(A (a0 - g)) . b``, a dead load of
the same form, ``d_X += (X (g - a0)) . b``,

and the residual and combined tangent are those of ``ReducedModel.evaluate``,

    R = C eta' + D eta + constant [+ M eta''] [+ f(eta)],
    J = cq D + cv C [+ ca M] [+ cq df/deta],

with the SVK force of :class:`flexdyn.models.reduced.tensors.ElasticTensors` in
its symmetric compact form: ``f = (K + B eta + T eta eta) eta`` and
``df/deta = K + 2 B eta + 3 T eta eta``, ``B eta`` and ``T eta eta`` from the
pairs ``i <= j`` (``numpy.triu_indices`` order).  The residual alone (the iterations on kept
factors, ``cq = 0``) takes the cubic term ``T eta eta eta`` from the tensor's sorted index triples
instead (:attr:`flexdyn.models.reduced.tensors.ElasticTensors.triples`: ``N x N(N+1)(N+2)/6``
entries, 30 x 4960 at ``N = 30``, against the ``P x P = 465 x 465`` of ``T eta eta``: a call 12-15 %
shorter on Example 1's 30 coordinates, interleaved medians on a loaded machine).  The readable numpy form,
``ReducedModel.evaluate``, is the oracle the tests compare the compiled loop with.
"""

import numpy as np

from ..protocol import REDUCED_FRAME

try:
    from numba import njit
except ImportError:  # the Python loop serves without numba
    njit = None

__all__ = ["available", "evaluate", "pack", "largest_in_groups", "reduced_arrays", "stresses", "von_mises"]

available = njit is not None

#: Entries of the header of :func:`pack`: sizes, switches, then the offsets of the arrays in ``data``.
N, PAIRS, INERTIA, ELASTIC, TURNING, SPIN, MASS, C1, D2, D1, H2, H1, LOAD, DEAD, K, B, T, T3 = range(18)


def _evaluate(t, q, v, a, cq, cv, ca, data, header, r, J):
    """Residual ``r`` and tangent ``J`` of the module docstring at time ``t``, from :func:`pack`'s arrays."""
    n, pairs = header[N], header[PAIRS]
    nn = n * n
    parameters = data[header[SPIN]:header[SPIN] + 3]
    w, wd = spin(parameters, t)
    w2 = w * w
    mass = data[header[MASS]:header[MASS] + nn].reshape((n, n))
    C1m = data[header[C1]:header[C1] + nn].reshape((n, n))
    D2m = data[header[D2]:header[D2] + nn].reshape((n, n))
    D1m = data[header[D1]:header[D1] + nn].reshape((n, n))
    h2, h1, load = data[header[H2]:header[H2] + n], data[header[H1]:header[H1] + n], data[header[LOAD]:header[LOAD] + n]
    applied = load.copy()
    if header[TURNING]:  # the dead load at the attitude of the angle turned
        theta = angle(parameters, t)
        dead = data[header[DEAD]:header[DEAD] + 3 * n].reshape((3, n))
        applied += dead[0] + np.cos(theta) * dead[1] + np.sin(theta) * dead[2]
    for i in range(n):
        ri = w2 * h2[i] + wd * h1[i] - applied[i]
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
    if cq == 0.0:  # the elastic part of J, cq df/deta, is zero: the force alone, its cubic term by triples
        triples = n * (n + 1) * (n + 2) // 6
        _add_force(q, K_, B_, data[header[T3]:header[T3] + n * triples].reshape((n, triples)), r)
        return
    T_ = data[header[T]:header[T] + pairs * pairs].reshape((pairs, pairs))
    _add_elastic(q, cq, K_, B_, T_, r, J)


def _elastic_parts(q, quadratic, cubic, b, c):
    """``b = B eta`` and ``c = T eta eta`` (N, N), symmetric, from the tensors as :func:`pack` packs them
    (:meth:`flexdyn.models.reduced.tensors.ElasticTensors._parts`)."""
    n, pairs = q.size, quadratic.shape[0]
    products = np.empty(pairs)  # eta_k eta_l, k <= l
    p = 0
    for k in range(n):
        for l in range(k, n):
            products[p] = q[k] * q[l]
            p += 1
    b_pairs, c_pairs = np.dot(quadratic, q), np.dot(cubic, products)  # BLAS, as ElasticTensors._parts
    p = 0
    for i in range(n):
        for j in range(i, n):
            b[i, j] = b[j, i] = b_pairs[p]
            c[i, j] = c[j, i] = c_pairs[p]
            p += 1


def _add_elastic(q, cq, linear, quadratic, cubic, r, J):
    """``r += f(eta)`` and ``J += cq df/deta`` (``J`` untouched when ``cq`` is zero): the SVK force of the module docstring from the tensors
    ``K`` (``linear``), ``B`` (``quadratic``, (pairs, N)) and ``T`` (``cubic``, (pairs, pairs)) as :func:`pack`
    packs them (what a reduced body of a system adds too, :mod:`flexdyn.models.system.kernels`)."""
    n = q.size
    b, c = np.empty((n, n)), np.empty((n, n))
    _elastic_parts(q, quadratic, cubic, b, c)
    for i in range(n):
        fi = 0.0
        for j in range(n):
            fi += (linear[i, j] + b[i, j] + c[i, j]) * q[j]
        r[i] += fi
    if cq == 0.0:  # the residual alone: J is not read (and may hold anything)
        return
    for i in range(n):
        for j in range(n):
            J[i, j] += cq * (linear[i, j] + 2.0 * b[i, j] + 3.0 * c[i, j])


def _add_force(q, linear, quadratic, triples, r):
    """``r += f(eta)`` (:func:`_add_elastic` without the tangent), its cubic term ``triples @ z`` of the monomials
    ``z = eta_a eta_b eta_c``, ``a <= b <= c`` in loop order (:attr:`ElasticTensors.triples`)."""
    n = q.size
    z = np.empty(triples.shape[1])
    t = 0
    for a in range(n):
        for b in range(a, n):
            ab = q[a] * q[b]
            for c in range(b, n):
                z[t] = ab * q[c]
                t += 1
    f = np.dot(triples, z)
    b_pairs = np.dot(quadratic, q)  # B eta (pairs i <= j), as _elastic_parts
    p = 0
    for i in range(n):
        for j in range(i, n):
            f[i] += b_pairs[p] * q[j]
            if j != i:
                f[j] += b_pairs[p] * q[i]
            p += 1
    for i in range(n):
        fi = f[i]
        for j in range(n):
            fi += linear[i, j] * q[j]
        r[i] += fi


def pack(spin_parameters, mass, coriolis, on_rate2, on_acceleration, h_rate2, h_acceleration, load, tensors,
         inertia=True, dead=None):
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
    dead : (3, N) array, optional
        ``d_P, d_C, d_S`` of the module docstring; None without a dead load.
    """
    n = mass.shape[0]
    pairs = n * (n + 1) // 2
    elastic = tensors is not None
    parts = [spin_parameters, mass, coriolis, on_rate2, on_acceleration, h_rate2, h_acceleration, load,
             np.zeros((3, n)) if dead is None else dead]
    if elastic:  # the cubic tensor with the multiplicity of its column pairs (ElasticTensors._t), and by triples
        parts += [tensors.linear, tensors.quadratic, tensors._t, tensors.triples]
    parts = [np.ascontiguousarray(p, dtype=float).ravel() for p in parts]
    offsets = list(np.cumsum([0] + [p.size for p in parts[:-1]]))
    offsets += [-1] * (13 - len(offsets))
    header = np.array([n, pairs, int(inertia), int(elastic), int(dead is not None), *offsets], dtype=np.int64)
    return np.concatenate(parts), header


def _largest_in_groups(Q, fields, starts, representatives, radii, out):
    """``out[k]``: the largest nodal ``|u|`` of ``u = fields Q[k]`` (``fields`` (nnodes, 3, N), nodes in
    groups ``starts[g]:starts[g + 1]``), exactly, skipping the groups whose bound
    ``|u_r| + sum_j radii[g, j] |Q[k, j]|`` (``r = representatives[g]``) does not exceed the largest value
    found (:class:`flexdyn.models.reduced.outputs.LargestDisplacement`); the groups in order of their bounds."""
    groups, n = starts.size - 1, Q.shape[1]
    bounds = np.empty(groups)
    for k in range(Q.shape[0]):
        q = Q[k]
        size = np.abs(q)
        largest = 0.0
        for g in range(groups):
            value = _magnitude(fields[representatives[g]], q, n)
            largest = max(largest, value)
            bounds[g] = value + np.dot(radii[g], size)
        for g in np.argsort(-bounds):
            if bounds[g] <= largest:
                break
            for i in range(starts[g], starts[g + 1]):
                largest = max(largest, _magnitude(fields[i], q, n))
        out[k] = largest


def _magnitude(X, q, n):
    """``|X q|`` of a (3, N) block."""
    squared = 0.0
    for c in range(3):
        u = 0.0
        for j in range(n):
            u += X[c, j] * q[j]
        squared += u * u
    return np.sqrt(squared)


def _stresses(H, lam, mu, linear, sigma, vm):
    """``sigma[p]``: the Cauchy stress ``F S F^T / det F`` (``S`` itself for the linear theory) of the
    displacement gradient ``H[p]`` (9, row-major; ``F = I + H``), ``S = lam tr(E) I + 2 mu E`` of the Green
    strain (``sym(H)`` for the linear theory), as the 6 components ``xx, yy, zz, yz, xz, xy``, and ``vm[p]``
    its von Mises value: what ``SolidModel.cauchy_stress``, ``pk2_stress`` and ``von_mises`` of
    :mod:`flexdyn.models.solid` give, written out in scalars."""
    for p in range(H.shape[0]):
        h = H[p]
        f00, f01, f02 = 1.0 + h[0], h[1], h[2]
        f10, f11, f12 = h[3], 1.0 + h[4], h[5]
        f20, f21, f22 = h[6], h[7], 1.0 + h[8]
        e00, e11, e22 = h[0], h[4], h[8]
        e12, e02, e01 = 0.5 * (h[5] + h[7]), 0.5 * (h[2] + h[6]), 0.5 * (h[1] + h[3])
        if not linear:  # + H^T H / 2
            e00 += 0.5 * (h[0] * h[0] + h[3] * h[3] + h[6] * h[6])
            e11 += 0.5 * (h[1] * h[1] + h[4] * h[4] + h[7] * h[7])
            e22 += 0.5 * (h[2] * h[2] + h[5] * h[5] + h[8] * h[8])
            e12 += 0.5 * (h[1] * h[2] + h[4] * h[5] + h[7] * h[8])
            e02 += 0.5 * (h[0] * h[2] + h[3] * h[5] + h[6] * h[8])
            e01 += 0.5 * (h[0] * h[1] + h[3] * h[4] + h[6] * h[7])
        volumetric = lam * (e00 + e11 + e22)
        s00, s11, s22 = volumetric + 2.0 * mu * e00, volumetric + 2.0 * mu * e11, volumetric + 2.0 * mu * e22
        s12, s02, s01 = 2.0 * mu * e12, 2.0 * mu * e02, 2.0 * mu * e01
        if not linear:  # F S F^T / det F
            a00, a01, a02 = f00 * s00 + f01 * s01 + f02 * s02, f00 * s01 + f01 * s11 + f02 * s12, f00 * s02 + f01 * s12 + f02 * s22
            a10, a11, a12 = f10 * s00 + f11 * s01 + f12 * s02, f10 * s01 + f11 * s11 + f12 * s12, f10 * s02 + f11 * s12 + f12 * s22
            a20, a21, a22 = f20 * s00 + f21 * s01 + f22 * s02, f20 * s01 + f21 * s11 + f22 * s12, f20 * s02 + f21 * s12 + f22 * s22
            det = f00 * (f11 * f22 - f12 * f21) - f01 * (f10 * f22 - f12 * f20) + f02 * (f10 * f21 - f11 * f20)
            s00, s11, s22 = ((a00 * f00 + a01 * f01 + a02 * f02) / det, (a10 * f10 + a11 * f11 + a12 * f12) / det,
                             (a20 * f20 + a21 * f21 + a22 * f22) / det)
            s12, s02, s01 = ((a10 * f20 + a11 * f21 + a12 * f22) / det, (a00 * f20 + a01 * f21 + a02 * f22) / det,
                             (a00 * f10 + a01 * f11 + a02 * f12) / det)
        out = sigma[p]
        out[0], out[1], out[2], out[3], out[4], out[5] = s00, s11, s22, s12, s02, s01
        mean = (s00 + s11 + s22) / 3.0
        d0, d1, d2 = s00 - mean, s11 - mean, s22 - mean
        vm[p] = np.sqrt(1.5 * (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (s12 * s12 + s02 * s02 + s01 * s01)))


def _von_mises(S, out):
    """``out[p]``: the von Mises value ``sqrt(3/2 dev S : dev S)`` of ``S[p]``, a symmetric tensor by its 6
    components ``xx, yy, zz, yz, xz, xy``."""
    for p in range(S.shape[0]):
        s = S[p]
        mean = (s[0] + s[1] + s[2]) / 3.0
        d0, d1, d2 = s[0] - mean, s[1] - mean, s[2] - mean
        out[p] = np.sqrt(1.5 * (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])))


if available:
    from ...kinematics.compiled import angle, spin
    from ...solvers.kernel import KERNEL

    _elastic_parts = njit(cache=True, nogil=True)(_elastic_parts)
    _add_elastic = njit(cache=True, nogil=True)(_add_elastic)
    _add_force = njit(cache=True, nogil=True)(_add_force)
    evaluate = njit(KERNEL, cache=True, nogil=True)(_evaluate)
    _magnitude = njit(cache=True, nogil=True)(_magnitude)
    largest_in_groups = njit("void(float64[:, ::1], float64[:, :, ::1], int64[::1], int64[::1], float64[:, ::1], "
                             "float64[::1])", cache=True, nogil=True)(_largest_in_groups)
    stresses = njit("void(float64[:, ::1], float64, float64, boolean, float64[:, ::1], float64[::1])", cache=True,
                    nogil=True)(_stresses)
    von_mises = njit("void(float64[:, ::1], float64[::1])", cache=True, nogil=True)(_von_mises)
else:
    evaluate = largest_in_groups = stresses = von_mises = _add_elastic = _elastic_parts = _add_force = None


def reduced_arrays(mass, first_moment, second_moment, load_force, load_moment, load_moments, b, h, G, mass_matrix,
                   load, tensors, inertia=True):
    """``(REDUCED_FRAME, data, header)`` of a reduced body (:func:`_reduced`): ``m``, ``s0`` (3), ``P0`` (3, 3),
    ``F_load``, ``M0`` (3), ``M1`` (3, N), ``b`` (3, N), ``h`` (3, 3, N), ``G`` (3, 3, N, N), ``M`` (N, N), the
    projected loads (N), the elastic tensors (:class:`flexdyn.models.reduced.tensors.ElasticTensors`, None
    when the elastic term is off) and whether the relative inertia is on."""
    n = np.shape(b)[1]
    parts = [[mass], first_moment, second_moment, load_force, load_moment, load_moments, b, h, G, mass_matrix, load]
    if tensors is not None:  # as flexdyn.models.reduced.kernels.pack
        parts += [tensors.linear, tensors.quadratic, tensors._t]
    parts = [np.ascontiguousarray(p, dtype=float).ravel() for p in parts]
    offsets = list(np.cumsum([0] + [p.size for p in parts[:-1]]))
    offsets += [-1] * (14 - len(offsets))
    header = np.array([n, int(inertia), int(tensors is not None), n * (n + 1) // 2, *offsets], dtype=np.int64)
    return REDUCED_FRAME, np.concatenate(parts), header
