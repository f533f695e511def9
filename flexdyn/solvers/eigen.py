"""Eigen back ends of the linearized gyroscopic problem ``(lambda^2 M + lambda C + K) X = 0``.

With ``x = X e^{lambda t}`` the quadratic problem is solved in first-order form

    [[0, I], [-K, -C]] z = lambda [[I, 0], [0, M]] z,

densely (``scipy.linalg.eig``, :func:`eigen_dense`) for a dense ``K`` and by shift-invert
Arnoldi about ``sigma = 0`` (``scipy.sparse.linalg.eigs``, only ``K`` is factorized,
:func:`eigen_sparse`) for a sparse one.  :func:`spectrum` sorts the roots into signed
frequencies and growth rates; :func:`stiffness_indicator` is the lowest eigenvalue of the
symmetric stiffness against the mass, whose sign change is the critical speed.  The sweep over
speeds that uses them is :mod:`flexdyn.analysis.modes`.

Every ARPACK solve ends: it runs through :data:`ATTEMPTS` (a tolerance, a number of Arnoldi vectors
and a cap on the restarts each), then, for a pencil of at most :data:`DENSE_LIMIT` unknowns, the dense
solver; past that it raises :class:`flexdyn.errors.SolverError` with what was tried.  Without a cap
ARPACK restarts up to ``10 n`` times: a tolerance at the limit of what the factorized operator
resolves (the shift-invert of a slender solid's ``K`` left a relative residual of 6e-6 on a 24,300-unknown
strip) kept a sweep of that strip with a swept tip in ``eigs`` for over ten minutes.
"""

import re

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError
from .linear import factorize

__all__ = ["eigen", "eigen_dense", "eigen_sparse", "lowest_modes", "shapes_at", "spectrum", "stiffness_indicator", "ATTEMPTS",
           "DENSE_LIMIT"]

#: ARPACK's attempts in turn, per problem: (relative tolerance on the Ritz residuals, factor on the number
#: of Arnoldi vectors ``ncv``, most restarts).  ``"quadratic"``: the tolerance is relative to each Ritz
#: value, while the factorized operator's round-off is relative to the largest, so the highest wanted
#: roots of a slender solid can sit below what it resolves.  On a 24,300-unknown strip 1e-12 took 305
#: operator applications where 1e-10 and 1e-8 took 58 (the first Arnoldi pass); on the strip with a swept
#: tip 1e-12 never ended, and at 78.54 rad/s 1e-10 did not converge in 10 restarts where 1e-8 converged
#: at once (12,150 unknowns: 15 s against 85 s through the 1e-10 attempt).  At 1e-8 the frequencies
#: agreed with 1e-12's to 1.5e-10 (far below the discretization's error).  The second attempt loosens to
#: 1e-6 and doubles the vectors (near-coincident roots, a cluster at the edge of the wanted set).
#: ``"stiffness"`` (symmetric: the error of a Ritz value is the square of its residual's): 1e-12 as
#: before.  The factor may be below 1 (a test's forced failure); the vectors are at most the operator's size.
ATTEMPTS = {"quadratic": ((1e-8, 1, 10), (1e-6, 2, 30)), "stiffness": ((1e-12, 1, 30), (1e-10, 2, 30))}
#: unknowns up to which a sparse solve that does not converge falls back to the dense one: the QZ of the
#: 2n x 2n pencil grows as n^3 (1,092 unknowns took 507 s on a loaded 2-core machine; 400 take a twentieth)
DENSE_LIMIT = 400


def eigen(K, C, M, count, lu=None, vectors=False, notes=None):
    """Roots (and with ``vectors`` the displacement eigenvectors) of the quadratic problem: all of them
    densely for a dense ``K``, the ``2 count + 4`` nearest zero by shift-invert for a sparse one
    (``notes``: see :func:`eigen_sparse`)."""
    return eigen_sparse(K, C, M, count, lu, vectors, notes) if sp.issparse(K) else eigen_dense(K, C, M, vectors)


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


