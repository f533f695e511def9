"""The linear-solver seam: one interface for every system Newton, the equilibria and the modes solve.

A :class:`LinearSolver` keeps the factors (or the preconditioner) of the last
matrix it was given:

``factorize(A)``
    makes ``A`` the matrix of the following solves (a direct back end factors
    it; GMRES takes it as its operator and keeps its preconditioner); returns
    the solver, so ``solver.factorize(A).solve(b)`` reads as before;
``solve(b)``
    the solution of ``A x = b`` with the last ``A``;
``refresh()``
    drops what is kept beyond the last ``A`` (GMRES's preconditioner), so that
    the next ``factorize`` starts afresh: after a failed step, or after a solve
    with a matrix of another kind (the mass matrix of the initial accelerations).

Each solver counts its work in :attr:`LinearSolver.stats` (factorizations,
solves, Krylov iterations, refreshes of a preconditioner whose iterations grew,
and their times); :meth:`LinearSolver.summary`
is what a run writes to ``summary.json``.

Back ends (``solver.linear`` in a scene): ``dense`` (LAPACK, with a compiled LU
below :data:`flexdyn.solvers.linalg.SMALL` unknowns), ``superlu`` (scipy),
``pardiso`` (MKL PARDISO through the optional pypardiso), ``gmres`` (scipy's
GMRES, for the tangent is not symmetric through the Coriolis block,
preconditioned with the kept factors of an earlier matrix and refactored when
the iterations grow past a threshold; ``gmres-symmetric`` with PARDISO's
factors of the symmetric part, ``gmres-amg`` with pyamg's smoothed aggregation
on the rigid-body modes, :class:`AMG`, ``gmres-sections`` with a two-level multigrid cycle
on the coarse space of a solid's section planes, :class:`TwoLevel`), and ``auto``: :func:`choose`, by the
matrix's kind and size and by purpose (time stepping, :func:`make`, or the accurate solves of the
modes and equilibria, :func:`factorize`).
"""

import glob
import os
import sys
import time
from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack

from ..errors import SolverError
from . import linalg, multigrid

__all__ = ["LinearSolver", "Statistics", "Dense", "SuperLU", "Pardiso", "SymmetricPart", "AMG", "TwoLevel", "GMRES",
           "BACKENDS", "NotInstalled", "WillNotFit", "available_memory", "LARGE",
           "make", "choose", "factorize"]


class NotInstalled(ImportError):
    """A back end named explicitly whose package is missing; the message says how to install it."""


class WillNotFit(SolverError):
    """A direct factorization refused before it starts: its back end's estimate of the memory it needs
    exceeds what the machine has available (:class:`Pardiso`; SuperLU gives no estimate).

    A solver failure (exit 3), not a scene error: the scene is valid, and whether it fits depends on
    the machine and on what else runs on it at the time; the run has set up and written its
    outputs when the first factorization is refused.
    """


