"""A solid's supports as a linear constraint ``u = T q`` on its nodal displacements.

A support fixes directions of the displacement at the nodes of a named boundary:
``clamped`` all three, the components ``x``, ``y``, ``z`` the body axes, and
``sliding`` and ``pinned`` directions set by the boundary's own plane
(:func:`fixed_directions`).  Each node ``n`` has an orthonormal frame ``B_n``
(columns in body components) whose first columns span its fixed directions; its
coordinates are the components ``u_n . b_j`` along the others.  The prolongation
``T`` (3 nodes x ndof, sparse, orthonormal columns) takes the coordinates to the
nodal displacements, ``u = T q``, and a model's residual, tangent and mass on the
coordinates are ``T^T R``, ``T^T K T`` and ``T^T M T`` (:class:`Supports`).

A node whose fixed directions are all body axes keeps ``B_n = I``, so that there
``T`` selects components: the plain elimination of coordinates, which is what an
axis-aligned support (and every node off a support) is.  Only the nodes of a
support whose directions are oblique to the body axes carry a turned frame, and
only the element tangents and mass entries that touch them are turned
(:meth:`Supports.element_frames`, :meth:`Supports.turned`).
"""

import numpy as np
import scipy.sparse as sp
from skfem import FacetBasis

from ...errors import SceneError
from ...kinematics.motion import AxisSpin
from ...kinematics.moving_axis import Precession

__all__ = ["Supports", "fixed_directions", "FIXES", "FLAT"]

#: What a support can fix on a named boundary (``fixed`` values, ``solid.fix`` entries).
FIXES = ("clamped", "sliding", "pinned", "x", "y", "z", "xy", "xz", "yz", "xyz")
#: Relative size below which a face is planar, or a direction lies in a plane or along an axis.
FLAT = 1e-8


class Supports:
    """The constraint ``u = T q`` of a solid's supports.

    Parameters
    ----------
    nodes : int
        The solid's number of nodes (dof ``3 node + component``).
    axes : (nodes, 3) bool array
        The body components fixed at each node.
    oblique : list of (int array, (3,) array)
        Further fixed directions: the nodes and the unit vector (body components), not a body axis.

    Attributes
    ----------
    free : (ndof,) int array
        The free local coordinates, ``3 node + j`` with ``j`` the column of ``B_n``.
    prolongation : scipy.sparse.csr_matrix (3 nodes, ndof)
        ``T``: orthonormal columns, a unit vector of a body axis at every node whose frame is ``I``.
    """

    def __init__(self, nodes, axes, oblique):
        fixed = np.array(axes, dtype=bool)
        directions = {}
        for members, direction in oblique:
            for n in np.asarray(members).tolist():
                directions.setdefault(n, []).append(direction)
        turned, frames = [], []
        for n, extra in sorted(directions.items()):
            D = np.vstack([np.eye(3)[fixed[n]], *extra])
            _, s, Vt = np.linalg.svd(D)
            rank = int(np.count_nonzero(s > FLAT * s[0]))
            fixed[n] = np.arange(3) < rank
            if rank < 3:  # B_n = Vt^T: its first ``rank`` columns span the fixed directions
                turned.append(n)
                frames.append(Vt.T)
        self.turned_nodes = np.array(turned, dtype=np.int64)
        self.frames = np.array(frames).reshape(-1, 3, 3)
        self._slot = np.full(nodes, -1)
        self._slot[self.turned_nodes] = np.arange(self.turned_nodes.size)
        self.free = np.flatnonzero(~fixed.ravel())
        node, j = np.divmod(self.free, 3)
        slot = self._slot[node]
        plain = slot < 0
        columns = np.arange(self.free.size)
        # a plain coordinate is the body component j; a turned one the column j of B_n
        rows = np.concatenate([self.free[plain], (3 * node[~plain, None] + np.arange(3)).ravel()])
        cols = np.concatenate([columns[plain], np.repeat(columns[~plain], 3)])
        values = np.concatenate([np.ones(plain.sum()), self.frames[slot[~plain], :, j[~plain]].ravel()])
        self.prolongation = sp.csr_matrix((values, (rows, cols)), shape=(3 * nodes, self.free.size))

    def full(self, q):
        """The nodal displacements (nodes, 3), body components, of the coordinates ``q``: ``T q``, formed
        as the coordinates in place with the turned nodes' frames applied (on the residual's path, so
        without a sparse product; :attr:`prolongation` serves where a matrix is wanted)."""
        out = np.zeros(self._slot.size * 3)
        out[self.free] = q
        out = out.reshape(-1, 3)
        if self.turned_nodes.size:
            out[self.turned_nodes] = np.einsum("nij,nj->ni", self.frames, out[self.turned_nodes])
        return out

    def restrict(self, x):
        """``T^T x`` of a nodal field ``x`` (nodes, 3) or (3 nodes,) (forces: the generalized forces;
        a field of displacements: its components on the coordinates)."""
        x = np.reshape(x, (-1, 3))
        if self.turned_nodes.size:
            x = x.copy()
            x[self.turned_nodes] = np.einsum("nji,nj->ni", self.frames, x[self.turned_nodes])
        return x.ravel()[self.free]

    def frames_of(self, nodes):
        """``B_n`` of each node of the int array ``nodes`` (..., 3, 3): the identity off the turned nodes."""
        out = np.broadcast_to(np.eye(3), (*np.shape(nodes), 3, 3)).copy()
        slot = self._slot[nodes]
        out[slot >= 0] = self.frames[slot[slot >= 0]]
        return out

    def element_frames(self, elements):
        """``(which, B)``: the elements of ``elements`` (nel, nloc) with a turned node and their nodes'
        frames (k, nloc, 3, 3); None when there are none."""
        which = np.flatnonzero((self._slot[elements] >= 0).any(axis=1))
        return (which, self.frames_of(elements[which])) if which.size else None

    @staticmethod
    def turn_tangents(K, frames):
        """``B^T K B`` of element tangents ``K`` (k, nloc, 3, nloc, 3) with their nodes' frames ``frames``
        (k, nloc, 3, 3): the tangents on the coordinates of :attr:`free`."""
        return np.einsum("eaji,eajbl,eblk->eaibk", frames, K, frames, optimize=True)

    def turned(self, rows, cols):
        """The mask of the node pairs ``(rows, cols)`` with a turned node (a mass entry to turn)."""
        return (self._slot[rows] >= 0) | (self._slot[cols] >= 0)