def shapes_at(K, C, M, lam, sweeps=2):
    """Displacement eigenvectors (n, len(lam)) of the quadratic problem at its roots ``lam`` (known), by inverse
    iteration: ``X <- (lambda^2 M + lambda C + K)^-1 X`` from a fixed start, normalized, ``sweeps`` times
    (Golub & Van Loan, Sec. 7.6.1): one complex factorization per root, in place of the eigenvectors of the
    whole 2n x 2n pencil (a fifth of the QZ's time without them on 576 unknowns)."""
    from scipy.linalg import lu_factor, lu_solve

    dense = [A.toarray() if sp.issparse(A) else np.asarray(A) for A in (K, C, M)]
    start = _start(dense[0].shape[0]).astype(complex)
    out = np.empty((start.size, len(lam)), complex)
    for j, root in enumerate(lam):
        factors = lu_factor(root * root * dense[2] + root * dense[1] + dense[0], check_finite=False)
        x = start
        for _ in range(sweeps):
            x = lu_solve(factors, x, check_finite=False)
            x = x / np.linalg.norm(x)
        out[:, j] = x
    return out


def _start(n):
    """A fixed pseudo-random Arnoldi start vector: reproducible results (ARPACK's default is random)."""
    return np.random.default_rng(12345).standard_normal(n)


def _arpack(solve, problem, ncv, limit, notes):
    """``solve(tol, ncv, maxiter)`` through ``ATTEMPTS[problem]``: ``(result, failures)``, the result
    None when no attempt converged.

    ``ncv``: the first attempt's Arnoldi vectors, ``limit`` their most; a result after a failure appends
    what failed and what converged to ``notes`` (a list, or None).
    """
    from scipy.sparse.linalg import ArpackNoConvergence

    failures = []
    for tol, factor, restarts in ATTEMPTS[problem]:
        vectors = min(limit, int(factor * ncv))
        try:
            out = solve(tol, vectors, restarts)
        except ArpackNoConvergence as exc:
            count = re.search(r"\d+/\d+", str(exc))  # "No convergence (11 iterations, 26/28 eigenvectors converged)"
            failures.append(f"not converged in {restarts} restarts at tolerance {tol:g} with {vectors} vectors"
                            + (f" (ARPACK: {count.group()} converged)" if count else ""))
            continue
        if failures and notes is not None:
            notes.append(f"{problem}: {'; '.join(failures)}; converged at tolerance {tol:g} with {vectors} vectors")
        return out, failures
    return None, failures


def eigen_sparse(K, C, M, count, lu=None, vectors=False, notes=None):
    """Roots of det(lambda^2 M + lambda C + K) nearest 0: Arnoldi on (A - 0 B)^-1 B, factorizing K only.

    With ``A = [[0, I], [-K, -C]]`` and ``B = diag(I, M)``, ``A^-1 B (x, y) = (-K^-1 (M y + C x), x)``,
    whose eigenvalues are ``1 / lambda`` (the eigenvectors are the pencil's).  ``lu``: a factorization of
    ``K`` to reuse.  Returns ``(lambda, X)`` as :func:`eigen_dense`.

    ARPACK runs through ``ATTEMPTS["quadratic"]``; when none converges, a pencil of at most :data:`DENSE_LIMIT`
    unknowns is solved densely (all its roots), a larger one raises SolverError.  ``notes``: a list to
    which a fallback taken is appended (what failed, what converged).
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
    operator = LinearOperator((2 * n, 2 * n), matvec=op, dtype=float)
    out, failures = _arpack(lambda tol, ncv, maxiter: eigs(operator, k=k, which="LM", return_eigenvectors=vectors,
                                                           ncv=ncv, tol=tol, v0=_start(2 * n), maxiter=maxiter),
                            "quadratic", max(2 * k + 1, 40), 2 * n, notes)
    if out is None:
        return _dense_fallback(K, C, M, vectors, failures, notes)
    nu, X = (out[0], out[1][:n]) if vectors else (out, None)
    nonzero = np.abs(nu) > 0
    return 1.0 / nu[nonzero], (X[:, nonzero] if vectors else None)


def _dense_fallback(K, C, M, vectors, failures, notes):
    """:func:`eigen_dense` after ARPACK failed, for a pencil small enough (:func:`_dense_allowed`)."""
    _dense_allowed(K.shape[0], "quadratic", failures, notes)
    return eigen_dense(K.toarray(), C.toarray(), M.toarray(), vectors)


def _dense_allowed(n, problem, failures, notes):
    """After ARPACK's ``failures`` on ``problem``: SolverError for more than :data:`DENSE_LIMIT` unknowns,
    else the dense fallback's note."""
    tried = "; ".join(failures)
    if n > DENSE_LIMIT:
        raise SolverError(f"ARPACK did not converge ({tried}); {n} unknowns are too many for the dense solver "
                          f"(at most {DENSE_LIMIT})")
    if notes is not None:
        notes.append(f"{problem}: {tried}; solved densely ({n} unknowns)")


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