def available_memory():
    """The memory the machine has available now (bytes): ``MemAvailable`` of ``/proc/meminfo``, or
    None where there is none (then nothing is refused)."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


@dataclass
class Statistics:
    """What a solver did: counts and wall times (s)."""

    factorizations: int = 0
    solves: int = 0
    iterations: int = 0
    refreshes: int = 0
    factorize_s: float = 0.0
    solve_s: float = 0.0


class LinearSolver(ABC):
    """Factors of one matrix at a time, reused over any number of right-hand sides.

    Subclasses implement ``_factorize(A)`` and ``_solve(b)``; a singular matrix
    raises :class:`numpy.linalg.LinAlgError`.
    """

    name = "abstract"
    #: Newton keeps a factorized tangent over iterations and steps with this solver (modified Newton).
    reuse_tangents = True

    def __init__(self):
        self.stats = Statistics()
        self.matrix = None

    def factorize(self, A):
        """Make ``A`` the matrix of the following solves; return the solver."""
        start = time.perf_counter()
        self.matrix = A
        self._factorize(A)
        self.stats.factorizations += 1
        self.stats.factorize_s += time.perf_counter() - start
        return self

    def solve(self, b, **options):
        """Solution of ``A x = b`` with the last factorized ``A``; ``options``: a solver's own, passed to its
        ``_solve`` (:class:`flexdyn.solvers.iterative.StiffnessCG`'s tolerance and start)."""
        start = time.perf_counter()
        x = self._solve(np.asarray(b, dtype=float), **options)
        self.stats.solves += 1
        self.stats.solve_s += time.perf_counter() - start
        return x

    def solve_to(self, b, rtol):
        """Solution of ``A x = b`` whose relative residual ``|b - A x| / |b|`` need only be ``rtol`` (an inexact
        Newton step's forcing term): an iterative solver stops there (or at its own, tighter, tolerance);
        a direct one solves as :meth:`solve`."""
        return self.solve(b)

    def refresh(self):
        """Forget what is kept beyond the last matrix; the next :meth:`factorize` starts afresh."""

    def near_nullspace(self, modes):
        """Take ``modes`` (n, k), the vectors of small energy of the following matrices (a free
        body's rigid-body modes), for a preconditioner that uses them (:class:`AMG`); others ignore them."""

    def coarse_space(self, prolongation):
        """Take ``prolongation``, a function of a kind (``"sections"``, ``"linear"``) returning the
        (n, m) sparse prolongation from a coarse space of that kind to the unknowns of the following
        matrices (a solid's :meth:`~flexdyn.models.solid.SolidModel.coarse_prolongation`),
        for a preconditioner that uses it (:class:`TwoLevel`, which calls
        it with the kind it needs at its first factorization); others ignore it."""

    def summary(self):
        """``{"name": ..., "factorizations": ..., ...}`` for ``summary.json``."""
        return {"name": self.name, **asdict(self.stats)}

    @abstractmethod
    def _factorize(self, A):
        """Factor ``A`` (or take it as the operator)."""

    @abstractmethod
    def _solve(self, b):
        """Solve with the kept factors."""


class Dense(LinearSolver):
    """LAPACK ``getrf``/``getrs``; below ``linalg.SMALL`` unknowns the compiled LU of :mod:`linalg`.

    A sparse matrix is densified (meant for the small tangents of the beam paths).
    """

    name = "dense"

    def _factorize(self, A):
        A = A.toarray() if sp.issparse(A) else np.ascontiguousarray(A, dtype=float)
        if A.shape[0] <= linalg.SMALL:
            self.lu = A  # the compiled LU factors on each solve: cheaper than LAPACK's calls at this size
            return
        self.lu, self.piv, info = lapack.dgetrf(A)
        if info != 0:
            raise np.linalg.LinAlgError(f"singular tangent (LAPACK getrf info {info})")

    def _solve(self, b):
        if self.lu.shape[0] <= linalg.SMALL:
            return linalg.solve(self.lu, b)
        x, _ = lapack.dgetrs(self.lu, self.piv, b)
        return x


class SuperLU(LinearSolver):
    """scipy's SuperLU with a column ordering: one of SuperLU's ``permc_spec``
    (``"MMD_AT_PLUS_A"``, the default, or ``"COLAMD"``), or ``"RCM"``, a reverse Cuthill-McKee
    pre-permutation of rows and columns (dense rows, as of rigid coordinates, last) and
    SuperLU's natural order.

    On Example 1's beam refined (Hex2, full clamp) COLAMD factors 1.5, 1.2-1.3 and 1.9-2.2 times
    faster than the minimum degree ordering of ``A^T + A`` at 23.5k, 78k and 162k unknowns
    (benchmarks/RESULTS.md, the scale ladder), but its unsymmetric pivoting loses digits on
    a stiffness of condition number 5e11: shift-invert about zero then misses the second of
    a slender solid's two equal bending modes (tests/test_modes.py).  The minimum degree
    ordering of ``A^T + A`` keeps the pivots on the diagonal and stays the default;
    ``solver.linear = "superlu-colamd"`` takes the faster one for time stepping.
    """

    name = "superlu"

    def __init__(self, ordering="MMD_AT_PLUS_A"):
        super().__init__()
        self.ordering = ordering
        self.permutation = None

    def _factorize(self, A):
        from scipy.sparse.csgraph import reverse_cuthill_mckee
        from scipy.sparse.linalg import splu

        A = sp.csc_matrix(A)
        if self.ordering == "RCM":  # a symmetric band-reducing pre-permutation, then SuperLU's natural order
            counts = np.diff(A.indptr)
            dense = counts > 10 * np.median(counts)  # rigid coordinates coupled to every node: last
            keep = np.flatnonzero(~dense)
            band = reverse_cuthill_mckee(A[keep][:, keep].tocsr(), symmetric_mode=True)
            self.permutation = np.concatenate([keep[band], np.flatnonzero(dense)])
            A = A[self.permutation][:, self.permutation].tocsc()
        try:
            self.lu = splu(A, permc_spec="NATURAL" if self.ordering == "RCM" else self.ordering)
        except RuntimeError as exc:  # SuperLU reports a singular matrix this way
            raise np.linalg.LinAlgError(f"singular tangent ({exc})") from exc

    def summary(self):
        return {**super().summary(), "ordering": self.ordering}

    def _solve(self, b):
        if self.permutation is None:
            return self.lu.solve(b)
        x = np.empty_like(b)
        x[self.permutation] = self.lu.solve(b[self.permutation])
        return x


def _pypardiso():
    """pypardiso, imported with ``PYPARDISO_MKL_RT`` pointing at the environment's own MKL runtime when
    it is where the mkl wheel puts it (``lib/libmkl_rt.so.*``, ``Library/bin/mkl_rt.*.dll``): else
    pypardiso globs the whole of ``sys.prefix/lib`` for it, at import and at each solver, 2.7 s
    each in this project's environment (vtk, gmsh, numba).  A variable set by the user stays."""
    if "PYPARDISO_MKL_RT" not in os.environ:
        found = sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*"))
                       + glob.glob(os.path.join(sys.prefix, "Library", "bin", "mkl_rt*.dll")), key=len)
        if found:
            os.environ["PYPARDISO_MKL_RT"] = found[0]
    try:
        import pypardiso
    except ImportError as exc:
        raise NotInstalled("the PARDISO back end needs pypardiso: pip install 'flexdyn[pardiso]' "
                           "(or pip install pypardiso)") from exc
    return pypardiso


