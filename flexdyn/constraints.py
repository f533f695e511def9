"""Constraints eliminated through generalized speeds (Eqs. 52-57): prescribed coordinates.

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

import numpy as np

__all__ = ["Held", "PrescribedCoordinates"]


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


class PrescribedCoordinates:
    """A model with some coordinates prescribed as functions of time, the others free.

    Parameters
    ----------
    model
        Any model of the integrator's interface with ``ndof`` coordinates.
    prescribed : dict
        Coordinate index (negative counts from the end) -> an object with
        ``angle(t)``, ``rate(t)``, ``acceleration(t)`` (a :class:`Held` value or
        a :mod:`flexdyn.motion` rotation for an angle).
    """

    def __init__(self, model, prescribed):
        self.model = model
        n = model.ndof
        self.fixed = {k % n: f for k, f in prescribed.items()}
        self.free = np.array([i for i in range(n) if i not in self.fixed])
        self._fixed = np.array(sorted(self.fixed))
        self.ndof = self.free.size
        self.terms = model.terms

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
        """The free rows and columns of the model's residual and tangent, Eq. (56)."""
        r, J = self.model.evaluate(t, *self._full_state(t, q, v, a), cq, cv, ca)
        free = self.free
        return r[free], J[np.ix_(free, free)]

    def reactions(self, t, q, v, a):
        """Generalized constraint forces: the fixed rows of the residual (N or N m), which the constraint supplies."""
        r = self.model.residual(t, *self._full_state(t, q, v, a))
        return r[self._fixed]
