"""Eigen back ends of the linearized gyroscopic problem ``(lambda^2 M + lambda C + K) X = 0``.

With ``x = X e^{lambda t}`` the quadratic problem is solved in first-order form

    [[0, I], [-K, -C]] z = lambda [[I, 0], [0, M]] z,

densely (``scipy.linalg.eig``, :func:`eigen_dense`) for a dense ``K`` and by shift-invert
Arnoldi about ``sigma = 0`` (``scipy.sparse.linalg.eigs``, only ``K`` is factorized,
:func:`eigen_sparse`) for a sparse one.  :func:`spectrum` sorts the roots into signed
frequencies and growth rates; :func:`stiffness_indicator` is the lowest eigenvalue of the
symmetric stiffness against the mass, whose sign change is the critical speed.  The sweep over
speeds that uses them is :mod:`flexdyn.analysis.modes`.
"""

import numpy as np
import scipy.sparse as sp

from .linear import factorize

__all__ = ["eigen", "eigen_dense", "eigen_sparse", "spectrum", "stiffness_indicator"]


def eigen(K, C, M, count, lu=None, vectors=False):
    """Roots (and with ``vectors`` the displacement eigenvectors) of the quadratic problem: all of them
    densely for a dense ``K``, the ``2 count + 4`` nearest zero by shift-invert for a sparse one."""
    return eigen_sparse(K, C, M, count, lu, vectors) if sp.issparse(K) else eigen_dense(K, C, M, vectors)


def eigen_dense(K, C, M, vectors=False):
    """All roots ``lambda`` of the quadratic problem (and, with ``vectors``, the displacement parts
    ``X`` of the eigenvectors as columns)."""
    from scipy.linalg import eig

    n = K.shape[0]
    Z, I = np.zeros((n, n)), np.eye(n)
    if np.array_equal(M, I):  # a mass-orthonormal model: the standard problem, which LAPACK balances
        out = eig(np.block([[Z, I], [-K, -C]]), right=vectors)  # (QZ loses 1e-5 on a reduced solid's stiff K)
    else:
        out = eig(np.block([[Z, I], [-K, -C]]), np.block([[I, Z], [Z, M]]), right=vectors)
    lam, X = (out[0], out[1][:n]) if vectors else (out, None)
    finite = np.isfinite(lam)
    return lam[finite], (X[:, finite] if vectors else None)


def _start(n):
    """A fixed pseudo-random Arnoldi start vector: reproducible results (ARPACK's default is random)."""
    return np.random.default_rng(12345).standard_normal(n)


def eigen_sparse(K, C, M, count, lu=None, vectors=False):
    """Roots of det(lambda^2 M + lambda C + K) nearest 0: Arnoldi on (A - 0 B)^-1 B, factorizing K only.

    With ``A = [[0, I], [-K, -C]]`` and ``B = diag(I, M)``, ``A^-1 B (x, y) = (-K^-1 (M y + C x), x)``,
    whose eigenvalues are ``1 / lambda`` (the eigenvectors are the pencil's).  ``lu``: a factorization of
    ``K`` to reuse.  Returns ``(lambda, X)`` as :func:`eigen_dense`.
    """
    from scipy.sparse.linalg import LinearOperator, eigs

    n = K.shape[0]
    lu = lu or factorize(sp.csc_matrix(K))
    K, C, M = sp.csr_matrix(K), sp.csr_matrix(C), sp.csr_matrix(M)

    def op(z):
        z = np.asarray(z).ravel()
        x, y = z[:n], z[n:]
        return np.concatenate([-lu.solve(M @ y + C @ x), x])

    k = min(2 * count + 4, 2 * n - 2)
    out = eigs(LinearOperator((2 * n, 2 * n), matvec=op, dtype=float), k=k, which="LM",
               return_eigenvectors=vectors, ncv=min(2 * n, max(2 * k + 1, 40)), tol=1e-12, v0=_start(2 * n))
    nu, X = (out[0], out[1][:n]) if vectors else (out, None)
    nonzero = np.abs(nu) > 0
    return 1.0 / nu[nonzero], (X[:, nonzero] if vectors else None)


