"""Energy-conserving sampling and weighting (ECSW, Farhat, Avery, Chapman & Cortial 2014).

The reduced elastic force is a sum over elements, ``f(eta) = sum_e Phi_e^T f_e(Phi_e eta)``.
ECSW replaces the sum by one over a few elements ``e`` in ``E`` with weights ``xi_e >= 0``,
chosen so that the weighted sum reproduces the full one on training states ``eta_s``:

    min |G xi - b|  subject to  xi >= 0,    G[(s, i), e] = (Phi_e^T f_e(Phi_e eta_s))_i / |b_s|,
    b = G 1  (xi = 1 is the exact quadrature),

solved by the Lawson-Hanson active-set method stopped once ``|G xi - b| <= TOLERANCE |b|``
(:func:`sparse_nnls`): each outer step adds the element most correlated with the residual, so
the solution is sparse.  The iterations are capped (``3 n`` for ``n`` elements, as scipy's
``nnls``); a selection that stops above the tolerance (the cap, or no element left that lowers
the residual) is kept with a warning that gives its residual (:func:`ecsw_warnings`), and the
run's ``summary.json`` records both figures under ``reduction.ecsw``.

Each weighted element is an element of the mesh with its quadrature weights scaled by ``xi_e``, so the weighted body is still a sum of Saint Venant-Kirchhoff
elements: its force derives from an energy (hence "energy-conserving") and projects to exact
polynomial tensors (:func:`flexdyn.models.reduced.tensors.project`) on ``|E|`` elements instead of all,
which is what makes the cubic tensor affordable on a large mesh.

The training states are random combinations of the basis at three sizes (largest nodal
displacement 0.5 %, 2 % and 8 % of the body's extent), ``SAMPLES`` per size, from a fixed seed.
"""

from types import SimpleNamespace

import numpy as np

from ..solid.elasticity import ElasticKernel

__all__ = ["ecsw_kernel", "ecsw_warnings", "sparse_nnls", "TOLERANCE", "SAMPLES"]

TOLERANCE = 1e-4  #: relative residual of the training forces at which the element selection stops
SAMPLES = 8  #: training states per size
_SIZES = (0.005, 0.02, 0.08)


def sparse_nnls(G, b, tolerance, max_iterations=None):
    """Non-negative ``x`` with ``|G x - b| <= tolerance |b|`` and few non-zeros (Lawson-Hanson, stopped early).

    ``max_iterations`` caps the least-squares solves, outer and inner steps together (default
    ``3 n`` for ``n`` columns, as scipy's ``nnls``): the iteration then stops where it is, with
    ``x`` feasible and its residual returned for the caller to check against ``tolerance``.

    Returns
    -------
    (x, residual)
        ``residual`` is ``|G x - b| / |b|``.
    """
    n = G.shape[1]
    budget = 3 * n if max_iterations is None else int(max_iterations)
    x, passive = np.zeros(n), np.zeros(n, dtype=bool)
    target = tolerance * np.linalg.norm(b)
    r = b.copy()
    while np.linalg.norm(r) > target and not passive.all() and budget > 0:
        w = G.T @ r
        w[passive] = -np.inf
        j = int(np.argmax(w))
        if w[j] <= 0:
            break
        passive[j] = True
        while budget > 0:
            budget -= 1
            z = np.zeros(n)
            z[passive] = np.linalg.lstsq(G[:, passive], b, rcond=None)[0]
            negative = passive & (z <= 0)
            if not negative.any():
                x = z
                break
            alpha = np.min(x[negative] / (x[negative] - z[negative]))
            x = x + alpha * (z - x)
            passive &= x > 1e-14 * np.abs(x).max()
            x[~passive] = 0.0
        r = b - G @ x
    return x, float(np.linalg.norm(r) / np.linalg.norm(b))


def _element_forces(kernel, fields, eta):
    """``Phi_e^T f_e(Phi_e eta)`` of every element, (nel, N)."""
    U = np.einsum("jnc,j->nc", fields, eta)
    f, _ = kernel.force(U)
    return np.einsum("eai,jeai->ej", f, fields[:, kernel.nodes], optimize=True)


def ecsw_kernel(kernel, fields, size, tolerance=TOLERANCE):
    """The weighted elements of ECSW as a kernel that :func:`flexdyn.models.reduced.tensors.project` takes.

    Parameters
    ----------
    kernel : ElasticKernel or SelectiveKernel
        The full body's.
    fields : (N, nnodes, 3) array
        The basis as nodal fields.
    size : float
        The body's largest extent (m): the scale of the training states.
    tolerance : float
        Relative residual of the training forces.

    Returns
    -------
    (kernel, info)
        ``info``: ``elements`` kept, ``of`` (the mesh's), ``residual`` (relative, on the training set).
    """
    rng = np.random.default_rng(2014)
    largest = np.sqrt((fields**2).sum(axis=2)).max(axis=1)  # (N,) per unit coordinate
    blocks = []
    for fraction in _SIZES:
        for _ in range(SAMPLES):
            eta = rng.standard_normal(fields.shape[0]) / largest
            U = np.einsum("jnc,j->nc", fields, eta)
            eta *= fraction * size / np.sqrt((U**2).sum(axis=1)).max()
            c = _element_forces(kernel, fields, eta)
            blocks.append(c.T / np.linalg.norm(c.sum(axis=0)))
    G = np.vstack(blocks)
    xi, residual = sparse_nnls(G, G.sum(axis=1), tolerance)
    keep = np.flatnonzero(xi > 0)
    parts = [ElasticKernel(p.g[keep], p.w[keep] * xi[keep, None], p.nodes[keep], p.lam, p.mu, p.linear)
             for p in getattr(kernel, "parts", (kernel,))]
    weighted = SimpleNamespace(parts=parts, nodes=kernel.nodes[keep], linear=kernel.linear)
    return weighted, {"elements": int(keep.size), "of": int(kernel.nodes.shape[0]), "residual": residual,
                      "tolerance": tolerance}


def ecsw_warnings(info):
    """The warning of an ECSW selection (``info`` of :func:`ecsw_kernel`, or None) whose training residual
    is above its tolerance, as a list (empty when it met it)."""
    if not info or info["residual"] <= info["tolerance"]:
        return []
    return [f"ECSW's element selection stopped at a training residual of {info['residual']:.3g}, above its "
            f"tolerance {info.get('tolerance', TOLERANCE):g} ({info['elements']} of {info['of']} elements): the "
            "reduced elastic force is that much less accurate; reduced.quadrature = \"exact\" has no such error"]
