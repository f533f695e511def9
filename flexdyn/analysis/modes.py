"""Linearized dynamics about the steady spinning state: frequencies, Campbell diagram, critical speed.

At a constant spin ``omega`` the body rests in its frame at ``q_s``, the static
equilibrium ``R(t, q_s, 0, 0) = 0`` of Eq. (50) under the centrifugal load
(:func:`steady_state`, Newton with a residual test, warm-started from the previous speed).  The model's own tangents at
``(q_s, 0, 0)`` give the linearization

    M x'' + C x' + K x = 0,   M = dR/da,  C = dR/dv (Coriolis, 2 w),  K = dR/dq,

(the same code that runs time simulations).  With ``x = X e^{lambda t}`` the
quadratic eigenproblem ``(lambda^2 M + lambda C + K) X = 0`` is solved in
first-order form

    [[0, I], [-K, -C]] z = lambda [[I, 0], [0, M]] z,

densely (``scipy.linalg.eig``) for the beam path and by shift-invert Arnoldi
about ``sigma = 0`` (``scipy.sparse.linalg.eigs``, only ``K`` is factorized) for
the solid path.

Reported frequencies ("signed frequencies", rad/s, ascending):

* an oscillatory mode ``lambda = mu +- i w`` (``w > 0``) reports ``w``;
* a divergent (buckling) mode, a real pair ``lambda = +-mu``, reports ``-mu``:
  negative marks the instability and its growth rate, so the lowest frequency
  passes continuously through zero at the critical speed.

Each mode also has a growth rate ``Re lambda`` (:func:`spectrum`): zero for the
neutral oscillations of a conservative gyroscopic system, ``mu`` for divergence,
and positive with a positive frequency for flutter (two frequencies merging,
``lambda = +-mu +- i w``); ``critical.json`` lists the speeds where flutter occurs.
The mode shapes can be written as a VTK series, one frame per speed.

The critical speed is where ``K`` loses definiteness (a zero root ``lambda = 0``
of the quadratic problem): the lowest eigenvalue of the symmetric part of ``K``
against ``M`` (``K_s X = kappa M X``, densely for the beam, by ``eigsh`` with
``sigma = 0`` for the solid) changes sign.  It is bracketed by the speed grid
and located by ``scipy.optimize.brentq`` with tolerance ``xtol`` (rad/s), not
read off the grid.
"""

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..solvers.equilibrium import static_equilibrium
from ..solvers.linalg import factorize
from ..kinematics.motion import ConstantSpin
from .simulate import MODELS, build_model, build_motion
from ..errors import SceneError, SolverError

__all__ = ["ModesResult", "modes", "steady_state", "linearize", "frozen_modes", "spectrum", "stiffness_indicator",
           "default_omegas", "parse_omegas", "DEFAULT_COUNT", "DEFAULT_XTOL"]

DEFAULT_COUNT = 6  #: frequencies per speed
DEFAULT_XTOL = 1e-6  #: rad/s, absolute tolerance on the critical speed
DEFAULT_SPEEDS = 16  #: speeds of the default grid, 0 to 1.5 motion.omega


@dataclass
class ModesResult:
    """What a modes sweep produced.

    Attributes
    ----------
    omegas : (n,) array
        Spin speeds (rad/s).
    frequencies : (n, count) array
        Signed natural frequencies (rad/s) at each speed, ascending; negative
        values are growth rates of divergent modes; NaN where fewer were found.
    critical : dict
        ``critical_omega`` (rad/s or None), ``model``, ``tolerance``, ``method``,
        ``bracket``, ``indicator`` ... (the contents of ``critical.json``).
    model : str
    dofs : int
    timings : dict
        Seconds spent in the static Newton solves, the eigen solves and overall.
    indicator : (n,) array
        The stiffness indicator ``kappa`` at each speed ((rad/s)^2, see :func:`stiffness_indicator`).
    growth : (n, count) array
        Growth rate ``Re lambda`` (1/s) of each mode in ``frequencies``: 0 for a neutrally stable
        oscillation, ``-frequency`` for a divergent mode, positive with a positive frequency for flutter.
    """

    omegas: np.ndarray
    frequencies: np.ndarray
    critical: dict
    model: str = "beam"
    dofs: int = 0
    timings: dict = field(default_factory=dict)
    indicator: np.ndarray = None
    growth: np.ndarray = None
    out: Path = None


