"""The 3D beam as a body of a system (:class:`flexdyn.models.protocol.Body`): its rows in a frame state
given, the force and moment it puts on its frame, and where a joint sits on it.

The wrench is Eq. (51) on the frame's partial velocities (Eq. 57): a virtual translation ``delta r_0``
moves every node by it, a virtual turn ``delta phi`` moves node ``j`` by ``delta phi x x_j`` and turns
its section by ``delta phi``, so with the assembled nodal residuals ``(R_u, R_phi)_j`` of
:meth:`flexdyn.models.beam3d.Beam3DModel.element_residuals` (less the applied loads; the clamped root's
node included, before the map ``T(theta)`` of the rotation rows) and the deformed nodes ``x_j = X_j + u_j``

    F = sum_j R_u,j,        M = sum_j (x_j x R_u,j + R_phi,j)

(body components, about the frame origin).  The elastic forces drop out of both sums exactly: ``sum_j N_j'
= 0`` and ``sum_j x_j N_j' = r'`` on the isoparametric elements, so they do no work on a rigid motion of the
frame, as the protocol asks.  Their derivatives by the coordinates and by the frame state ``s = (omega,
omega', a0)`` are complex-step derivatives (Squire & Trapp 1998), exact to round-off, as the model's own
tangent: one batched evaluation along every coordinate and one along each of the nine frame components.
"""

import numpy as np

from ...errors import SceneError
from ..protocol import Attachment, FrameRows
from . import kernels
from .so3 import exp_map, skew, tangent as tangent_map

__all__ = ["frame_rows", "attachment", "turn_attachments"]


def _factors(model, omega, omega_dot, base):
    """:meth:`~flexdyn.models.beam3d.Beam3DModel.frame_factors` of a frame state, real or complex, or of a batch
    of them (rows (B, 3) of each; no gravity: a system's body is built without it, the system folds it into
    ``base``)."""
    c = model._switches  # coriolis, centrifugal_d, euler_d, centrifugal_r0, euler_r0, base_translation
    S, Sd = skew(omega), skew(omega_dot)
    S2 = S @ S
    return (2.0 * c[0]) * S, c[1] * S2 + c[2] * Sd, c[3] * S2 + c[4] * Sd, c[5] * base, omega, omega_dot


def _element_wrenches(model, Re, Qe):
    """``(F, M)`` (..., elements, 6) of element residuals ``Re`` at element coordinates ``Qe`` (..., elements,
    p + 1, 6): each element's share of the sums of the module's docstring."""
    x = model.X[model.mesh.connectivity] + Qe[..., :3]
    return np.concatenate([Re[..., :3].sum(axis=-2), (np.cross(x, Re[..., :3]) + Re[..., 3:]).sum(axis=-2)], axis=-1)


def _load_wrench(model, Q, attitude):
    """The applied loads' ``-(F, M)`` (6,) at the coordinates ``Q`` (nodes, 6), and the nodal forces (nodes, 3)."""
    L = model._loads(attitude)
    x = model.X + Q[:, :3]
    return -np.concatenate([L[:, :3].sum(axis=0), (np.cross(x, L[:, :3]) + L[:, 3:]).sum(axis=0)]), L[:, :3]


def frame_rows(model, frame, q, v, a, cq, cv, ca, tangent=True):
    """:meth:`flexdyn.models.protocol.Body.frame_rows` of ``model`` (a
    :class:`~flexdyn.models.beam3d.Beam3DModel` built with every frame term and without gravity): its rows and
    tangent are :meth:`~flexdyn.models.beam3d.Beam3DModel.evaluate_in_frame`'s, the wrench and its blocks those
    of the module's docstring, by complex steps on the elements as the model's tangent (one batch: along each
    element coordinate, then along each of the nine frame components)."""
    if model._gravity_on or "base_translation" not in model._on:
        raise ValueError("a system's 3D beam is built with every frame term and without gravity")
    r, J = model.evaluate_in_frame(frame, q, v, a, cq, cv, ca, tangent)
    state = np.concatenate([np.asarray(frame.omega, float), np.asarray(frame.omega_dot, float),
                            np.asarray(frame.base_acceleration, float)])
    attitude = np.asarray(frame.attitude, float)
    Q, V, A = model._full(q), model._full(v), model._full(a)
    conn = model.mesh.connectivity
    loads, nodal_loads = _load_wrench(model, Q, attitude)
    if not tangent:
        factors = _factors(model, state[:3], state[3:6], state[6:])
        Re = model.element_residuals(Q[conn], V[conn], A[conn], factors)
        return FrameRows(r, None, _element_wrenches(model, Re, Q[conn]).sum(axis=0) + loads, None, None, None)
    d = model._directions  # (nd, 1, p + 1, 6): the complex step along each element coordinate
    nd, h = len(d), kernels.STEP
    steps = np.concatenate([d, np.zeros((9,) + d.shape[1:])])
    S = np.repeat(state[None].astype(complex), nd + 9, axis=0)
    S[nd + np.arange(9), np.arange(9)] += 1j * h
    wide = [x[:, None, None] for x in _factors(model, S[:, :3], S[:, 3:6], S[:, 6:])]
    Qe = Q[conn] + cq * steps
    Re = model.element_residuals(Qe, V[conn] + cv * steps, A[conn] + ca * steps, wide)  # (nd + 9, ne, p + 1, 6)
    We = _element_wrenches(model, Re, Qe)  # (nd + 9, ne, 6)
    W = We[0].real.sum(axis=0) + loads
    # by the coordinates: each element's columns, the root node's dropped; the loads' moment arms x_j
    WJ = np.zeros((6, model.ndof + 6))
    np.add.at(WJ.T, model._edofs.ravel(), np.moveaxis(We[:nd].imag / h, 0, 1).reshape(-1, 6))
    WJ = WJ[:, 6:].reshape(6, -1, 6)
    WJ[3:, :, :3] += cq * np.moveaxis(skew(nodal_loads[1:]), 0, 1)  # d(-x_j x L_j)/du_j = L_j~
    WJ = WJ.reshape(6, -1)
    # by the frame state
    R = np.zeros((9, model.mesh.nodes, 6))
    for k in range(conn.shape[1]):  # an element's k-th nodes are distinct: no repeated index
        R[:, conn[:, k]] += Re[nd:, :, k].imag / h
    rows = R[:, 1:]
    rows[..., 3:] = np.einsum("nij,knj->kni", tangent_map(Q[1:, 3:]), rows[..., 3:])
    return FrameRows(r, J, W, WJ, rows.reshape(9, -1).T, We[nd:].imag.sum(axis=1).T / h)