class Pardiso(LinearSolver):
    """MKL PARDISO (pypardiso): nested-dissection ordering, supernodal LU with static pivoting.

    Static pivoting (perturbed tiny pivots, then iterative refinement) does not
    fill in on a badly deformed tangent the way partial pivoting can.

    A matrix of a new pattern is analysed first (phase 11), and a factorization whose peak
    memory by the analysis's estimate (:meth:`peak_memory`) exceeds :func:`available_memory`
    is refused (:class:`WillNotFit`) before it starts.
    """

    name = "pardiso"
    MTYPE = 11  #: real, nonsymmetric
    #: PARDISO's parameters (1-based): set here (1), METIS nested dissection (2), no iterative refinement
    #: unless pivots were perturbed (8 = 0; MKL's defaults refine twice on every solve, tripling its
    #: cost), pivots perturbed at 1e-13 (10), scaling and matching for nonsymmetric matrices (11, 13)
    IPARM = {1: 1, 2: 2, 8: 0, 10: 13, 11: 1, 13: 1}
    #: Relative residual a solve must reach when pivots were perturbed (else the matrix counts as singular).
    TOLERANCE = 1e-8

    def __init__(self):
        super().__init__()
        pypardiso = _pypardiso()
        self.solver = pypardiso.PyPardisoSolver(mtype=self.MTYPE)
        for key, value in self.IPARM.items():
            self.solver.set_iparm(key, value)
        self.pattern = None  #: (indptr, indices) of the matrix last analysed
        self.estimate = 0  #: the last analysis's estimate of the factorization's peak memory (bytes)

    def _factorize(self, A):
        import pypardiso

        self.csr = sp.csr_matrix(A)
        self.csr.sort_indices()
        pattern = (self.csr.indptr, self.csr.indices)
        same = self.pattern is not None and all(np.array_equal(a, b) for a, b in zip(pattern, self.pattern))
        try:
            if not same:  # the ordering and symbolic factors of a new pattern
                self._analyse(self.csr)
            self._numerical()
            if not same:
                self.pattern = tuple(a.copy() for a in pattern)
        except pypardiso.pardiso_wrapper.PyPardisoError as exc:
            self.pattern = None
            raise np.linalg.LinAlgError(f"singular tangent (PARDISO: {exc})") from exc

    def refresh(self):
        """The next factorization analyses afresh: its ordering, scaling and matching come from the
        values of the matrix it is given (after the mass matrix of the initial accelerations, or a
        failed step), not from the first matrix of this pattern."""
        self.pattern = None

    def _analyse(self, A):
        """PARDISO's analysis of ``A`` (phase 11: ordering, symbolic factorization), what it kept before
        released; raises :class:`WillNotFit` when the factorization would not fit in memory."""
        s = self.solver
        s.free_memory(everything=True)
        s._check_A(A)
        s.set_phase(11)
        s._call_pardiso(A, np.zeros((A.shape[0], 1)))
        self.estimate = need = self.peak_memory()
        available = available_memory()
        if need and available is not None and need > available:
            s.free_memory(everything=True)
            raise WillNotFit(
                f"PARDISO's factorization of the {A.shape[0]:,}-unknown tangent ({A.nnz:,} nonzeros) needs "
                f"{need / 1e9:.3g} GB by its analysis, and {available / 1e9:.3g} GB are available: refused "
                f"before it starts. Take solver.linear = \"gmres-sections\" (GMRES on a two-level cycle over "
                f"the section planes, no fill) or the reduced model (--model reduced)")

    def peak_memory(self):
        """The peak memory (bytes) of the numerical factorization and solves, by the last analysis:
        ``max(iparm(15), iparm(16) + iparm(17))`` KB (MKL's PARDISO reference: the analysis's peak, and
        its permanent memory plus the factorization's and solves'), read right after phase 11 (the
        numerical phase updates them); 0 before an analysis."""
        p = self.solver.get_iparm
        return 1024 * max(int(p(15)), int(p(16)) + int(p(17)))

    def _numerical(self):
        """PARDISO's phase 22 on :attr:`csr` (after :meth:`_analyse`, or on the pattern analysed before:
        the analysis is 30-45 % of a factorization at 162k unknowns); then marks it factorized for
        pypardiso's solve (phase 33).
        Through pypardiso's private ``_check_A``, ``_call_pardiso`` and ``factorized_A`` (0.4.7)."""
        s = self.solver
        s._check_A(self.csr)
        s.set_phase(22)
        s._call_pardiso(self.csr, np.zeros((self.csr.shape[0], 1)))
        s.factorized_A = s._hash_csr_matrix(self.csr) if self.csr.nnz > s.size_limit_storage else self.csr.copy()

    def _solve(self, b):
        x = self.solver.solve(self.csr, b)
        perturbed = int(self.solver.get_iparm(14))
        if not np.isfinite(x).all() or perturbed and (np.linalg.norm(self.csr @ x - b)
                                                      > self.TOLERANCE * np.linalg.norm(b)):
            raise np.linalg.LinAlgError(f"singular tangent (PARDISO perturbed {perturbed} pivots and "
                                        "the solution does not satisfy the system)")
        return x