def lowest_modes(K, M, count, lu=None, vectors=True, notes=None):
    """The ``count`` eigenvalues ``kappa`` of the symmetric ``K X = kappa M X`` nearest zero (ascending) and,
    with ``vectors``, their vectors as columns: shift-invert ``eigsh`` about 0 reusing ``lu`` (a
    factorization of ``K``), through ``ATTEMPTS["stiffness"]`` (capped restarts), then the dense solver for at
    most :data:`DENSE_LIMIT` unknowns, else SolverError (as :func:`eigen_sparse`; ``notes`` likewise)."""
    from scipy.linalg import eigh
    from scipy.sparse.linalg import LinearOperator, eigsh

    n = K.shape[0]
    lu = lu or factorize(sp.csc_matrix(K))
    inverse = LinearOperator(K.shape, matvec=lambda b: lu.solve(np.asarray(b).ravel()), dtype=float)
    M = sp.csc_matrix(M)
    out, failures = _arpack(lambda tol, ncv, maxiter: eigsh(
        K, k=count, M=M, sigma=0.0, which="LM", return_eigenvectors=vectors, tol=tol, ncv=ncv, maxiter=maxiter,
        OPinv=inverse, v0=_start(n)), "stiffness", min(n, max(2 * count + 1, 20)), n, notes)
    if out is None:
        _dense_allowed(n, "stiffness", failures, notes)
        dense = sp.csr_matrix(K).toarray()
        out = eigh(0.5 * (dense + dense.T), M.toarray(), eigvals_only=not vectors, subset_by_index=(0, count - 1))
    values, X = out if vectors else (out, None)
    order = np.argsort(values)
    return (values[order], X[:, order]) if vectors else values[order]


def stiffness_indicator(K, M, lu=None, notes=None):
    """Lowest eigenvalue ``kappa`` of ``K_s X = kappa M X``, ``K_s = (K + K^T)/2`` ((rad/s)^2).

    Negative when the steady state is statically unstable; zero at the critical speed.
    Dense: all eigenvalues; sparse: the lowest of the three nearest zero (:func:`lowest_modes`;
    a mode far below zero, well past a second critical speed, can be missed), reusing
    ``lu`` (a factorization of ``K``) when ``K`` is symmetric, as it is at a steady state.
    """
    if sp.issparse(K):
        K = sp.csr_matrix(K)
        Ks = (0.5 * (K + K.T)).tocsc()
        k = min(3, K.shape[0] - 1)  # the lowest of the few nearest zero: robust past a second crossing
        symmetric = abs(K - K.T).max() <= 1e-13 * abs(K).max()
        return float(np.min(lowest_modes(Ks, M, k, lu if symmetric else None, vectors=False, notes=notes)))
    from scipy.linalg import eigh

    return float(eigh(0.5 * (K + K.T), M, eigvals_only=True, subset_by_index=(0, 0))[0])