def attachment(model, at, source=None, key=None):
    """Where a joint sits on the 3D beam (:class:`flexdyn.models.protocol.Attachment` on the rotation group): at a
    point ``[x, y, z]`` of the reference line, or ``{"boundary": "root" | "tip"}``; the point moves with the
    displacement there and turns with the section, ``exp(theta~) R_n``, the increment ``theta`` interpolated
    as the probes' and ``R_n`` (the section's turn from the undeformed one at the last accepted step) moved on
    :meth:`~flexdyn.models.beam3d.Beam3DModel.accept` (:func:`turn_attachments`)."""
    length = model.line.length
    if isinstance(at, dict):
        names = {"root": 0.0, "tip": length}
        if at.get("boundary") not in names:
            raise SceneError(f"a 3D beam's boundaries are 'root' and 'tip', got {at!r}", source=source, key=key)
        s = names[at["boundary"]]
    else:
        s = _arc_length(model.line, np.asarray(at, dtype=float), source, key)
    element, shape, _ = model.mesh.at([s])
    N, G = np.zeros((3, model.ndof)), np.zeros((3, model.ndof))
    for node, value in zip(model.mesh.connectivity[element[0]], shape[0]):
        if node > 0:  # the clamped root's node has no coordinates
            N[:, 6 * (node - 1):6 * node - 3] += value * np.eye(3)
            G[:, 6 * node - 3:6 * node] += value * np.eye(3)
    reference = np.eye(3)
    model._attached.append((element[0], shape[0], reference))
    return Attachment(model.line.position([s])[0], N, G, np.zeros((3, model.ndof)), reference)


def _arc_length(line, point, source, key):
    """The arc length ``s`` (m) of a point on the reference line, or a scene error naming ``key``."""
    samples = np.linspace(0.0, line.length, 2001)
    gaps = np.linalg.norm(line.position(samples) - point, axis=1)
    i = int(np.argmin(gaps))
    lo, hi = samples[max(i - 1, 0)], samples[min(i + 1, len(samples) - 1)]
    for _ in range(60):  # golden-section search of the nearest point between the neighbouring samples
        a, b = hi - 0.618034 * (hi - lo), lo + 0.618034 * (hi - lo)
        if np.linalg.norm(line.position([a])[0] - point) < np.linalg.norm(line.position([b])[0] - point):
            hi = b
        else:
            lo = a
    s = 0.5 * (lo + hi)
    gap = float(np.linalg.norm(line.position([s])[0] - point))
    if gap > 1e-6 * line.length:
        start, end = line.position([0.0, line.length])
        raise SceneError(f"the point {list(point)} is off the 3D beam's reference line ({gap:.3g} m from it; "
                         f"the line runs from {list(np.round(start, 6))} to {list(np.round(end, 6))})",
                         source=source, key=key)
    return float(s)


def turn_attachments(model, Q):
    """Move the attachments' reference turns by the step's rotations ``exp(theta)`` at their points, ``Q`` (nodes,
    6) the full coordinates before ``theta`` is zeroed (what the model's accept does to its probes)."""
    conn = model.mesh.connectivity
    for element, shape, reference in model._attached:
        reference[:] = exp_map(shape @ Q[conn[element], 3:]) @ reference
