"""Constraints eliminated through generalized speeds (Eqs. 52-57): prescribed coordinates and
constraints on the velocities (nonholonomic ones included).

The constraints ``q_k = f_k(t)`` on a subset ``k`` of a model's coordinates
(holonomic, Eq. 53: a pin holding ``r_G``, a prescribed hub angle) leave the
other coordinates as the independent ones; with them as generalized speeds
(Eq. 54) the matrix ``Phi`` of Eq. (55) selects the free coordinates and
``Phi_t`` carries ``f_k'(t)``, so the velocity coefficients of Eq. (56) are
those of the free coordinates and the ``n - m`` equations of motion are the
model's residual rows of the free coordinates, evaluated at the full state with
``q_k = f_k, q_k' = f_k', q_k'' = f_k''``.  The rows of the fixed
coordinates, evaluated there, are the generalized constraint forces that the
constraint must supply (:meth:`PrescribedCoordinates.reactions`): the hub
torque of a prescribed spin, the pin force.
"""

import dataclasses

import numpy as np
import scipy.sparse as sp

from .protocol import VectorSpaceDefaults

__all__ = ["Held", "PrescribedCoordinates", "VelocityConstraints", "KnifeEdge"]


class Held:
    """A coordinate held at a constant value (the ``angle``/``rate``/``acceleration`` protocol of a motion)."""

    def __init__(self, value=0.0):
        self.value = float(value)

    def angle(self, t):
        return self.value

    def rate(self, t):
        return 0.0

    def acceleration(self, t):
        return 0.0


class _Wrapper(VectorSpaceDefaults):
    """The members a constraint wrapper passes through to the model it wraps (``self.model``)."""

    @property
    def stress_measure(self):
        return self.model.stress_measure

    def compiled_kernel(self):
        """The Python loop: constraints have no compiled form."""
        return f"{type(self).__name__} has no compiled kernel"

    def nodal_frames(self, q):
        """None: the wrapper's coordinates are not the wrapped model's nodes."""
        return None

    def rigid_body_modes(self):
        """None: the wrapper's coordinates are not the wrapped model's."""
        return None


class PrescribedCoordinates(_Wrapper):
    """A model with some coordinates prescribed as functions of time, the others free.

    Parameters
    ----------
    model
        Any model of the integrator's interface with ``ndof`` coordinates.
    prescribed : dict
        Coordinate index (negative counts from the end) -> an object with
        ``angle(t)``, ``rate(t)``, ``acceleration(t)`` (a :class:`Held` value or
        a :mod:`flexdyn.kinematics.motion` rotation for an angle).

    The model interface (:class:`flexdyn.models.protocol.Model`) is the model's on the free
    coordinates.  What reads coordinates without a time (probes, VTK, the state check) fills
    the prescribed ones at the time of the last accepted step (:meth:`accept`; at first that
    of :meth:`initial_state`).  A prescribed coordinate must not be one that the model's own
    ``accept`` changes (a rotation increment on the rotation group).
    """

    def __init__(self, model, prescribed):
        self.model = model
        n = model.ndof
        self.fixed = {k % n: f for k, f in prescribed.items()}
        self.free = np.array([i for i in range(n) if i not in self.fixed], dtype=int)
        self._fixed = np.array(sorted(self.fixed))
        self.ndof = self.free.size
        self.terms, self.warnings, self.probe_names = model.terms, model.warnings, model.probe_names
        self.size, self.rigid_columns = model.size, model.rigid_columns
        self.coordinate_kinds = tuple(model.coordinate_kinds[i] for i in self.free)
        self.coordinate_scales = np.asarray(model.coordinate_scales)[self.free]
        self.time = 0.0  # of the last accepted step

    def full(self, t, u, derivative=0):
        """The model's coordinates (``derivative`` 0), velocities (1) or accelerations (2) from the free ones."""
        x = np.empty(self.model.ndof)
        x[self.free] = u
        for k, f in self.fixed.items():
            x[k] = (f.angle, f.rate, f.acceleration)[derivative](t)
        return x

    def _full_state(self, t, q, v, a):
        return self.full(t, q, 0), self.full(t, v, 1), self.full(t, a, 2)

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """The free rows and columns of the model's residual and tangent, Eq. (56) (the tangent is
        None when ``tangent`` is False)."""
        r, J = self.model.evaluate(t, *self._full_state(t, q, v, a), cq, cv, ca, tangent)
        free = self.free
        return r[free], (None if J is None or not tangent else J[np.ix_(free, free)])

    def reactions(self, t, q, v, a):
        """Generalized constraint forces: the fixed rows of the residual (N or N m), which the constraint supplies."""
        r = self.model.residual(t, *self._full_state(t, q, v, a))
        return r[self._fixed]

    # -- the rest of the model interface, on the free coordinates ---------------------------

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """The model's initial state on the free coordinates."""
        self.time = t
        q0, v0 = self.model.initial_state(shape, amplitude, t)
        return q0[self.free], v0[self.free]

    def accept(self, state):
        """The model's ``accept`` on the full state; remembers the step's time."""
        t, free = state.t, self.free
        full = dataclasses.replace(state, q=self.full(t, state.q, 0), v=self.full(t, state.v, 1),
                                   a=self.full(t, state.a, 2), x=self.full(t, state.x, 2))
        new = self.model.accept(full)
        self.time = t
        return dataclasses.replace(new, q=new.q[free], v=new.v[free], a=new.a[free], x=new.x[free])

    def probe(self, q):
        return self.model.probe(self.full(self.time, q))

    def probe_rotations(self, q):
        return self.model.probe_rotations(self.full(self.time, q))

    def max_displacement(self, q):
        return self.model.max_displacement(self.full(self.time, q))

    def check_state(self, t, q):
        return self.model.check_state(t, self.full(t, q))

    def peak_stress(self, q):
        return self.model.peak_stress(self.full(self.time, q))

    def vtk_geometry(self):
        return self.model.vtk_geometry()

    def vtk_fields(self, q, v):
        return self.model.vtk_fields(self.full(self.time, q), self.full(self.time, v, 1))

    def rigid_history(self, t, q, v):
        return self.model.rigid_history(t, self.full(t, q), self.full(t, v, 1))


