"""Saint Venant-Kirchhoff elasticity in total-Lagrangian form (Eqs. 7, 9, 45-46).

With ``F = I + grad d``, the Green strain of Eq. (7) is ``E = (F^T F - I)/2``,
the second Piola-Kirchhoff stress of Eq. (9) ``S = lambda tr(E) I + 2 mu E``,
and the elastic generalized force of Eqs. (45)-(46) (ERRATA) is

    Q^E_j = -int_V P : grad(gamma^d_j) dV,    P = F S.

Its derivative, the tangent, has a geometric and a material part; for the
shape-function gradients ``g_a`` and ``Phi_a = F g_a`` the block coupling
nodes ``a`` and ``b`` (components ``i``, ``k``) is

    K_{ai,bk} = int delta_ik g_a.S g_b + mu (F F^T)_ik g_a.g_b
                    + lambda Phi_ai Phi_bk + mu Phi_ak Phi_bi dV.

``ElasticKernel`` evaluates force and tangent vectorized over all elements and
quadrature points (the time loop's kernel); ``SelectiveKernel`` is the
selective reduced integration of near-incompressible bodies: the stress is
linear in the Lame constants, so the force splits exactly into a ``mu`` part,
integrated with the full rule, and a volumetric ``lambda tr(E) I`` part,
integrated with a lower one (2x2x2 Gauss points on 27-node hexahedra, Hughes
1980), which removes the volumetric locking of displacement elements as nu -> 1/2; ``internal_force_form`` and
``tangent_form`` are the same physics as scikit-fem forms, kept as the oracle
the tests compare the kernel with.
"""

import numpy as np

__all__ = ["lame", "ElasticKernel", "SelectiveKernel", "internal_force_form", "tangent_form", "green_strain", "pk2_stress",
           "von_mises"]


def lame(young, poisson):
    """Lame constants ``(lambda, mu)`` of Eq. (9) from E and nu."""
    return young * poisson / ((1 + poisson) * (1 - 2 * poisson)), young / (2 * (1 + poisson))


def green_strain(H):
    """Green strain of Eq. (7) from displacement gradients ``H`` (..., 3, 3)."""
    return 0.5 * (H + np.swapaxes(H, -1, -2) + np.swapaxes(H, -1, -2) @ H)


def pk2_stress(E, lam, mu):
    """Second Piola-Kirchhoff stress of Eq. (9) from Green strain ``E`` (..., 3, 3)."""
    return lam * np.trace(E, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) + 2 * mu * E


def von_mises(T):
    """``sqrt(3/2 dev T : dev T)`` of stresses ``T`` (..., 3, 3)."""
    dev = T - np.trace(T, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) / 3
    return np.sqrt(1.5 * np.einsum("...ij,...ij->...", dev, dev))


class ElasticKernel:
    """Internal force and tangent of an SVK body on fixed elements, vectorized.

    Parameters
    ----------
    gradients : (nel, nqp, nloc, 3) array
        Physical gradients of the scalar shape functions at the quadrature points.
    weights : (nel, nqp) array
        Quadrature weights times the Jacobian determinant (m^3).
    element_nodes : (nel, nloc) int array
        Scalar dofs (nodes) of each element.
    lam, mu : float
        Lame constants (Pa).
    linear : bool
        The linear theory: small strain ``sym(H)``, ``P = S``, no geometric stiffness.
    """

    def __init__(self, gradients, weights, element_nodes, lam, mu, linear=False):
        self.g, self.w, self.nodes = gradients, weights, element_nodes
        self.lam, self.mu, self.linear = lam, mu, linear

    def subset(self, elements):
        """The same kernel on some of the elements (a slice: views, no copies)."""
        return ElasticKernel(self.g[elements], self.w[elements], self.nodes[elements], self.lam, self.mu,
                             self.linear)

    def displacement_gradient(self, U):
        """``H = grad d`` (nel, nqp, 3, 3) from nodal displacements ``U`` (nnodes, 3)."""
        return np.einsum("eai,egaj->egij", U[self.nodes], self.g, optimize=True)

    def strain(self, H):
        """Green strain, or ``sym(H)`` for the linear theory."""
        return 0.5 * (H + np.swapaxes(H, -1, -2)) if self.linear else green_strain(H)

    def energy(self, U):
        """Strain energy ``int S : E / 2 dV`` (J)."""
        E = self.strain(self.displacement_gradient(U))
        return 0.5 * float(np.einsum("eg,egij,egij->", self.w, pk2_stress(E, self.lam, self.mu), E))

    def force(self, U, tangent=False):
        """Element forces ``int P g_a`` (nel, nloc, 3) and, if asked, element tangents.

        The tangents come as (nel, nloc, 3, nloc, 3): ``K[e, a, i, b, k]``.
        """
        H = self.displacement_gradient(U)
        F = np.broadcast_to(np.eye(3), H.shape) if self.linear else H + np.eye(3)
        S = pk2_stress(self.strain(H), self.lam, self.mu)
        P = S if self.linear else F @ S
        f = np.einsum("eg,egij,egaj->eai", self.w, P, self.g, optimize=True)
        if not tangent:
            return f, None
        g, w = self.g, self.w
        nel, nqp, nloc, _ = g.shape
        n3 = 3 * nloc
        phi = g @ np.swapaxes(F, -1, -2)  # Phi[e, q, a, i] = (F g_a)_i
        wphi = (w[..., None, None] * phi).reshape(nel, nqp, n3)
        # lambda Phi_ai Phi_bk, and mu Phi_ak Phi_bi (the same product with i and k swapped)
        pp = (np.swapaxes(wphi, 1, 2) @ phi.reshape(nel, nqp, n3)).reshape(nel, nloc, 3, nloc, 3)
        K = self.lam * pp + self.mu * pp.transpose(0, 1, 4, 3, 2)
        if self.linear:
            S = np.zeros_like(S)  # no geometric stiffness
        # delta_ik g_a.S g_b
        wgS = (w[..., None, None] * (g @ S)).transpose(0, 2, 1, 3).reshape(nel, nloc, 3 * nqp)
        gSg = wgS @ g.transpose(0, 1, 3, 2).reshape(nel, 3 * nqp, nloc)
        K += gSg[:, :, None, :, None] * np.eye(3)[None, None, :, None, :]
        # mu (F F^T)_ik g_a.g_b
        gg = (w[..., None, None] * (g @ np.swapaxes(g, -1, -2))).reshape(nel, nqp, nloc * nloc)
        FFt = (F @ np.swapaxes(F, -1, -2)).reshape(nel, nqp, 9)
        ggFF = (np.swapaxes(gg, 1, 2) @ FFt).reshape(nel, nloc, nloc, 3, 3)
        K += self.mu * ggFF.transpose(0, 1, 3, 2, 4)
        return f, K