def default_omegas(scene):
    """``DEFAULT_SPEEDS`` speeds from 0 to 1.5 |motion.omega| (rad/s)."""
    top = 1.5 * abs(scene.motion.omega)
    if top == 0.0:
        raise SceneError("motion.omega is 0: give the speeds with --omega A:B:N", source=scene.source,
                         key="--omega")
    return np.linspace(0.0, top, DEFAULT_SPEEDS)


def parse_omegas(text):
    """``"A:B:N"`` -> N evenly spaced speeds from A to B, both included; ValueError when malformed."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise ValueError(f"expected A:B:N (rad/s, rad/s, count), got {text!r}")
    try:
        a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise ValueError(f"expected A:B:N with numbers A, B and an integer N, got {text!r}") from None
    if not (np.isfinite(a) and np.isfinite(b)) or n < 1 or (n == 1 and a != b) or (n > 1 and a >= b):
        raise ValueError(f"expected A:B:N with A < B finite and N >= 2 (or A:A:1), got {text!r}")
    return np.linspace(a, b, n)


def _system(scene, model, omega):
    spun = scene.replace(**{"motion.kind": "constant", "motion.omega": float(omega)})
    return build_model(spun, model, build_motion(spun))


def steady_state(system, q=None, tolerance=1e-10, max_iterations=30):
    """The steady state ``q_s``: ``R(0, q_s, 0, 0) = 0`` (Eq. 50 at rest in the frame).

    :func:`flexdyn.solvers.equilibrium.static_equilibrium`, whose residual test holds near the
    critical speed too.
    """
    return static_equilibrium(system, 0.0, q, tolerance, max_iterations)


def linearize(system, q, K=None, t=0.0, v=None, a=None):
    """``(K, C, M)``: the model's tangents dR/dq, dR/dv, dR/da at ``(t, q, v, a)`` (dense or sparse).

    ``v`` and ``a`` default to zero (a steady state); ``K``: the stiffness when already evaluated
    there (by the steady-state Newton).
    """
    z = np.zeros(system.ndof)
    v, a = (z if v is None else v), (z if a is None else a)
    if K is None:
        K = system.evaluate(t, q, v, a, 1.0, 0.0, 0.0)[1]
    C = system.evaluate(t, q, v, a, 0.0, 1.0, 0.0)[1]
    M = system.evaluate(t, q, v, a, 0.0, 0.0, 1.0)[1]
    return K, C, M


def frozen_modes(system, state, count=DEFAULT_COUNT):
    """The spectrum of the linearization about one state of a run, its coefficients frozen in time.

    ``state`` (a :class:`flexdyn.solvers.integrator.State`, e.g. ``Result.final_state``) need not be an
    equilibrium: ``M dx'' + C dx' + K dx = 0`` with the tangents at ``(t, q, v, a)`` describes small
    perturbations over times short against those on which the state and the motion change.  A positive
    growth rate then says the run's own solution grows, and how fast: the evidence that a divergence
    is physical, not numerical.

    Returns
    -------
    (frequencies, growth, shapes)
        As :func:`spectrum`; ``shapes``: the eigenvector (complex coordinates) of each mode, or None.
    """
    lam, X = _eigen(*linearize(system, state.q, None, state.t, state.v, state.a), count, vectors=True)
    freqs, growth, index = spectrum(lam, count)
    return freqs, growth, [X[:, i] if i >= 0 else None for i in index]


def _eigen(K, C, M, count, lu=None, vectors=False):
    """Roots (and with ``vectors`` the displacement eigenvectors) of the quadratic problem: all of them
    densely for a dense ``K``, the ``2 count + 4`` nearest zero by shift-invert for a sparse one."""
    return _eigen_sparse(K, C, M, count, lu, vectors) if sp.issparse(K) else _eigen_dense(K, C, M, vectors)


def _eigen_dense(K, C, M, vectors=False):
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


def _eigen_sparse(K, C, M, count, lu=None, vectors=False):
    """Roots of det(lambda^2 M + lambda C + K) nearest 0: Arnoldi on (A - 0 B)^-1 B, factorizing K only.

    With ``A = [[0, I], [-K, -C]]`` and ``B = diag(I, M)``, ``A^-1 B (x, y) = (-K^-1 (M y + C x), x)``,
    whose eigenvalues are ``1 / lambda`` (the eigenvectors are the pencil's).  ``lu``: a factorization of
    ``K`` to reuse.  Returns ``(lambda, X)`` as :func:`_eigen_dense`.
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


class _Sweep:
    """One model of the scene for a whole sweep; each speed swaps in ``ConstantSpin(omega)``.

    The model is built once, at a non-zero reference speed so that the Coriolis and
    centrifugal terms are assembled (they scale with the motion's rate at each evaluation);
    ``fresh=True`` builds a new model at every speed instead (the reference for tests).
    """

    def __init__(self, scene, model, reference, fresh=False):
        self.scene, self.model, self.fresh = scene, model, fresh
        self.system = None if fresh else _system(scene, model, reference or 1.0)

    def at(self, omega):
        if self.fresh:
            return _system(self.scene, self.model, omega)
        # what build_motion makes of the scene with motion.kind = "constant", motion.omega = omega
        self.system.motion = ConstantSpin(float(omega)).with_base_acceleration(self.scene.motion.base_acceleration)
        return self.system

    def analyse(self, omega, q, count, eigen=True, vectors=False):
        """Steady state, stiffness indicator and (with ``eigen``) the spectrum at ``omega``."""
        t0 = time.perf_counter()
        system = self.at(omega)
        try:
            q, K = static_equilibrium(system, 0.0, q if q is not None and len(q) == system.ndof else None,
                                      tangent=True)
        except SolverError as exc:
            raise SolverError(f"no steady state at omega = {omega:g} rad/s: {exc}") from exc
        t1 = time.perf_counter()
        K, C, M = linearize(system, q, K)
        lu = None
        try:
            if sp.issparse(K):
                lu = factorize(sp.csc_matrix(K))
            kappa = stiffness_indicator(K, M, lu)
        except (np.linalg.LinAlgError, RuntimeError, ValueError) as exc:
            raise SolverError(f"stiffness eigenvalue failed at omega = {omega:g} rad/s: {exc}") from exc
        point = _Point(system, q, kappa)
        if eigen:
            try:
                lam, X = _eigen(K, C, M, count, lu, vectors)
            except (np.linalg.LinAlgError, RuntimeError, ValueError) as exc:  # ArpackError is a RuntimeError
                raise SolverError(f"eigen solve failed at omega = {omega:g} rad/s: {exc}") from exc
            point.frequencies, point.growth, index = spectrum(lam, count)
            if vectors:
                point.shapes = [X[:, i] if i >= 0 else None for i in index]
        point.static_s, point.eigen_s = t1 - t0, time.perf_counter() - t1
        return point


@dataclass
class _Point:
    """The analysis at one speed: steady state ``q``, indicator ``kappa``, spectrum and mode shapes."""

    system: object
    q: np.ndarray
    kappa: float
    frequencies: np.ndarray = None
    growth: np.ndarray = None
    shapes: list = None
    static_s: float = 0.0
    eigen_s: float = 0.0


def modes(scene, model="beam", omegas=None, count=DEFAULT_COUNT, out=None, xtol=DEFAULT_XTOL, plot=True,
          fresh=False, shapes=False):
    """Frequencies about the steady spinning state against spin speed, and the critical speed.

    Parameters
    ----------
    scene : Scene
        Its motion is replaced by a constant spin at each speed.
    model : {"beam", "solid"}
    omegas : array_like or str, optional
        Speeds (rad/s), or ``"A:B:N"``; default :func:`default_omegas`.
    count : int
        Frequencies kept per speed.
    out : path, optional
        Folder for ``modes.csv``, ``critical.json`` and ``campbell.png``.
    xtol : float
        Absolute tolerance of the critical speed (rad/s, brentq).
    plot : bool
        Write ``campbell.png`` (with ``out``).
    fresh : bool
        Build the model anew at each speed (slower; the default builds it once and
        swaps the constant spin).
    shapes : bool
        With ``out``: write the mode shapes as a VTK series ``out/shapes/solution.pvd``, one
        frame per speed (its "time" is the speed in rad/s), see :func:`write_shapes`.

    Returns
    -------
    ModesResult
    """
    if model not in MODELS:
        raise SceneError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}", source=scene.source,
                         key="--model")
    if scene.hub.torque != "prescribed":
        raise SceneError("modes linearize about a prescribed steady spin; a torque-driven hub has no "
                         "such state here (set hub.torque = 'prescribed')", source=scene.source, key="hub.torque")
    if omegas is None:
        omegas = default_omegas(scene)
    elif isinstance(omegas, str):
        try:
            omegas = parse_omegas(omegas)
        except ValueError as exc:
            raise SceneError(str(exc), source=scene.source, key="--omega") from None
    omegas = np.atleast_1d(np.asarray(omegas, float))
    start = time.perf_counter()
    freqs, kappa, states = np.full((omegas.size, count), np.nan), np.zeros(omegas.size), []
    growth = np.full((omegas.size, count), np.nan)
    static_s = eigen_s = 0.0
    q, dofs = None, 0
    t_setup = time.perf_counter()
    sweep = _Sweep(scene, model, float(np.max(np.abs(omegas))), fresh)
    setup_s = time.perf_counter() - t_setup
    series = None
    if shapes and out is not None:
        from ..io.vtk import VTKSeries

        series = VTKSeries(Path(out) / "shapes", *sweep.at(omegas[0]).vtk_geometry())
    for i, w in enumerate(omegas):
        if q is not None and omegas[i - 1] != 0.0:  # the centrifugal state grows like omega^2
            q = q * (w / omegas[i - 1]) ** 2
        point = sweep.analyse(w, q, count, vectors=series is not None)
        q, kappa[i], freqs[i], growth[i] = point.q, point.kappa, point.frequencies, point.growth
        static_s, eigen_s, dofs = static_s + point.static_s, eigen_s + point.eigen_s, point.system.ndof
        states.append(q)
        if series is not None:
            write_shapes(series, w, point)

    critical = {"critical_omega": None, "model": model, "tolerance": xtol, "unit": "rad/s",
                "method": "brentq on the lowest eigenvalue of (K + K^T)/2 against M at the steady state, "
                          "bracketed by the speed grid",
                "indicator": "lowest eigenvalue kappa of K_s X = kappa M X ((rad/s)^2), negative when unstable",
                "frequencies": "modes.csv: Im(lambda) of oscillatory modes; a divergent mode (real lambda = +-mu) "
                               "as -mu, its growth rate (rad/s); g1.. the growth rates Re(lambda) (1/s), "
                               "positive with a positive frequency for flutter",
                "bracket": None, "evaluations": 0, "all_critical": [],
                "range": [float(omegas.min()), float(omegas.max())], "speeds": int(omegas.size)}
    t_root = time.perf_counter()
    roots = []
    for i in range(omegas.size - 1):
        a, b = kappa[i], kappa[i + 1]
        if a == 0.0:
            roots.append((omegas[i], omegas[i], omegas[i], 0))
            continue
        if np.sign(a) * np.sign(b) < 0:
            from scipy.optimize import brentq

            calls = []
            start_q = states[i]

            def f(w):
                calls.append((w, sweep.analyse(w, start_q, count, eigen=False).kappa))
                return calls[-1][1]

            root = brentq(f, omegas[i], omegas[i + 1], xtol=xtol, rtol=4 * np.finfo(float).eps)
            # a continuous indicator is ~0 next to the root; a jump (e.g. the sparse indicator
            # switching to another eigenvalue) keeps |kappa| large on both sides: not a root
            near = min(abs(k) for w, k in calls if abs(w - root) <= 4 * xtol) if calls else 0.0
            if near <= 1e-3 * max(abs(a), abs(b)):
                roots.append((root, omegas[i], omegas[i + 1], len(calls)))
            else:
                critical.setdefault("rejected", []).append(
                    {"omega": float(root), "bracket": [float(omegas[i]), float(omegas[i + 1])],
                     "reason": f"the indicator jumps (|kappa| >= {near:.3g} next to it): not a zero crossing"})
    if kappa[-1] == 0.0 and omegas.size:
        roots.append((omegas[-1], omegas[-1], omegas[-1], 0))
    if roots:
        first = min(roots, key=lambda r: abs(r[0]))
        critical.update(critical_omega=float(first[0]), bracket=[float(first[1]), float(first[2])],
                        evaluations=int(first[3]), all_critical=[float(r[0]) for r in roots])
    critical["flutter"] = _flutter(omegas, freqs, growth)
    root_s = time.perf_counter() - t_root
    timings = {"setup_s": setup_s, "static_s": static_s, "eigen_s": eigen_s, "critical_s": root_s,
               "total_s": time.perf_counter() - start}
    critical["dofs"] = dofs
    critical["wall_s"] = timings["total_s"]
    result = ModesResult(omegas, freqs, critical, model, dofs, timings, kappa, growth)
    if out is not None:
        result.out = write_outputs(result, out, title=f"{Path(str(scene.source)).name} ({model})", plot=plot)
    return result