class VelocityConstraints(_Wrapper):
    """A model under ``m`` constraints on its velocities, ``A(q) v + b(t) = 0`` (Eq. 52).

    Kane's form (Eqs. 54-57) writes ``v = Phi u + Phi_t`` with ``A Phi = 0`` and keeps the
    ``n - m`` equations ``Phi^T R = 0``.  The same equations follow from

        R(t, q, v, a) + A^T lambda = 0,   A(q) v + b(t) = 0,

    since ``Phi^T A^T = 0`` removes the multipliers ``lambda`` (the generalized constraint
    forces, :meth:`reactions`), and ``Phi`` never has to be formed.  The wrapped model's unknowns
    are the model's coordinates followed by ``m`` entries whose accelerations carry ``lambda``
    (their coordinates and velocities are not used).  A step enforces the constraint on the
    velocities it ends with, so there is no drift; the consistent initial accelerations (the
    integrator's call with ``cq = cv = 0``) use its time derivative ``A a + d(A v)/dq v + b' = 0``.
    Tangents are dense.

    Parameters
    ----------
    model
        Any model of the integrator's interface.
    constraint
        An object with ``count``, ``matrix(t, q)`` (A, (m, n)), ``rhs(t)`` and ``rhs_rate(t)`` (b and
        b', (m,)), ``velocity_gradient(t, q, v)`` (d(A(q) v)/dq, (m, n)) and
        ``force_gradient(t, q, lam)`` (d(A(q)^T lam)/dq, (n, n)); e.g. :class:`KnifeEdge`.

    The multipliers' entries are coordinates of kind ``"multiplier"``: the scale of
    ``lambda_k`` (:attr:`coordinate_scales`, N per m/s^2) is the force whose acceleration
    ``M^-1 A^T e_k`` (``M`` the model's mass matrix at its initial state) moves the model's
    scaled coordinates by one unit, so that Newton's convergence test on ``lambda`` does not
    depend on how the constraint rows are scaled.  The rest of the model interface is the model's.
    """

    def __init__(self, model, constraint):
        self.model, self.constraint = model, constraint
        self.n = model.ndof
        self.ndof = self.n + constraint.count
        self.terms, self.warnings, self.probe_names = model.terms, model.warnings, model.probe_names
        self.size, self.rigid_columns = model.size, model.rigid_columns
        self.coordinate_kinds = tuple(model.coordinate_kinds) + ("multiplier",) * constraint.count
        self.coordinate_scales = np.concatenate([model.coordinate_scales, self._multiplier_scales()])

    def _multiplier_scales(self):
        """``1 / max_i |(M^-1 A^T)_ik| / s_i`` per multiplier ``k`` (``s`` the model's scales)."""
        q0, v0 = self.model.initial_state()
        M = self.model.evaluate(0.0, q0, v0, np.zeros(self.n), 0.0, 0.0, 1.0)[1]
        M = M.toarray() if sp.issparse(M) else np.asarray(M)
        reach = np.linalg.solve(M, self.constraint.matrix(0.0, q0).T)  # (n, m): acceleration per unit lambda
        return 1.0 / (np.abs(reach) / np.asarray(self.model.coordinate_scales)[:, None]).max(axis=0)

    def _split(self, x):
        return x[:self.n], x[self.n:]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual rows ``R + A^T lambda`` and the constraint rows, and their combined tangent."""
        c, n = self.constraint, self.n
        (qm, _), (vm, _), (am, lam) = self._split(q), self._split(v), self._split(a)
        r, J = self.model.evaluate(t, qm, vm, am, cq, cv, ca, tangent)
        A = c.matrix(t, qm)
        D = c.velocity_gradient(t, qm, vm)
        if cq == 0.0 and cv == 0.0:  # consistent initial accelerations: the constraint's time derivative
            g, G = A @ am + D @ vm + c.rhs_rate(t), ca * A
        else:
            g, G = A @ vm + c.rhs(t), cq * D + cv * A
        if not tangent:
            return np.concatenate([r + A.T @ lam, g]), None
        J = J.toarray() if sp.issparse(J) else np.asarray(J)
        out = np.zeros((self.ndof, self.ndof))
        out[:n, :n] = J + cq * c.force_gradient(t, qm, lam)
        out[:n, n:] = ca * A.T
        out[n:, :n] = G
        return np.concatenate([r + A.T @ lam, g]), out

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 1.0, 1.0, 1.0, tangent=False)[0]

    def reactions(self, t, q, a):
        """The generalized constraint forces ``-A^T lambda`` on the model's coordinates (N, N m)."""
        (qm, _), (_, lam) = self._split(q), self._split(a)
        return -self.constraint.matrix(t, qm).T @ lam

    def initial_velocity(self, v):
        """``v`` of the model with zeros for the multipliers' entries."""
        return np.concatenate([v, np.zeros(self.constraint.count)])

    # -- the rest of the model interface: the model's, on its own coordinates ----------------

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """The model's initial state, zeros in the multipliers' entries."""
        q0, v0 = self.model.initial_state(shape, amplitude, t)
        return np.concatenate([q0, np.zeros(self.constraint.count)]), self.initial_velocity(v0)

    def accept(self, state):
        """The model's ``accept`` on its own coordinates."""
        n = self.n
        own = self.model.accept(dataclasses.replace(state, q=state.q[:n], v=state.v[:n], a=state.a[:n],
                                                    x=state.x[:n]))
        return dataclasses.replace(own, **{k: np.concatenate([getattr(own, k), getattr(state, k)[n:]])
                                           for k in ("q", "v", "a", "x")})

    def probe(self, q):
        return self.model.probe(q[:self.n])

    def probe_rotations(self, q):
        return self.model.probe_rotations(q[:self.n])

    def max_displacement(self, q):
        return self.model.max_displacement(q[:self.n])

    def check_state(self, t, q):
        return self.model.check_state(t, q[:self.n])

    def peak_stress(self, q):
        return self.model.peak_stress(q[:self.n])

    def vtk_geometry(self):
        return self.model.vtk_geometry()

    def vtk_fields(self, q, v):
        return self.model.vtk_fields(q[:self.n], v[:self.n])

    def rigid_history(self, t, q, v):
        return self.model.rigid_history(t, q[:self.n], v[:self.n])