class SelectiveKernel:
    """Selective reduced integration: the ``mu`` part on the full rule, the ``lambda`` part on a reduced one.

    Parameters
    ----------
    full : ElasticKernel
        With the body's Lame constants on the full quadrature; it also serves the
        strain and stress fields for output.
    gradients, weights
        Shape-function gradients and weights of the reduced quadrature (as for
        :class:`ElasticKernel`, same elements).
    """

    def __init__(self, full, gradients, weights):
        self.full = full
        self.parts = (ElasticKernel(full.g, full.w, full.nodes, 0.0, full.mu, full.linear),
                      ElasticKernel(gradients, weights, full.nodes, full.lam, 0.0, full.linear))
        self.g, self.w, self.nodes = full.g, full.w, full.nodes
        self.lam, self.mu, self.linear = full.lam, full.mu, full.linear
        self.displacement_gradient, self.strain = full.displacement_gradient, full.strain

    def subset(self, elements):
        """The same kernel on some of the elements (a slice: views, no copies)."""
        reduced = self.parts[1]
        return SelectiveKernel(self.full.subset(elements), reduced.g[elements], reduced.w[elements])

    def energy(self, U):
        return sum(part.energy(U) for part in self.parts)

    def force(self, U, tangent=False):
        (f0, K0), (f1, K1) = (part.force(U, tangent) for part in self.parts)
        return f0 + f1, None if K0 is None else K0 + K1


def internal_force_form(lam, mu):
    """scikit-fem LinearForm of ``int P : grad v`` at the displacement ``w['d']`` (the oracle)."""
    from skfem import LinearForm
    from skfem.helpers import ddot, grad, mul, transpose

    @LinearForm
    def form(v, w):
        F = grad(w["d"]) + np.eye(3)[:, :, None, None]
        E = 0.5 * (mul(transpose(F), F) - np.eye(3)[:, :, None, None])
        S = lam * (E[0, 0] + E[1, 1] + E[2, 2]) * np.eye(3)[:, :, None, None] + 2 * mu * E
        return ddot(mul(F, S), grad(v))

    return form


def tangent_form(lam, mu):
    """scikit-fem BilinearForm of the consistent SVK tangent at ``w['d']`` (the oracle)."""
    from skfem import BilinearForm
    from skfem.helpers import ddot, grad, mul, transpose

    @BilinearForm
    def form(u, v, w):
        F = grad(w["d"]) + np.eye(3)[:, :, None, None]
        E = 0.5 * (mul(transpose(F), F) - np.eye(3)[:, :, None, None])
        S = lam * (E[0, 0] + E[1, 1] + E[2, 2]) * np.eye(3)[:, :, None, None] + 2 * mu * E
        dE = 0.5 * (mul(transpose(F), grad(u)) + mul(transpose(grad(u)), F))
        dS = lam * (dE[0, 0] + dE[1, 1] + dE[2, 2]) * np.eye(3)[:, :, None, None] + 2 * mu * dE
        return ddot(mul(grad(u), S) + mul(F, dS), grad(v))

    return form
