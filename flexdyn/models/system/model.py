"""A system of bodies joined in a tree: relative joint coordinates and the generalized speeds of Eqs. 52-57.

The coordinates are, body by body in tree order, its joint's (:mod:`flexdyn.models.system.joints`)
and then the body's own.  Each body's frame state is composed down the tree
(:mod:`flexdyn.models.system.kinematics`) from the ground's (the scene's ``[motion]`` and ``[base]``,
gravity folded in as a base acceleration ``-g``), its attachment on its parent and its joint; the body
is evaluated in it (:meth:`flexdyn.models.protocol.Body.frame_rows`).  Eq. (51) with the velocity
coefficients of Eq. (57), split into each body frame's partial velocities ``P_b`` (origin velocity and
angular velocity by the speeds) and the body's own ``gamma^d``, is

    R = sum_b ( E_b^T r_b + P_b^T W_b ) + R_drives,

``r_b`` the body's own rows, ``W_b`` the force and moment its inertia and applied forces put on its
frame (the elastic forces do no work on a frame's rigid motion), ``E_b`` the selection of its
coordinates.  A joint on a flexible parent makes the child's ``P`` and frame state depend on the
parent's coordinates at the attachment, which is how those couplings enter.

The tangent ``cq dR/dq + cv dR/dv + ca dR/da`` is bordered: the bodies' own blocks on the diagonal
plus dense rows and columns on the ``k`` coordinates the kinematics depend on (the joints' and the
attachments').  Its frame parts are the chain rule ``dr_b/ds . Ds_b`` etc. with the bodies' exact
partials by the frame state ``s = (omega, omega', a0)``, and the frame state's derivatives ``Ds_b``
taken on the (cheap) composition: by central differences in ``q`` (step :data:`STEP`), and exactly in
``(v, a)``, in which the composition is a polynomial of degree two (a central difference of unit step is
then exact).  Dense below :data:`DENSE` unknowns, else scipy sparse (the linear-solver seam picks the
back end).
"""

import dataclasses

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import hub_kernels
from ..protocol import VectorSpaceDefaults
from . import momenta
from .joints import attachment_relative
from .kinematics import STEP, compose, ground_pose

__all__ = ["SystemModel", "STEP", "DENSE"]

#: Largest number of unknowns for which the tangent is a dense array.
DENSE = 1500


class Member:
    """One body in the tree: the body, its joint, and where they sit in the coordinates."""

    def __init__(self, name, body, joint, parent, attachment, start):
        self.name, self.body, self.joint, self.parent, self.attachment = name, body, joint, parent, attachment
        self.joint_slice = slice(start, start + joint.ndof)
        self.body_slice = slice(self.joint_slice.stop, self.joint_slice.stop + body.ndof)