def fixed_directions(mesh, basis, X, motion, fixed, boundary):
    """``(axes, oblique)`` of :class:`Supports` for the supports ``fixed`` (boundary name -> one of
    :data:`FIXES`).

    ``sliding`` and ``pinned`` are defined by the boundary's own plane (:func:`face`): ``sliding``
    fixes the displacement along its normal on every node, and the in-plane displacement ``u . t``
    along each principal axis ``t`` of its area on the nodes of the centre line normal to ``t`` (so
    that the face can contract freely, as beam theory assumes); ``pinned`` fixes the translations on
    the hinge line through the face's centroid along the motion's spin axis, which must lie in the
    face's plane.  A direction within :data:`FLAT` of a body axis is that axis.  A centre line
    without nodes holds nothing (a disk's cut through its hole leaves the translation along it to
    spin softening: tests/test_solid_disk.py); a face with neither is refused.

    Parameters
    ----------
    mesh, basis : skfem.Mesh, skfem.Basis
    X : (nodes, 3) array
        The node positions.
    motion : flexdyn.kinematics.motion.RigidMotion
        Its spin axis is a ``pinned`` support's hinge.
    fixed : dict
    boundary : callable
        Name -> the boundary's facets (SceneError when the mesh has none of that name).
    """
    axes = np.zeros((basis.N, 3), dtype=bool)
    oblique = []
    span = np.ptp(X, axis=0).max()

    def fix(members, direction):
        i = int(np.argmax(np.abs(direction)))
        if abs(direction[i]) > 1.0 - FLAT:
            axes[members, i] = True
        else:
            oblique.append((members, direction))

    for name, kind in fixed.items():
        facets = boundary(name)
        nodes = basis.get_dofs(facets).flatten()
        x = X[nodes]
        if kind == "clamped":
            axes[nodes] = True
        elif set(kind) <= set("xyz"):  # the named components on every node
            for c in kind:
                axes[nodes, "xyz".index(c)] = True
        elif kind in ("sliding", "pinned"):
            centre, normal, in_plane = face(mesh, basis, name, facets, x)

            def across(direction):
                """The face's nodes on its centre line normal to ``direction`` (in the face)."""
                return nodes[np.abs((x - centre) @ direction) < 1e-9 * span]

            if kind == "sliding":
                if in_plane is None:
                    in_plane = diameters(name, nodes, x, centre, normal, across)
                lines = [across(t) for t in in_plane]
                if not any(line.size for line in lines):
                    raise SceneError(f"sliding boundary {name!r} has no nodes on either centre line of its "
                                     f"face (through its centroid {np.round(centre, 9).tolist()} along "
                                     f"{np.round(in_plane[0], 6).tolist()} and {np.round(in_plane[1], 6).tolist()}), "
                                     "so nothing holds its in-plane motion: use a mesh with nodes there, or "
                                     "clamped", key="supports")
                fix(nodes, normal)
                for line, t in zip(lines, in_plane):
                    fix(line, t)
            else:
                k = spin_axis(motion, name)
                if abs(k @ normal) > FLAT:
                    raise SceneError(f"pinned boundary {name!r}: its hinge is the line through the face's "
                                     f"centroid along the spin axis {np.round(k, 6).tolist()}, which is not "
                                     f"in the face's plane (normal {np.round(normal, 6).tolist()}): the "
                                     "hinge is ambiguous; use clamped or solid.fix components", key="supports")
                line = across(np.cross(normal, k))
                if line.size == 0:
                    raise SceneError(f"pinned boundary {name!r} has no nodes on its hinge line (through its "
                                     f"centroid {np.round(centre, 9).tolist()} along the spin axis)",
                                     key="supports")
                axes[line] = True
        else:
            raise ValueError(f"unknown support {kind!r}")
    return axes, oblique