class KnifeEdge:
    """A knife edge (skate) at the reference point G of a planar body: no velocity across the blade.

    The blade lies along the body's x axis, turned by ``theta`` from the inertial X axis, so
    ``-sin(theta) X' + cos(theta) Y' = 0``: nonholonomic (the body reaches any ``X, Y, theta``).
    With the mass centre a distance ``c`` ahead of G this is Chaplygin's sleigh.  ``indices``: the
    coordinates ``theta, X, Y`` of the model (default: the last three, as in
    :class:`flexdyn.models.free_beam.FreeBeamModel`).
    """

    count = 1

    def __init__(self, ndof, indices=(-3, -2, -1)):
        self.ndof = ndof
        self.theta, self.x, self.y = (k % ndof for k in indices)

    def matrix(self, t, q):
        A = np.zeros((1, self.ndof))
        A[0, self.x], A[0, self.y] = -np.sin(q[self.theta]), np.cos(q[self.theta])
        return A

    def rhs(self, t):
        return np.zeros(1)

    def rhs_rate(self, t):
        return np.zeros(1)

    def velocity_gradient(self, t, q, v):
        D = np.zeros((1, self.ndof))
        th = q[self.theta]
        D[0, self.theta] = -np.cos(th) * v[self.x] - np.sin(th) * v[self.y]
        return D

    def force_gradient(self, t, q, lam):
        F = np.zeros((self.ndof, self.ndof))
        th = q[self.theta]
        F[self.x, self.theta], F[self.y, self.theta] = -np.cos(th) * lam[0], -np.sin(th) * lam[0]
        return F