class SymmetricPart(Pardiso):
    """PARDISO's Cholesky factors of the symmetric part ``(A + A^T)/2``: a preconditioner, not a solver.

    The solid's tangent is ``M + cq (K + centrifugal) + cv 2[w~] M`` with a
    skew Coriolis (and Euler) block that is a few per cent of ``M`` at
    Example 1's steps, so the symmetric part's factors (half the work and
    memory of an LU) precondition GMRES to a few iterations.  An indefinite
    symmetric part (past a critical speed) takes the symmetric indefinite
    factorization instead.
    """

    name = "pardiso-symmetric"
    MTYPE = 2  #: real, symmetric positive definite
    IPARM = {1: 1, 2: 2, 8: 0, 10: 8}  #: as :class:`Pardiso`'s; pivots perturbed at 1e-8 if indefinite

    def _factorize(self, A):
        import pypardiso

        self.csr = sp.triu(sp.csr_matrix(A) + sp.csr_matrix(A).T, format="csr") * 0.5
        for mtype in (2, -2):  # positive definite; else symmetric indefinite (Bunch-Kaufman)
            self.solver.set_matrix_type(mtype)
            try:
                self._analyse(self.csr)
                self._numerical()
                break
            except pypardiso.pardiso_wrapper.PyPardisoError as exc:
                if mtype == -2:
                    raise np.linalg.LinAlgError(f"singular tangent (PARDISO: {exc})") from exc

    def _solve(self, b):
        return self.solver.solve(self.csr, b)