def diameters(name, nodes, x, centre, normal, across):
    """The in-plane axes ``(t1, t2)`` of a round face (nodes ``nodes`` at ``x``), which its area does not
    define: ``t2`` towards the first node (in the mesh's order, which turning the mesh keeps) off the
    centroid whose perpendicular diameter also passes through a node, so that both centre lines
    hold (a circle's or a regular polygon's nodes on two perpendicular diameters, or on one and
    the centre).  SceneError (exit 2) when no node has one.

    ``across(t)``: the face's nodes on its centre line normal to ``t``.
    """
    offsets = x - centre
    distance = np.linalg.norm(offsets, axis=1)
    for k in np.argsort(nodes, kind="stable"):
        if distance[k] <= 1e-6 * distance.max():
            continue
        t2 = offsets[k] / distance[k]
        t1 = np.cross(normal, t2)
        if across(t2).size:
            return t1, t2
    raise SceneError(f"sliding boundary {name!r} is round (its area's second and fourth moments are the same "
                     "about every axis in its plane), and no two perpendicular diameters of it pass through "
                     "nodes, so the centre lines on which its in-plane displacement is held are not defined: "
                     "use clamped, or solid.fix components", key="supports")


def face(mesh, basis, name, facets, points):
    """``(centre, normal, axes)`` of the boundary ``name`` (its ``facets``, nodes at ``points``): its
    centroid, unit normal and the two axes in its plane on whose centre lines a ``sliding`` support
    holds the in-plane displacement (None for a round face).

    The normal is the smallest eigenvector of the second moment ``J = int (x - c)(x - c)^T dA``
    over the facets, the axes its other two (the principal axes of the area).  Where the two
    in-plane moments are equal (a square), the axes are those about which the fourth moment
    ``int ((x - c) . t)^4 dA`` is smallest (a square's edges): in complex coordinates ``p`` of
    the plane it is ``const + Re(S4 exp(-4 i theta)) / 8``, ``S4 = int p^4 dA``, least at ``4 theta
    = arg S4 + pi``; a face with ``S4 = 0`` too is round (a circle, a regular triangle or hexagon:
    :func:`diameters`).  SceneError (exit 2) when the face is not
    planar: a node off the plane by more than :data:`FLAT` of the face's size.
    """
    fb = FacetBasis(mesh, basis.elem, facets=facets, intorder=4)
    w = fb.dx.ravel()
    xq = np.asarray(fb.global_coordinates()).reshape(3, -1).T
    centre = w @ xq / w.sum()
    J = (xq - centre).T @ ((xq - centre) * w[:, None])
    moments, vectors = np.linalg.eigh(J)  # ascending: the normal first
    normal = vectors[:, 0]
    size = float(np.ptp(points, axis=0).max())
    off = float(np.abs((points - centre) @ normal).max())
    if off > FLAT * size:
        raise SceneError(f"the support on boundary {name!r} needs a planar face: its nodes lie up to "
                         f"{off:.3g} m off its mean plane (normal {np.round(normal, 6).tolist()})",
                         key="supports")
    if moments[2] - moments[1] > 1e-6 * moments[2]:
        return centre, normal, (vectors[:, 1], vectors[:, 2])
    u, v = vectors[:, 1], vectors[:, 2]
    p = (xq - centre) @ u + 1j * ((xq - centre) @ v)
    S4 = w @ p**4
    if abs(S4) <= 1e-6 * (w @ np.abs(p) ** 4):
        return centre, normal, None
    theta = 0.25 * (np.angle(S4) + np.pi)
    t = np.cos(theta) * u + np.sin(theta) * v
    return centre, normal, (t, np.cross(normal, t))


def spin_axis(motion, name):
    """The motion's spin axis (body components), which a ``pinned`` support on ``name`` hinges about."""
    if isinstance(motion, (AxisSpin, Precession)):
        return np.asarray(motion.axis, dtype=float)
    raise SceneError(f"pinned boundary {name!r} hinges about the spin axis, and the motion "
                     f"{type(motion).__name__} has none (motion.axis of a spin or precession)",
                     key="supports")
