"""What a reduced model's outputs read of its basis on the full mesh: the expanded field ``u = Phi eta``,
basis vector by basis vector (made from the solid, or read from a saved model's file)."""

from typing import NamedTuple

import numpy as np

__all__ = ["Expansion"]


class Expansion(NamedTuple):
    """The basis vectors ``phi_j`` (columns of ``Phi``) as the outputs read them.

    Attributes
    ----------
    fields : (nnodes, 3, N) array
        The nodal displacement fields (m per unit coordinate): the largest displacement, the VTK fields.
    probe : (3 n_probes, N) array
        The probes' rows: probe ``p``'s body-frame ``(u, v, w)`` of ``phi_j`` at rows ``3 p .. 3 p + 2``.
    gradients : (nel, nqp, 3, 3, N) array
        The displacement gradients at the solid's quadrature points: the stresses and the inversion test.
    """

    fields: np.ndarray
    probe: np.ndarray
    gradients: np.ndarray

    @classmethod
    def of(cls, solid, Phi):
        """The expansion of the basis ``Phi`` (ndof, N) on the full solid (a
        :class:`flexdyn.models.solid.SolidModel`)."""
        n = Phi.shape[1]
        fields = np.stack([solid.field(Phi[:, j]) for j in range(n)], axis=-1)
        probe = np.column_stack([solid.probe(Phi[:, j]).ravel() for j in range(n)])
        gradients = np.stack([solid.kernel.displacement_gradient(fields[..., j]) for j in range(n)], axis=-1)
        return cls(fields, probe.reshape(-1, n), gradients)