class AMG(LinearSolver):
    """pyamg's smoothed aggregation on the symmetric part ``(A + A^T)/2``: one V-cycle a solve, a
    preconditioner for :class:`GMRES` (``solver.linear = "gmres-amg"``), not a solver.

    The aggregates' coarse spaces span the near-nullspace vectors given by
    :meth:`near_nullspace` (the solid's six rigid-body modes from its node
    coordinates, three components a node), else the three translations of
    node-major coordinates.  The hierarchy takes memory proportional to the
    matrix (no fill), which is what lets it go where a factorization's fill does
    not fit.
    """

    name = "amg"
    #: GMRES iterations past which the hierarchy is rebuilt: a V-cycle preconditions far less than
    #: a factorization (76 iterations to 1e-10 on a clamped block of 1,500 unknowns, tests/test_linear.py)
    THRESHOLD = 150

    def __init__(self, max_coarse=2000):
        super().__init__()
        try:
            import pyamg  # noqa: F401
        except ImportError as exc:
            raise NotInstalled("the gmres-amg back end needs pyamg: pip install 'flexdyn[amg]' "
                               "(or pip install pyamg)") from exc
        self.max_coarse = max_coarse
        self.modes = None

    def near_nullspace(self, modes):
        self.modes = np.asarray(modes, dtype=float)

    def _factorize(self, A):
        import pyamg

        A = sp.csr_matrix(A)
        n = A.shape[0]
        B = self.modes
        if B is None or B.shape[0] != n:  # the translations of node-major coordinates
            B = np.kron(np.ones((n // 3, 1)), np.eye(3)) if n % 3 == 0 else np.ones((n, 1))
        self.hierarchy = pyamg.smoothed_aggregation_solver(((A + A.T) * 0.5).tocsr(), B=B,
                                                           max_coarse=self.max_coarse)
        self.cycle = self.hierarchy.aspreconditioner(cycle="V")

    def _solve(self, b):
        return self.cycle.matvec(b)


class TwoLevel(LinearSolver):
    """One two-level cycle a solve: Chebyshev smoothing, the coarse correction ``P A_c^-1 P^T r``,
    Chebyshev smoothing again (:mod:`flexdyn.solvers.multigrid`); a preconditioner for :class:`GMRES`
    (``solver.linear = "gmres-sections"``; the linear elements' coarse space, p-multigrid, only as
    ``GMRES(direct=TwoLevel("linear"))``: slower on every body measured), not a solver.

    Parameters
    ----------
    space : str
        The kind of coarse space asked of the model's prolongation (:meth:`coarse_space`):
        ``"sections"`` or ``"linear"``.
    degree : int
        Matrix products of each smoothing (the degree of its Chebyshev polynomial).
    ratio : float
        The smoothing interval ``(high / ratio, high)`` of the spectrum of ``D^-1 A``: the part
        above ``high / ratio`` is what the smoother damps, the coarse level takes the rest
        (on Example 1's 80x6x6 beam with quadratic sections: 30 GMRES iterations with degree 4 and
        ratio 40, 40 with 3 and 20, 59 with 2 and 10; benchmarks/RESULTS.md).
    power_steps : int
        Power iterations for the largest eigenvalue of ``D^-1 A`` (taken 10 % larger: the
        iteration approaches it from below).
    """

    #: GMRES iterations past which the coarse level and smoother are rebuilt from the current tangent:
    #: twice the most measured on a fresh build (29, a 10 x 10 section; benchmarks/RESULTS.md).
    THRESHOLD = 60

    def __init__(self, space="sections", degree=4, ratio=40.0, power_steps=12):
        super().__init__()
        self.space, self.degree, self.ratio, self.power_steps = space, degree, ratio, power_steps
        self.name = {"sections": "two-level-sections", "linear": "p-multigrid"}[space]
        self.prolongation = None  # the model's function of the kind, until the first factorization
        self.P = self.coarse = None

    def coarse_space(self, prolongation):
        self.prolongation, self.P = prolongation, None

    def _factorize(self, A):
        A = sp.csr_matrix(A)
        if self.P is None:
            if self.prolongation is None:
                raise ValueError(f"the {self.name} preconditioner needs a coarse space (coarse_space): "
                                 "the solid model provides one")
            self.P = sp.csr_matrix(self.prolongation(self.space))
        if self.P.shape[0] != A.shape[0]:
            raise ValueError(f"coarse space of {self.P.shape[0]} unknowns for a matrix of {A.shape[0]}")
        self.A = A
        diagonal = A.diagonal()
        if not np.all(diagonal > 0):
            raise np.linalg.LinAlgError(f"{self.name}: the tangent's diagonal is not positive (Jacobi smoothing)")
        self.inverse_diagonal = 1.0 / diagonal
        high = 1.1 * self._largest_eigenvalue()
        self.interval = (high / self.ratio, high)
        if self.coarse is None:  # one solver for every rebuild (PARDISO then reuses its ordering)
            try:
                self.coarse = Pardiso()
            except NotInstalled:
                self.coarse = SuperLU()
        self.coarse.factorize(multigrid.galerkin(A, self.P))

    def _largest_eigenvalue(self):
        """The power iteration's estimate of the largest eigenvalue of ``D^-1 A``."""
        x = np.random.default_rng(0).normal(size=self.A.shape[0])
        estimate = 1.0
        for _ in range(self.power_steps):
            y = self.inverse_diagonal * (self.A @ x)
            estimate = np.linalg.norm(y) / np.linalg.norm(x)
            x = y / np.linalg.norm(y)
        return estimate

    def _solve(self, b):
        A = self.A
        D = self.inverse_diagonal if b.ndim == 1 else self.inverse_diagonal[:, None]  # a block: each column
        x = multigrid.chebyshev(A, D, b, None, self.degree, self.interval)
        x += self.P @ self.coarse.solve(self.P.T @ (b - multigrid.product(A, x)))
        return multigrid.chebyshev(A, D, b, x, self.degree, self.interval)

    def summary(self):
        return {**super().summary(), "coarse_unknowns": None if self.P is None else self.P.shape[1]}


def _infinity_norm(A, rows=100_000):
    """``|A|_inf`` of a CSR matrix, in blocks of ``rows`` rows (``abs(A)`` whole would copy it: 2 GB
    at 10^6 unknowns of the solid)."""
    norm = 0.0
    for start in range(0, A.shape[0], rows):
        stop = min(start + rows, A.shape[0])
        data = np.append(np.abs(A.data[A.indptr[start]:A.indptr[stop]]), 0.0)  # a zero: empty last rows
        norm = max(norm, float(np.add.reduceat(data, A.indptr[start:stop] - A.indptr[start]).max()))
    return norm


class GMRES(LinearSolver):
    """Restarted GMRES preconditioned with the kept factors of an earlier matrix.

    ``factorize(A)`` takes ``A`` as the operator; the preconditioner (a direct
    factorization, by default :func:`choose`'s) is built from the first matrix
    and kept.  A solve that needs more than ``threshold`` iterations (or does
    not converge) refactors the preconditioner from the current matrix, so the
    next solves start from a fresh one: the preconditioner follows the tangent
    at the pace its quality needs, not at every Newton iteration.

    Parameters
    ----------
    rtol : float
        Relative residual ``|b - A x| / |b|`` a solve reaches: an inexact Newton
        method with this forcing term converges as Newton's does, and it stays
        above the floor of a direct solve on these tangents (1e-9 at 78k unknowns,
        condition numbers past 1e9).
    threshold : int
        Iterations past which the preconditioner is refreshed.
    direct : LinearSolver, optional
        The factorization used as preconditioner.
    """

    name = "gmres"
    reuse_tangents = False  # Newton-Krylov: a fresh tangent each iteration, the preconditioner kept
    BACKWARD = 1e-15  #: normwise backward error at which a solve counts as converged whatever rtol says
    # (|A|_inf |x| overestimates; SuperLU reaches 5e-17 in this measure on the solid's tangents)

    def __init__(self, rtol=1e-8, threshold=20, direct=None, restart=40):
        super().__init__()
        self.rtol, self.threshold, self.restart = rtol, threshold, restart
        self.direct = direct
        self.stale = True

    def factorize(self, A):
        """Take ``A`` as the operator; factor it only when the preconditioner is missing or stale."""
        self.matrix = sp.csr_matrix(A)
        self.norm = _infinity_norm(self.matrix)  # for the backward error
        if self.stale:
            super().factorize(self.matrix)  # counted and timed as a factorization
        return self

    def _factorize(self, A):
        self.direct = self.direct or choose(A)
        self.direct.factorize(A)
        self.stale = False

    def refresh(self):
        self.stale = True

    def near_nullspace(self, modes):
        if self.direct is not None:
            self.direct.near_nullspace(modes)

    def coarse_space(self, prolongation):
        if self.direct is not None:
            self.direct.coarse_space(prolongation)

    def _krylov(self, b):
        """GMRES from the preconditioned right-hand side; ``(x, converged, iterations)``."""
        from scipy.sparse.linalg import LinearOperator, gmres

        n = b.size
        count = [0]

        def counted(r):
            count[0] += 1

        x0 = self.direct.solve(b)
        # stop at rtol, or where x is as good as a direct solve can make it: a normwise backward
        # error |b - A x| / (|A| |x| + |b|) of BACKWARD (a right-hand side at the round-off of the
        # residual's evaluation, the last Newton iterations', has no relative digits to gain)
        floor = self.BACKWARD * (self.norm * np.linalg.norm(x0) + np.linalg.norm(b))
        M = LinearOperator((n, n), matvec=self.direct.solve, dtype=float)
        x, info = gmres(self.matrix, b, x0=x0, rtol=self.rtol, atol=floor, restart=self.restart, maxiter=5,
                        M=M, callback=counted, callback_type="pr_norm")
        self.stats.iterations += count[0]
        return x, info == 0 and np.isfinite(x).all(), count[0]

    def _solve(self, b):
        if not np.any(b):
            return np.zeros_like(b)
        x, converged, iterations = self._krylov(b)
        if converged and iterations <= self.threshold:
            return x
        self.stats.refreshes += 1  # the kept preconditioner has gone stale: refactor the current matrix
        self.stale = True
        self.factorize(self.matrix)
        if converged:
            return x
        x, converged, _ = self._krylov(b)
        if not converged:
            raise np.linalg.LinAlgError("GMRES did not converge with a fresh preconditioner")
        return x

    def summary(self):
        return {**super().summary(), "preconditioner": getattr(self.direct, "name", None)}


BACKENDS = {"dense": Dense, "superlu": SuperLU, "superlu-colamd": lambda: SuperLU("COLAMD"),
            "pardiso": Pardiso, "gmres": GMRES,
            "gmres-symmetric": lambda: GMRES(direct=SymmetricPart()),
            "gmres-amg": lambda: GMRES(direct=AMG(), threshold=AMG.THRESHOLD),
            "gmres-sections": lambda: GMRES(direct=TwoLevel("sections"), threshold=TwoLevel.THRESHOLD)}


#: Unknowns from which ``auto`` factors the tangents of time stepping with COLAMD (:func:`make`).
LARGE = 10_000


def choose(A, stepping=False):
    """The ``auto`` back end for a matrix like ``A``: :class:`Dense` for an ndarray, else :class:`SuperLU`
    with the minimum degree ordering of ``A^T + A``; for ``stepping``, from :data:`LARGE` unknowns
    SuperLU with COLAMD.  PARDISO stays an explicit choice (``solver.linear = "pardiso"``).

    The purpose decides.  The modes, equilibria and reduced bases (:func:`factorize`) factor a
    stiffness of condition number up to 5e11 and shift-invert about zero with it: COLAMD's
    unsymmetric pivoting loses the digits that separate a slender solid's two equal bending
    modes (tests/test_modes.py), the minimum degree ordering keeps its pivots on the diagonal.
    Time stepping (:func:`make`, Newton's tangents ``M + cq K + cv C``) iterates to its tolerance
    on whatever factors it has, and COLAMD factors Example 1's refined solid 1.0-2.2 times faster
    than the minimum degree ordering from 23.5k unknowns on (benchmarks/RESULTS.md, the scale
    ladder and the linear back ends at scale).  On this machine's 2 shared cores PARDISO only
    draws level at 162k unknowns: set-up plus two steps of Example 1's refined solid take 0.96
    times COLAMD's time there (the median of 8 pairs run one after the other, 0.83-1.20), but
    0.93-1.41 times at 78k (4 of 5 pairs above 1.2) and 1.1-1.2 times at 23.5k
    (benchmarks/bench_default_solver.py).  Its threads (more cores than these two) and its later
    factorizations in a long run, which reuse the first one's analysis (:meth:`Pardiso._numerical`),
    may give it more on other machines: not measured here.  A tie does not pay for MKL's download on
    every install, nor for a factorization that PARDISO's analysis may refuse for memory (`WillNotFit`).
    """
    if not sp.issparse(A):
        return Dense()
    if not stepping or A.shape[0] < LARGE:
        return SuperLU()
    return SuperLU("COLAMD")


def make(spec, A):
    """The solver of a time integration's tangents (``A``: one of them, or its mass matrix) from a
    scene's ``solver.linear`` value (a name; ``auto``: :func:`choose` for stepping) or a
    :class:`LinearSolver` given as is.

    Raises
    ------
    NotInstalled
        When a back end named explicitly needs a package that is missing.
    ValueError
        For an unknown name.
    """
    if isinstance(spec, LinearSolver):
        return spec
    if spec in (None, "auto"):
        return choose(A, stepping=True)
    if spec not in BACKENDS:
        raise ValueError(f"unknown linear solver {spec!r}; expected auto or one of {', '.join(BACKENDS)}")
    return BACKENDS[spec]()


def factorize(A, solver=None):
    """``solver`` (default :func:`choose`'s for ``A``) with ``A`` factorized, ready to ``solve``."""
    return (solver or choose(A)).factorize(A)