class SystemModel(VectorSpaceDefaults):
    """Bodies on joints in a tree, behind the :class:`flexdyn.models.protocol.Model` protocol.

    Parameters
    ----------
    members : list of (name, body, joint, parent, attachment)
        In tree order (a parent before its children): the body's name, the body
        (:class:`flexdyn.models.protocol.Body`), its joint (:mod:`flexdyn.models.system.joints`), the
        parent's index in this list (-1: the ground) and the :class:`flexdyn.models.protocol.Attachment`
        of the joint on the parent (on the ground: a point, ``N`` and ``G`` with no columns).
    ground : flexdyn.kinematics.motion.RigidMotion
        The ground's motion.
    gravity : (3,) array_like
        Inertial components (m/s^2).
    """

    warnings = ()
    stress_measure = None

    def __init__(self, members, ground, gravity=(0.0, 0.0, 0.0)):
        self.ground, self.gravity = ground, np.asarray(gravity, dtype=float)
        self.members, start = [], 0
        for name, body, joint, parent, attachment in members:
            m = Member(name, body, joint, parent, attachment, start)
            self.members.append(m)
            start = m.body_slice.stop
        self.ndof = start
        # the coordinates the kinematics depend on: every joint's, and the parents' under an attachment
        kin = set()
        for m in self.members:
            kin.update(range(m.joint_slice.start, m.joint_slice.stop))
            att, m.attach_index = m.attachment, np.zeros(0, dtype=int)
            if m.parent >= 0 and att.N.shape[1]:
                used = np.flatnonzero(np.abs(att.N).sum(axis=0) + np.abs(att.G).sum(axis=0) + np.abs(att.S).sum(axis=0))
                m.attachment = att._replace(N=att.N[:, used], G=att.G[:, used], S=att.S[:, used])
                m.attach_index = self.members[m.parent].body_slice.start + used
                kin.update(m.attach_index.tolist())
        self.kinematic = np.array(sorted(kin), dtype=int)
        where = {int(i): k for k, i in enumerate(self.kinematic)}
        for m in self.members:
            m.joint_columns = [where[i] for i in range(m.joint_slice.start, m.joint_slice.stop)]
            m.attach_columns = [where[int(i)] for i in m.attach_index]
            # an attachment at the parent's origin and a fixed joint without a turn leave the frame as it is
            m.at_origin = not len(m.attach_index) and not np.any(m.attachment.x0)
            m.rigidly = m.joint.kind == "fixed" and np.array_equal(m.joint.orientation, np.eye(3))
        kinds, scales = [], []
        reach = max([m.body.size for m in self.members] + [1e-3])
        for m in self.members:
            kinds += list(m.joint.coordinate_kinds) + list(m.body.coordinate_kinds)
            scales += [1.0 if k == "displacement" else 1.0 / reach for k in m.joint.coordinate_kinds]
            scales += list(m.body.coordinate_scales)
        self.coordinate_kinds, self.coordinate_scales = tuple(kinds), np.array(scales, dtype=float)
        self.terms = tuple(dict.fromkeys(t for m in self.members for t in m.body.terms)) + ("system",)
        self.probe_names = [f"{m.name}.{p}" for m in self.members for p in m.body.probe_names]
        self.size = reach
        self.joint_columns = tuple(c for m in self.members for c in m.joint.columns)

    @classmethod
    def from_scene(cls, scene, motion):
        """The system of a :class:`flexdyn.scene.system.SystemScene`, the ground moving by ``motion``
        (its bodies and joints: :func:`flexdyn.models.system.build.system_members`)."""
        from .build import system_members

        members, warnings = system_members(scene, motion)
        model = cls(members, motion, scene.loads.gravity)
        model.warnings = warnings
        return model

    # -- the tree -----------------------------------------------------------------------

    def poses(self, t, q, v, a):
        """Each body's :class:`flexdyn.models.system.kinematics.Pose` (in :attr:`members` order) at the
        states ``q, v, a``: (n,) arrays, or (B, n) for a batch; at the time ``t`` (s), or at the times
        ``t`` (B,) of the batch's states (recorded rows)."""
        q, v, a = np.atleast_2d(q), np.atleast_2d(v), np.atleast_2d(a)
        frame = [self.ground.frame(x) for x in t.tolist()] if np.ndim(t) else self.ground.frame(t)
        ground = ground_pose(frame, self.gravity, len(q), len(self.kinematic))
        out = []
        for m in self.members:
            parent = ground if m.parent < 0 else out[m.parent]
            i, js = m.attach_index, m.joint_slice
            if not m.at_origin:
                parent = compose(parent, attachment_relative(m.attachment, q[:, i], v[:, i], a[:, i]),
                                 m.attach_columns)
            if not m.rigidly:
                parent = compose(parent, m.joint.relative(t, q[:, js], v[:, js], a[:, js]), m.joint_columns)
            out.append(parent)
        return out

    # -- the model interface ------------------------------------------------------------

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0, tangent=False)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (Eq. 51 on the generalized speeds) and the bordered combined tangent: the compiled kernel
        (:mod:`flexdyn.models.system.kernels`, dense) when the system has one, else :meth:`evaluate_reference`."""
        found = self.compiled_kernel()
        if isinstance(found, str):
            return self.evaluate_reference(t, q, v, a, cq, cv, ca, tangent)
        kernel, data, header = found
        n, contiguous = self.ndof, np.ascontiguousarray
        c = (float(cq), float(cv), float(ca)) if tangent else (0.0, 0.0, 0.0)  # zeros: the residual alone
        r = np.empty(n)  # the kernel leaves J unwritten when its coefficients are zero, which is J = 0
        J = (np.empty if any(c) else np.zeros)((n, n) if tangent else (0, 0))
        kernel(float(t), contiguous(q, float), contiguous(v, float), contiguous(a, float), *c, data, header, r, J)
        return r, (J if tangent else None)

    def evaluate_reference(self, t, q, v, a, cq, cv, ca, tangent=True):
        """The readable form of :meth:`evaluate` (numpy, the bodies' ``frame_rows``): the oracle of the kernel,
        and the assembly of the systems without one."""
        q, v, a = (np.asarray(x, dtype=float) for x in (q, v, a))
        K, nk = self.kinematic, len(self.kinematic)
        if tangent:  # the state, then per kinematic coordinate q +- h and (v, a) +- (cv, ca)
            eye = np.zeros((nk, self.ndof))
            eye[np.arange(nk), K] = 1.0
            Q, V, A = (np.repeat(x[None], 1 + 4 * nk, axis=0) for x in (q, v, a))
            Q[1:1 + nk] += STEP * eye
            Q[1 + nk:1 + 2 * nk] -= STEP * eye
            V[1 + 2 * nk:1 + 3 * nk] += cv * eye
            V[1 + 3 * nk:] -= cv * eye
            A[1 + 2 * nk:1 + 3 * nk] += ca * eye
            A[1 + 3 * nk:] -= ca * eye
            poses = self.poses(t, Q, V, A)
        else:
            poses = self.poses(t, q, v, a)
        r = np.zeros(self.ndof)
        rows = [m.body.frame_rows(p.frame(t), q[m.body_slice], v[m.body_slice], a[m.body_slice], cq, cv, ca,
                                  tangent) for m, p in zip(self.members, poses)]
        for m, p, fr in zip(self.members, poses, rows):
            r[m.body_slice] += fr.r
            r[K] += p.P[0].T @ fr.wrench
            js = m.joint_slice
            r[js] += m.joint.generalized_force(t, q[js], v[js])[0]
        if not tangent:
            return r, None
        border = np.zeros((nk, nk))
        blocks, row_border, col_border = [], [], []
        for m, p, fr in zip(self.members, poses, rows):
            s = p.state()
            Ds = (cq * (s[1:1 + nk] - s[1 + nk:1 + 2 * nk]) / (2.0 * STEP)
                  + 0.5 * (s[1 + 2 * nk:1 + 3 * nk] - s[1 + 3 * nk:])).T  # (9, k): exact in v, a (degree 2)
            dPW = cq * np.einsum("kic,i->ck", p.P[1:1 + nk] - p.P[1 + nk:1 + 2 * nk], fr.wrench) / (2.0 * STEP)
            P = p.P[0]
            blocks.append((m.body_slice, fr.J))
            if m.body.ndof:
                row_border.append((m.body_slice, fr.r_frame @ Ds))
                col_border.append((m.body_slice, P.T @ fr.wrench_J))
            border += P.T @ fr.wrench_frame @ Ds + dPW
            js = m.joint_slice
            if m.joint.ndof:
                _, dq, dv = m.joint.generalized_force(t, q[js], v[js])
                border[np.ix_(m.joint_columns, m.joint_columns)] += cq * dq + cv * dv
        return r, self._assemble(blocks, row_border, col_border, border)

    def _assemble(self, blocks, row_border, col_border, border):
        K = self.kinematic
        n = self.ndof
        if n <= DENSE and not any(sp.issparse(J) for _, J in blocks):
            J = np.zeros((n, n))
            for s, B in blocks:
                J[s, s] += B
            for s, B in row_border:
                J[s, K] += B
            for s, B in col_border:
                J[K, s] += B
            J[np.ix_(K, K)] += border
            return J
        parts = []
        for s, B in blocks:
            B = sp.coo_matrix(B)
            parts.append((B.data, B.row + s.start, B.col + s.start))
        for s, B in row_border:
            rr, cc = np.meshgrid(np.arange(s.start, s.stop), K, indexing="ij")
            parts.append((B.ravel(), rr.ravel(), cc.ravel()))
        for s, B in col_border:
            rr, cc = np.meshgrid(K, np.arange(s.start, s.stop), indexing="ij")
            parts.append((B.ravel(), rr.ravel(), cc.ravel()))
        rr, cc = np.meshgrid(K, K, indexing="ij")
        parts.append((border.ravel(), rr.ravel(), cc.ravel()))
        data, row, col = (np.concatenate(x) for x in zip(*parts))
        return sp.csr_matrix((data, (row, col)), shape=(n, n))

    # -- states, outputs -----------------------------------------------------------------

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """Each joint's initial coordinates and rates, each body's ``initial_state`` (``shape`` and
        ``amplitude`` apply to every flexible body)."""
        q, v = np.zeros(self.ndof), np.zeros(self.ndof)
        for m in self.members:
            q[m.joint_slice], v[m.joint_slice] = m.joint.initial_state()
            q[m.body_slice], v[m.body_slice] = m.body.initial_state(shape, amplitude, t)
        return q, v

    def accept(self, state):
        """Each free joint rebases its attitude (:meth:`flexdyn.models.system.joints.Free.accept`), and each body
        takes its own :meth:`~flexdyn.models.protocol.Model.accept` on its coordinates (the 3D beam moves its
        sections' reference attitudes and zeroes the increments; the identity on a vector space)."""
        parts = {k: np.array(getattr(state, k), dtype=float) for k in ("q", "v", "a", "x")}
        q = parts["q"]
        for m in self.members:
            if m.joint.kind == "free":
                q[m.joint_slice] = m.joint.accept(q[m.joint_slice])
            s = m.body_slice
            if not m.body.ndof:  # a rigid part: nothing of its own to move
                continue
            own = m.body.accept(dataclasses.replace(state, **{k: x[s].copy() for k, x in parts.items()}))
            for k, x in parts.items():
                x[s] = getattr(own, k)
        return dataclasses.replace(state, **parts)

    def probe(self, q):
        """Each body's probes (body-frame displacements, m), in :attr:`probe_names` order."""
        out = [m.body.probe(q[m.body_slice]) for m in self.members if m.body.probe_names]
        return np.vstack(out) if out else np.zeros((0, 3))

    @staticmethod
    def _rows(Q, member):
        """The member's body's coordinates of each row of ``Q``, contiguous (compiled kernels read them)."""
        return np.ascontiguousarray(Q[:, member.body_slice])

    def probe_history(self, Q):
        """:meth:`probe` of each row of ``Q`` (m, ndof), (m, n_probes, 3): each body's rows at once."""
        out = [m.body.probe_history(self._rows(Q, m)) for m in self.members if m.body.probe_names]
        return np.concatenate(out, axis=1) if out else np.zeros((len(Q), 0, 3))

    def max_displacement(self, q):
        return max(m.body.max_displacement(q[m.body_slice]) for m in self.members)

    def max_displacement_history(self, Q):
        """:meth:`max_displacement` of each row of ``Q``: each body's rows at once."""
        return np.max([m.body.max_displacement_history(self._rows(Q, m)) for m in self.members], axis=0)

    def check_state(self, t, q):
        for m in self.members:
            message = m.body.check_state(t, q[m.body_slice])
            if message:
                return f"body {m.name!r}: {message}"
        return None

    def first_inadmissible(self, t, Q):
        """The earliest row of ``Q`` that a body refuses (each body's rows at once), or None."""
        found = None
        for m in self.members:
            refused = m.body.first_inadmissible(t, self._rows(Q, m))
            if refused is not None and (found is None or refused[0] < found[0]):
                found = (refused[0], f"body {m.name!r}: {refused[1]}")
        return found

    system_columns = ("px", "py", "pz", "hx", "hy", "hz", "energy")

    @property
    def tables(self):
        """``joints.csv`` (:meth:`joint_history`) and ``system.csv`` (:meth:`system_history`)."""
        return (("joints.csv", self.joint_columns), ("system.csv", self.system_columns))

    def table_row(self, name, t, q, v):
        """A row of ``joints.csv`` or ``system.csv``."""
        return (self.joint_history if name == "joints.csv" else self.system_history)(t, q, v)

    def table_history(self, name, T, Q, V):
        """The rows of ``joints.csv`` (row by row) or ``system.csv`` (:meth:`system_rows`, the rows at once)."""
        if name == "system.csv":
            return self.system_rows(T, Q, V)
        return [self.joint_history(t, q, v) for t, q, v in zip(T.tolist(), Q, V)]

    def _accelerations(self, t, q, v):
        """The accelerations of the state ``(q, v)``: Eq. (51) is linear in them, ``R(q, v, a) = R(q, v, 0) + M a``
        (``R(q, v, 0)`` and ``M`` from one evaluation, ``(cq, cv, ca) = (0, 0, 1)``)."""
        a = np.zeros(self.ndof)
        if not self.ndof:
            return a
        r0, M = self.evaluate(t, q, v, a, 0.0, 0.0, 1.0)
        return -(spla.spsolve(M.tocsc(), r0) if sp.issparse(M) else np.linalg.solve(M, r0))

    def joint_history(self, t, q, v):
        """A row of ``joints.csv`` (:attr:`joint_columns`): each joint's coordinates, rates and torque
        (:meth:`flexdyn.models.system.joints.Revolute.history`).  A prescribed angle's torque is the
        moment about its axis of the child subtree's wrenches (inertia less applied, Eq. 51 on the
        joint's rate), at the accelerations of the state (:meth:`_accelerations`)."""
        prescribed = any(m.joint.kind == "revolute" and m.joint.ndof == 0 for m in self.members)
        moments = self._subtree_moments(t, q, v, self._accelerations(t, q, v)) if prescribed else None
        row = []
        for i, m in enumerate(self.members):
            js = m.joint_slice
            moment = 0.0
            if moments is not None and m.joint.kind == "revolute":
                moment = float(moments[i] @ m.joint.orientation.T @ m.joint.axis)
            row += m.joint.history(t, q[js], v[js], moment)
        return row

    def _subtree_moments(self, t, q, v, a):
        """Per member, the moment (child components) about its frame origin of the wrenches of its
        subtree (:attr:`flexdyn.models.protocol.FrameRows.wrench`, each moved to that origin)."""
        poses = self.poses(t, q, v, a)
        F, M = np.zeros((len(self.members), 3)), np.zeros((len(self.members), 3))  # inertial, about the origin
        for i, (m, p) in enumerate(zip(self.members, poses)):
            s = m.body_slice
            W = m.body.frame_rows(p.frame(t), q[s], v[s], a[s], 0.0, 0.0, 0.0, tangent=False).wrench
            At = p.A[0].T
            F[i], M[i] = At @ W[:3], At @ W[3:] + np.cross(p.r[0], At @ W[:3])
        for i in range(len(self.members) - 1, -1, -1):
            up = self.members[i].parent
            if up >= 0:
                F[up] += F[i]
                M[up] += M[i]
        return [p.A[0] @ (M[i] - np.cross(p.r[0], F[i])) for i, p in enumerate(poses)]

    def system_history(self, t, q, v):
        """A row of ``system.csv`` (:attr:`system_columns`) at the state ``(t, q, v)`` (:meth:`system_rows`)."""
        return self.system_rows(np.array([float(t)]), np.asarray(q, dtype=float)[None],
                                np.asarray(v, dtype=float)[None])[0].tolist()

    def system_rows(self, T, Q, V, compiled=True):
        """Rows of ``system.csv`` (:attr:`system_columns`) at the states ``(T[k], Q[k], V[k])`` ((m,), (m, ndof)),
        (m, 7): the total linear momentum (N s) and angular momentum about the inertial origin (N m s),
        inertial components, and the energy (J): kinetic plus elastic (the bodies' strain energy and the
        joints' springs) plus the potential of gravity.

        Each body's momenta come from its mass matrix on the speeds ``u = (r_0' (body components), omega,
        q')``: the partials of its rows and wrench by the accelerations ``(a0, omega', q'')``
        (:meth:`~flexdyn.models.protocol.Body.frame_rows` with ``(cq, cv, ca) = (0, 0, 1)``), whose wrench rows
        of ``M u`` are ``(p, h_0)`` (the momentum, and the angular momentum about the frame origin, body
        components); ``T = u . M u / 2``.  Inertially ``P = A^T p``, ``H = r x P + A^T h_0``; gravity's
        potential is ``-g . (m r + A^T s)``, the first moment ``s`` read from ``dM/da0 = s~``.  The tree is
        composed once for all the rows, and a body with a compiled form takes them at once
        (:func:`flexdyn.models.system.momenta.body_momenta`); another, or every body when ``compiled`` is
        False (the readable form, the tests' oracle), row by row (:meth:`_frame_momenta`)."""
        T, Q, V = np.asarray(T, dtype=float), np.asarray(Q, dtype=float), np.asarray(V, dtype=float)
        poses = self.poses(T, Q, V, np.zeros_like(Q))
        out = np.zeros((len(T), 7))
        for m, pose in zip(self.members, poses):
            s, A, r = m.body_slice, pose.A, pose.r
            speeds = np.concatenate([np.einsum("bij,bj->bi", A, pose.rd), pose.omega], axis=1)
            kernel = self.momenta_kernels()[m.name] if compiled else None
            if kernel is None:
                ph, kinetic, first, mass, strain = self._frame_momenta(m, T, pose, Q[:, s], V[:, s], speeds)
            else:
                ph, kinetic, first, mass, strain = momenta.body_momenta(kernel, Q[:, s], V[:, s], speeds)
            p = np.einsum("bji,bj->bi", A, ph[:, :3])
            out[:, :3] += p
            out[:, 3:6] += np.cross(r, p) + np.einsum("bji,bj->bi", A, ph[:, 3:])
            springs = [m.joint.potential(q) for q in Q[:, m.joint_slice]]
            out[:, 6] += (kinetic + strain + springs
                          - (mass[:, None] * r + np.einsum("bji,bj->bi", A, first)) @ self.gravity)
        return out

    @staticmethod
    def _frame_momenta(m, T, pose, Q, V, speeds):
        """:func:`flexdyn.models.system.momenta.body_momenta` of the member ``m``'s body row by row from its
        :meth:`~flexdyn.models.protocol.Body.frame_rows` (the readable form, and the bodies without a
        compiled one)."""
        out = [np.zeros((len(T), x)) for x in (6, 1, 3, 1, 1)]
        for k, (t, qb, vb) in enumerate(zip(T.tolist(), Q, V)):
            fr = m.body.frame_rows(pose.frame(t, k), qb, vb, np.zeros_like(vb), 0.0, 0.0, 1.0)
            u = speeds[k]
            ph = fr.wrench_frame[:, [6, 7, 8, 3, 4, 5]] @ u + fr.wrench_J @ vb
            gq = fr.r_frame[:, [6, 7, 8, 3, 4, 5]] @ u + fr.J @ vb
            Ya = fr.wrench_frame[3:, 6:]
            for x, value in zip(out, (ph, 0.5 * (u @ ph + vb @ gq), [Ya[2, 1], -Ya[2, 0], Ya[1, 0]],
                                      fr.wrench_frame[0, 6], m.body.strain_energy(qb))):
                x[k] = value
        ph, kinetic, first, mass, strain = out
        return ph, kinetic[:, 0], first, mass[:, 0], strain[:, 0]

    _momenta = None  # momenta_kernels()'s result, once

    def momenta_kernels(self):
        """Per body name, its compiled arrays (:meth:`~flexdyn.models.protocol.Body.frame_kernel`) when
        :mod:`flexdyn.models.system.momenta` covers its kind, else None (its momenta row by row)."""
        if self._momenta is None:
            bodies = {}  # a body object that several members share, packed once
            for m in self.members:
                if id(m.body) not in bodies:
                    found = m.body.frame_kernel() if momenta.available else "numba is not installed"
                    bodies[id(m.body)] = found if not isinstance(found, str) and found[0] in momenta.KINDS else None
            self._momenta = {m.name: bodies[id(m.body)] for m in self.members}
        return self._momenta

    def peak_stress(self, q):
        return None

    def largest_peak_stress(self, Q, above):
        return None

    _compiled = None  # compiled_kernel()'s result, once

    def compiled_kernel(self):
        """``(kernel, data, header)`` of :mod:`flexdyn.models.system.kernels` for the compiled time loop, or a
        sentence saying why this system steps on the Python loop (a free joint, a joint on a flexible
        parent, a body without a compiled form, a ground motion without one).  Packed once: a system
        whose joints are fixed and revolute keeps no state of a run."""
        if self._compiled is None:
            self._compiled = self._compiled_kernel()
        return self._compiled

    def _compiled_kernel(self):
        from ...kinematics.motion import AxisSpin
        from ..torque import TorqueLaw
        from . import kernels
        from .joints import Spring

        if not kernels.available:
            return "numba is not installed"
        ground = self.ground
        law = ground.spin_parameters() if isinstance(ground, AxisSpin) else None
        if law is None:
            return f"the ground's motion {type(ground).__name__} has no compiled form"
        if ground.translating:
            return "the ground's translation has no compiled form"
        where = {int(i): c for c, i in enumerate(self.kinematic)}
        bodies, members = {}, []
        for m in self.members:
            joint = m.joint
            if joint.kind == "free":
                return f"body {m.name!r}: a free joint has no compiled form (its attitude is rebased after each step)"
            if len(m.attach_index):
                return f"body {m.name!r}: a joint on a flexible parent's deformed point has no compiled form"
            if id(m.body) not in bodies:
                found = m.body.frame_kernel()
                if isinstance(found, str):
                    return f"body {m.name!r}: {found}"
                bodies[id(m.body)] = found
            axis, drive, kind, coordinate, column = np.zeros(3), (kernels.NO_DRIVE, 0, []), kernels.FIXED, -1, -1
            if joint.kind == "revolute":
                axis = joint.axis
                if joint.law is not None:
                    values = joint.law.spin_parameters()
                    if values is None:
                        return f"body {m.name!r}: the joint's angle law has no compiled form"
                    kind, drive = kernels.PRESCRIBED, (kernels.NO_DRIVE, 0, values)
                else:
                    kind, coordinate = kernels.REVOLUTE, m.joint_slice.start
                    column, torque = where[coordinate], joint.torque
                    if isinstance(torque, Spring):
                        drive = (kernels.SPRING, 0, [torque.k, torque.c, torque.angle0])
                    elif isinstance(torque, TorqueLaw):
                        if torque.kind == "constant":
                            drive = (hub_kernels.CONSTANT, 0, [torque.value])
                        elif torque.kind == "table":
                            values = np.concatenate([torque.times, torque.torques])
                            drive = (hub_kernels.TABLE, len(torque.times), values)
                        else:
                            reference = torque.reference.spin_parameters()
                            if reference is None:
                                return f"body {m.name!r}: the PD law's reference has no compiled form"
                            drive = (hub_kernels.PD, 0, [torque.kp, torque.kd, torque.feedforward, *reference])
            members.append((bodies[id(m.body)], kind, m.parent, m.body_slice.start, m.body.ndof, coordinate, column,
                            joint.orientation, axis, m.attachment.x0, drive))
        data, header = kernels.pack(np.asarray(ground.axis, dtype=float), law, self.gravity, members,
                                    self.kinematic.tolist())
        return kernels.evaluate, data, header

    def nodal_frames(self, q):
        return None

    def rigid_body_modes(self):
        return None

    def body_frames(self, t, q):
        """Each body placed at ``(t, q)`` (:class:`flexdyn.models.protocol.BodyFrame`, in :attr:`members`
        order): its frame's attitude and origin composed down the tree (:meth:`poses`).  At recorded rows,
        ``t`` (m,) and ``q`` (m, ndof), the attitudes are (m, 3, 3) and the origins (m, 3)."""
        from ..protocol import BodyFrame

        q = np.asarray(q, dtype=float)
        zero = np.zeros_like(q)
        rows = slice(None) if q.ndim == 2 else 0
        return [BodyFrame(m.name, m.body, m.body_slice, p.A[rows], p.r[rows])
                for m, p in zip(self.members, self.poses(t, q, zero, zero))]

    def vtk_geometry(self):
        """No one mesh: a system's run writes one series per body (:mod:`flexdyn.analysis.system_output`),
        which the other commands (the modes' shapes) do not (a scene error, exit 2)."""
        from ...errors import SceneError

        raise SceneError("a system's VTK series is written by flexdyn run (one part per body); this "
                         "command writes none for a system (drop --vtk)", key="output.vtk_every")

    def vtk_fields(self, q, v):
        """No one mesh (see :meth:`vtk_geometry`)."""
        return self.vtk_geometry()