def _flutter(omegas, freqs, growth):
    """Where on the speed grid an oscillatory mode grows (``critical.json["flutter"]``)."""
    flutter = (freqs > 0) & (growth > 0)
    rows = np.flatnonzero(flutter.any(axis=1))
    if rows.size == 0:
        return {"first_omega": None, "speeds": [], "max_growth": 0.0,
                "note": "no oscillatory mode grows at any speed of the grid"}
    return {"first_omega": float(omegas[rows[0]]), "speeds": [float(w) for w in omegas[rows]],
            "max_growth": float(growth[flutter].max()),
            "note": "speeds of the grid where an oscillatory mode grows (Re lambda > 0); not root-located"}


def write_shapes(series, omega, point):
    """One VTK frame (its time = ``omega``) of the steady state and the mode shapes at one speed.

    Point data: ``steady`` (the steady displacement, m), ``mode{k}`` and ``mode{k}_imag`` (the real and
    imaginary displacement of mode k, phase-rotated to make the real part largest and scaled so that
    the largest displacement magnitude is 1; a gyroscopic mode is a travelling shape, real part at
    phase 0, imaginary part a quarter period later).  Mode k is column ``w{k}``/``g{k}`` of ``modes.csv``.
    """
    system = point.system
    data = {"steady": system.vtk_fields(point.q, point.q)[0]["displacement"]}
    for k, X in enumerate(point.shapes or [], start=1):
        if X is None:
            continue
        X = X * np.exp(-0.5j * np.angle(np.sum(X * X)))  # the phase that maximizes |Re X|
        fields = system.vtk_fields(X.real, X.imag)[0]
        re, im = fields["displacement"], fields["velocity"]  # the displacement maps of Re X and Im X
        size = np.sqrt((re**2 + im**2).sum(axis=1)).max()
        data[f"mode{k}"], data[f"mode{k}_imag"] = re / size, im / size
    series.write(float(omega), data)


