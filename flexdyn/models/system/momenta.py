"""Compiled momenta and energies of a system's bodies (numba), for ``system.csv`` a block of rows at a time.

A body's momentum ``(p, h_0)`` (the momentum, and the angular momentum about its frame origin, body
components) and its kinetic energy ``T`` are read from its mass matrix on the speeds
``u = (r_0' (body components), omega, q')``, which is the partials of its rows and wrench by the
accelerations ``(a0, omega', q'')`` (:meth:`flexdyn.models.system.SystemModel.system_history`):

    (p, h_0) = W_s[:, (a0, omega')] u_f + W_J q',   g = r_s[:, (a0, omega')] u_f + J q',
    T = (u_f . (p, h_0) + q' . g) / 2,

``u_f = (r_0', omega)`` the frame's speeds.  :func:`body_momenta` takes those partials from the body kernels
of the system's compiled kernel (:func:`flexdyn.models.system.kernels._rigid`, ``_reduced``, ``_beam``,
at ``(cq, cv, ca) = (0, 0, 1)``: their mass columns do not depend on the frame state, which is passed as
zero) on the body's compiled arrays (:meth:`~flexdyn.models.protocol.Body.frame_kernel`), with the first
moment ``s`` (read from ``dM/da0 = s~``), the mass, and the strain energy of the body's elastic forces:

- a reduced body's ``U = eta . (K / 2 + B eta / 3 + T eta eta / 4) . eta``
  (:meth:`flexdyn.models.reduced.tensors.ElasticTensors.energy`);
- a planar beam's ``U = q . K q / 2 + sum_g w EA (u' + u'^2 / 2 + v'^2 / 2)^2 / 2`` over its quadrature
  points (:meth:`flexdyn.models.beam.BeamModel.strain_energy`);
- a rigid body's none.

:data:`KINDS` are the body kinds it covers; a system reads the others' from ``frame_rows`` row by row.
"""

import numpy as np

from . import kernels
from ..reduced import kernels as reduced_kernels
from ..protocol import BEAM_FRAME as BEAM, REDUCED_FRAME as REDUCED, RIGID_FRAME as RIGID

try:
    from numba import njit
except ImportError:
    njit = None

__all__ = ["available", "KINDS", "body_momenta"]

#: Whether the compiled momenta can run here.
available = kernels.available
#: The body kinds (:meth:`~flexdyn.models.protocol.Body.frame_kernel`) whose momenta are compiled.
KINDS = (RIGID, REDUCED, BEAM)


def _reduced_energy(data, hb, q):
    """A reduced body's strain energy (J) from its packed elastic tensors (:func:`reduced_arrays`)."""
    if not hb[2]:
        return 0.0
    n, pairs = hb[0], hb[3]
    linear = data[hb[15]:hb[15] + n * n].reshape((n, n))
    quadratic = data[hb[16]:hb[16] + pairs * n].reshape((pairs, n))
    cubic = data[hb[17]:hb[17] + pairs * pairs].reshape((pairs, pairs))
    b, c = np.empty((n, n)), np.empty((n, n))
    reduced_parts(q, quadratic, cubic, b, c)
    U = 0.0
    for i in range(n):
        for j in range(n):
            U += q[i] * (0.5 * linear[i, j] + b[i, j] / 3.0 + c[i, j] / 4.0) * q[j]
    return U


def _beam_energy(data, hb, q):
    """A planar beam's strain energy (J) from its packed arrays (:func:`flexdyn.models.beam.kernels.pack`)."""
    n, nq, nu, ndu = hb[0], hb[1], hb[2], hb[3]
    K = data[hb[4]:hb[4] + n * n].reshape((n, n))
    U = 0.0
    for i in range(n):
        x = 0.0
        for j in range(n):
            x += K[i, j] * q[j]
        U += 0.5 * q[i] * x
    if nu < 0:
        return U
    Du = data[hb[6]:hb[6] + nq * ndu].reshape((nq, ndu))
    Dv = data[hb[7]:hb[7] + nq * (n - ndu)].reshape((nq, n - ndu))
    wEA = data[hb[8]:hb[8] + nq]
    for g in range(nq):
        du, dv = 0.0, 0.0
        for j in range(nu):
            du += Du[g, j] * q[j]
        for j in range(n - ndu):
            dv += Dv[g, j] * q[nu + j]
        strain = du + 0.5 * du * du + 0.5 * dv * dv
        U += 0.5 * wEA[g] * strain * strain
    return U