def spectrum(lam, count=None, rtol=1e-7):
    """Signed frequencies and growth rates (rad/s) from the roots ``lambda`` of the quadratic problem.

    * an oscillatory root ``mu + i w`` (``w > 0``): frequency ``w``, growth rate ``mu`` (0 when
      ``|mu| <= rtol |lambda|``, the neutral stability of a conservative gyroscopic system;
      ``mu > 0`` is flutter);
    * a real root ``+mu`` (``mu > 0``, divergence): frequency ``-mu``, growth rate ``mu``.

    Conjugates and the real ``-mu`` of each divergent pair are dropped, and so is the decaying mirror
    ``-mu + i w`` of a flutter root (the gyroscopic spectrum is symmetric under ``lambda -> -conj
    lambda``).  ``|Im| <= rtol |lambda|`` counts as real.

    Returns
    -------
    (frequencies, growth, index)
        Ascending by frequency; ``index`` points into ``lam``.  With ``count``: the first ``count``,
        padded with NaN (index -1).
    """
    lam = np.asarray(lam, complex)
    scale = np.maximum(np.abs(lam), 1e-300)
    real = np.abs(lam.imag) <= rtol * scale
    growth = np.where(np.abs(lam.real) <= rtol * scale, 0.0, lam.real)
    oscillatory = np.flatnonzero(~real & (lam.imag > 0))
    kept = []
    for i in oscillatory[np.argsort(-growth[oscillatory])]:  # growing roots first, then their mirrors
        if not any(growth[j] > 0 and abs(lam[i] + np.conj(lam[j])) <= rtol * scale[j] for j in kept):
            kept.append(i)
    divergent = np.flatnonzero(real & (lam.real > 0))
    index = np.concatenate([np.array(kept, int), divergent])
    freqs = np.concatenate([lam.imag[kept], -lam.real[divergent]])
    order = np.argsort(freqs, kind="stable")
    freqs, growth, index = freqs[order], growth[index[order]], index[order]
    if count is not None:
        pad = max(0, count - freqs.size)
        freqs = np.concatenate([freqs[:count], np.full(pad, np.nan)])
        growth = np.concatenate([growth[:count], np.full(pad, np.nan)])
        index = np.concatenate([index[:count], np.full(pad, -1, int)])
    return freqs, growth, index


def stiffness_indicator(K, M, lu=None):
    """Lowest eigenvalue ``kappa`` of ``K_s X = kappa M X``, ``K_s = (K + K^T)/2`` ((rad/s)^2).

    Negative when the steady state is statically unstable; zero at the critical speed.
    Dense: all eigenvalues; sparse: the lowest of the three nearest zero (``eigsh``, ``sigma = 0``;
    a mode far below zero, well past a second critical speed, can be missed), reusing
    ``lu`` (a factorization of ``K``) when ``K`` is symmetric, as it is at a steady state.
    """
    if sp.issparse(K):
        from scipy.sparse.linalg import LinearOperator, eigsh

        K = sp.csr_matrix(K)
        Ks = (0.5 * (K + K.T)).tocsc()
        k = min(3, K.shape[0] - 1)  # the lowest of the few nearest zero: robust past a second crossing
        symmetric = abs(K - K.T).max() <= 1e-13 * abs(K).max()
        if lu is None or not symmetric:
            lu = factorize(Ks)
        inverse = LinearOperator(K.shape, matvec=lambda b: lu.solve(np.asarray(b).ravel()), dtype=float)
        vals = eigsh(Ks, k=k, M=sp.csc_matrix(M), sigma=0.0, which="LM", return_eigenvectors=False, tol=1e-12,
                     OPinv=inverse, v0=_start(K.shape[0]))
        return float(np.min(vals))
    from scipy.linalg import eigh

    return float(eigh(0.5 * (K + K.T), M, eigvals_only=True, subset_by_index=(0, 0))[0])