def write_outputs(result, out, title="", plot=True):
    """``modes.csv``, ``critical.json`` and (with ``plot``) ``campbell.png`` in folder ``out``."""
    from ..io.history import write_json

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    count = result.frequencies.shape[1]
    header = ",".join(["omega", *(f"w{k + 1}" for k in range(count)), *(f"g{k + 1}" for k in range(count))])
    table = np.column_stack([result.omegas, result.frequencies, result.growth])
    np.savetxt(out / "modes.csv", table, delimiter=",", header=header, comments="", fmt="%.12g")
    write_json(out / "critical.json", result.critical)
    if plot:
        plot_campbell(out / "campbell.png", result, title)
    return out


def plot_campbell(path, result, title=""):
    """PNG of the signed frequencies against spin speed, the critical speed marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k in range(result.frequencies.shape[1]):
        ax.plot(result.omegas, result.frequencies[:, k], "o-", ms=3, label=f"w{k + 1}")
    ax.axhline(0.0, color="k", lw=0.6)
    flutter = (result.frequencies > 0) & (result.growth > 0)
    if flutter.any():
        rows, cols = np.nonzero(flutter)
        ax.plot(result.omegas[rows], result.frequencies[rows, cols], "kx", ms=7, label="flutter (Re lambda > 0)")
    wc = result.critical.get("critical_omega")
    if wc is not None:
        ax.axvline(wc, color="r", ls="--", label=f"critical {wc:.6g} rad/s")
        ax.plot([wc], [0.0], "r*", ms=12)
    ax.set_xlabel("spin speed omega (rad/s)")
    ax.set_ylabel("frequency (rad/s); < 0: divergence rate")
    ax.set_title(title or "Campbell diagram")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