def _body_momenta(kind, data, hb, Q, V, U, ph, T, first, mass, energy):
    """Per row ``k`` of the body's coordinates ``Q``, rates ``V`` (m, n) and frame speeds ``U`` (m, 6: the
    origin's velocity and the angular velocity, body components): ``ph[k]`` = ``(p, h_0)``, ``T[k]``,
    ``first[k]`` = ``s``, ``mass[k]`` and ``energy[k]`` = ``U`` (the module's docstring)."""
    rows, n = Q.shape
    tangent = rows > 0  # a boolean the compiler does not fold: a literal True would compile the body kernels twice
    zero3, a = np.zeros(3), np.zeros(n)
    r, J, W, WJ = np.empty(n), np.empty((n, n)), np.empty(6), np.empty((6, n))
    rs, Ws = np.empty((n, 9)), np.empty((6, 9))
    for k in range(rows):
        q, v, u = Q[k], V[k], U[k]
        if kind == RIGID:
            rigid(data, zero3, zero3, zero3, W, Ws, tangent)
        elif kind == REDUCED:
            reduced(data, hb, q, v, a, 0.0, 0.0, 1.0, zero3, zero3, zero3, tangent, r, J, W, WJ, rs, Ws)
        else:
            beam(data, hb, q, v, a, 0.0, 0.0, 1.0, zero3, zero3, zero3, tangent, r, J, W, WJ, rs, Ws)
        twice = 0.0
        for i in range(6):  # the frame state's columns (omega, omega', a0): a0 takes r_0', omega' takes omega
            x = 0.0
            for c in range(3):
                x += Ws[i, 6 + c] * u[c] + Ws[i, 3 + c] * u[3 + c]
            for j in range(n):
                x += WJ[i, j] * v[j]
            ph[k, i] = x
            twice += u[i] * x
        for i in range(n):
            x = 0.0
            for c in range(3):
                x += rs[i, 6 + c] * u[c] + rs[i, 3 + c] * u[3 + c]
            for j in range(n):
                x += J[i, j] * v[j]
            twice += v[i] * x
        T[k] = 0.5 * twice
        first[k, 0], first[k, 1], first[k, 2] = Ws[5, 7], -Ws[5, 6], Ws[4, 6]  # dM/da0 = s~
        mass[k] = Ws[0, 6]
        if kind == REDUCED:
            energy[k] = _reduced_energy(data, hb, q)
        elif kind == BEAM:
            energy[k] = _beam_energy(data, hb, q)
        else:
            energy[k] = 0.0


def body_momenta(body_kernel, Q, V, U):
    """``(ph, T, first, mass, energy)`` of a body at each row (the module's docstring): ``body_kernel`` its
    :meth:`~flexdyn.models.protocol.Body.frame_kernel` ``(kind, data, header)`` (a kind of :data:`KINDS`),
    ``Q``, ``V`` (m, n) its coordinates and rates, ``U`` (m, 6) its frame's speeds (body components);
    (m, 6), (m,), (m, 3), (m,), (m,) arrays."""
    kind, data, header = body_kernel
    rows = len(Q)
    ph, T, first = np.empty((rows, 6)), np.empty(rows), np.empty((rows, 3))
    mass, energy = np.empty(rows), np.empty(rows)
    contiguous = np.ascontiguousarray
    _compiled(int(kind), data, header, contiguous(Q, float), contiguous(V, float), contiguous(U, float),
              ph, T, first, mass, energy)
    return ph, T, first, mass, energy


if available:
    _options = {"cache": True, "nogil": True}
    rigid, reduced, beam = kernels._rigid, kernels._reduced, kernels._beam
    reduced_parts = reduced_kernels._elastic_parts
    _reduced_energy, _beam_energy = njit(**_options)(_reduced_energy), njit(**_options)(_beam_energy)
    _compiled = njit(**_options)(_body_momenta)
else:
    _compiled = None
