"""Linearized dynamics about the steady spinning state: the sweep over speeds and the critical speed.

At a constant spin ``omega`` the body rests in its frame at ``q_s``, the static
equilibrium ``R(t, q_s, 0, 0) = 0`` of Eq. (50) under the centrifugal load
(:func:`steady_state`, Newton with a residual test, warm-started from the previous speed).  The model's own tangents at
``(q_s, 0, 0)`` give the linearization

    M x'' + C x' + K x = 0,   M = dR/da,  C = dR/dv (Coriolis, 2 w),  K = dR/dq,

(the same code that runs time simulations).  The quadratic eigenproblem
``(lambda^2 M + lambda C + K) X = 0`` is solved by :mod:`flexdyn.solvers.eigen`: densely for
the beam path, by shift-invert Arnoldi about ``sigma = 0`` for the solid path.  The model is
never changed: each speed is a frozen frame state ``ConstantSpin(omega).frame(t)`` handed to
the model's ``evaluate_in_frame`` (:class:`FrozenSpin`).

Reported frequencies ("signed frequencies", rad/s, ascending):

* an oscillatory mode ``lambda = mu +- i w`` (``w > 0``) reports ``w``;
* a divergent (buckling) mode, a real pair ``lambda = +-mu``, reports ``-mu``:
  negative marks the instability and its growth rate, so the lowest frequency
  passes continuously through zero at the critical speed.

Each mode also has a growth rate ``Re lambda`` (:func:`flexdyn.solvers.eigen.spectrum`): zero for the
neutral oscillations of a conservative gyroscopic system, ``mu`` for divergence,
and positive with a positive frequency for flutter (two frequencies merging,
``lambda = +-mu +- i w``); ``critical.json`` lists the speeds where flutter occurs, and under
``eigen_fallbacks`` the speeds (of the grid and of the critical-speed search) whose eigen solve needed a
fallback (:mod:`flexdyn.solvers.eigen`: every
solve is capped, and one that does not converge is a SolverError naming the speed).
The files (``modes.csv``, ``critical.json``, the mode shapes as VTK) are written by
:mod:`flexdyn.io.modes_output`, the Campbell diagram by :mod:`flexdyn.io.plots`.

The critical speed is where ``K`` loses definiteness (a zero root ``lambda = 0``
of the quadratic problem): the lowest eigenvalue of the symmetric part of ``K``
against ``M`` (:func:`flexdyn.solvers.eigen.stiffness_indicator`) changes sign.  It is
bracketed by the speed grid and located by ``scipy.optimize.brentq`` with tolerance
``xtol`` (rad/s), not read off the grid.

A system of bodies (``model = "system"``, a scene with ``[[bodies]]`` and ``[[joints]]``) is taken about its
steady state with the ground spinning at ``omega`` and every joint at rest relative to it.  Its rigid-body
coordinates, the joint coordinates (those of no body, :meth:`flexdyn.models.protocol.Model.body_frames`)
whose rows and columns of ``K`` vanish at rest (a free hub's angle, a floating base), are held at their
initial values for the steady state and the indicator (:mod:`flexdyn.analysis.system_states`); the linearization
keeps them, their inertia coupling the bodies (a free hub's collective modes), and each gives a double
root ``lambda = 0``: those ``2 h`` roots nearest zero are left out of the spectrum (:func:`_system_point`).
The eigen solve is then the dense one.

The sweep continues the steady state from one speed to the next.  With ``chunks = k`` it is
cut into ``k`` runs of neighbouring speeds, each continued on its own from a start at rest,
which run side by side (worker processes, or the ``executor`` given, see
:mod:`flexdyn.analysis.executors`).  A chunked sweep gives the same numbers on any executor;
against the unchunked one the steady state of each chunk's first speed comes from another
start, so its frequencies agree to the static solver's tolerance, not to the last bit.
"""

import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..solvers.eigen import DENSE_LIMIT, eigen, shapes_at, spectrum, stiffness_indicator
from ..solvers.equilibrium import static_equilibrium
from ..solvers.linear import factorize
from ..kinematics.motion import ConstantSpin
from ..models.registry import MODELS, build_model
from .simulate import build_motion
from ..io.modes_output import write_outputs, write_shapes
from ..io.paths import output_folder
from ..io.progress import Counter
from ..io.plots import campbell_figure
from ..errors import SceneError, SolverError
from .executors import owned_executor, run_jobs
from .system_states import check_held, held_rigid

__all__ = ["ModesResult", "modes", "steady_state", "linearize", "frozen_modes", "FrozenSpin",
           "default_omegas", "parse_omegas", "DEFAULT_COUNT", "DEFAULT_XTOL"]

DEFAULT_COUNT = 6  #: frequencies per speed
DEFAULT_XTOL = 1e-6  #: rad/s, absolute tolerance on the critical speed
DEFAULT_SPEEDS = 16  #: speeds of the default grid, 0 to 1.5 motion.omega


@dataclass(repr=False)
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
    kinds : (n, count) array of str or None
        What each mode in ``frequencies`` is, by the component holding most of its kinetic energy
        (the model's ``mode_component_names``: the 3D beam's flap, lag, torsion, axial; ``mode_kinds.csv``);
        None for a model that does not name them.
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
    title: str = ""
    kinds: np.ndarray = None

    def __repr__(self):
        c = self.critical
        wc = c.get("critical_omega")
        lines = [f"ModesResult({self.title or self.model}: {self.dofs} dofs, {self.omegas.size} speeds from "
                 f"{self.omegas[0]:g} to {self.omegas[-1]:g} rad/s)",
                 "  critical speed: " + ("none in the range" if wc is None else
                                         f"{wc:.9g} rad/s (bracket {c['bracket'][0]:g} to {c['bracket'][1]:g})"),
                 f"  frequencies at {self.omegas[0]:g} rad/s: "
                 + ", ".join(f"{w:.5g}" for w in self.frequencies[0] if np.isfinite(w)) + " rad/s"]
        flutter = c.get("flutter") or {}
        if flutter.get("first_omega") is not None:
            lines.append(f"  flutter from {flutter['first_omega']:g} rad/s on the grid")
        return "\n".join(lines)

    def plot(self):
        """The Campbell diagram (a matplotlib Figure, :func:`flexdyn.io.plots.campbell_figure`)."""
        return campbell_figure(self, self.title)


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
    lam, X = eigen(*linearize(system, state.q, None, state.t, state.v, state.a), count, vectors=True)
    freqs, growth, index = spectrum(lam, count)
    return freqs, growth, [X[:, i] if i >= 0 else None for i in index]


#: model kinds that evaluate in a given frame state (``evaluate_in_frame``): one model serves a sweep
FRAMED = ("beam", "solid", "reduced", "beam3d")


class FrozenSpin:
    """A model seen at a frozen constant spin, read only: what the steady state and the linearization evaluate.

    ``evaluate(t, ...)`` is the model's ``evaluate_in_frame(motion.frame(t), ...)``; the model itself,
    its motion included, is never changed.

    Parameters
    ----------
    model : BeamModel or SolidModel
        Built with the spin terms assembled (at a non-zero speed).
    motion : flexdyn.kinematics.motion.ConstantSpin
        The frozen spin.
    """

    def __init__(self, model, motion):
        self.model, self.motion, self.ndof = model, motion, model.ndof

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual and tangent of Eq. (50) at ``(t, q, v, a)`` in the frozen spin's frame state."""
        return self.model.evaluate_in_frame(self.motion.frame(t), q, v, a, cq, cv, ca, tangent)


class _Sweep:
    """The model of the scene for a whole sweep, seen at each speed through :class:`FrozenSpin`.

    The model is built once, at a non-zero reference speed so that the Coriolis and
    centrifugal terms are assembled (they scale with the frame's rate at each evaluation).
    ``fresh=True``, or a model kind without ``evaluate_in_frame`` (not in :data:`FRAMED`, or a
    torque-driven hub), builds a new model at every speed instead (the reference for tests).
    """

    def __init__(self, scene, model, reference, fresh=False):
        self.scene, self.model = scene, model
        self.fresh = fresh or model not in FRAMED or scene.hub.torque != "prescribed"
        self.system = None if self.fresh else _system(scene, model, reference or 1.0)

    def at(self, omega):
        """``(evaluator, model)`` at ``omega``: what Newton and the tangents evaluate, and the model
        whose VTK geometry and fields describe the state."""
        if self.fresh:
            system = _system(self.scene, self.model, omega)
            return system, system
        # what build_motion makes of the scene with motion.kind = "constant", motion.omega = omega
        motion = ConstantSpin(float(omega), self.scene.motion.axis).with_base_acceleration(
            self.scene.motion.base_acceleration)
        return FrozenSpin(self.system, motion), self.system

    def analyse(self, omega, q, count, with_spectrum=True, vectors=False):
        """Steady state, stiffness indicator and (with ``with_spectrum``) the spectrum at ``omega``."""
        t0 = time.perf_counter()
        system, model = self.at(omega)
        if self.model == "system":
            return _system_point(system, omega, q, count, with_spectrum, vectors)
        try:
            q, K = static_equilibrium(system, 0.0, q if q is not None and len(q) == system.ndof else None,
                                      tangent=True)
        except SolverError as exc:
            raise SolverError(f"no steady state at omega = {omega:g} rad/s: {exc}") from exc
        t1 = time.perf_counter()
        K, C, M = linearize(system, q, K)
        if not sp.issparse(K) and K.shape[0] > DENSE_LIMIT:  # the dense QZ of all 2n roots grows as n^3: the
            K, C, M = (sp.csr_matrix(A) for A in (K, C, M))  # lowest by shift-invert (576 unknowns: 8x faster)
        lu, notes = None, []
        try:
            if sp.issparse(K):
                lu = factorize(sp.csc_matrix(K))
            kappa = stiffness_indicator(K, M, lu, notes)
        except (np.linalg.LinAlgError, RuntimeError, ValueError, SolverError) as exc:
            raise SolverError(f"stiffness eigenvalue failed at omega = {omega:g} rad/s: {exc}") from exc
        point = _Point(model, q, kappa, notes=notes)
        if with_spectrum:
            names = model.mode_component_names  # ARPACK's eigenvectors come free; the dense QZ's do not
            try:
                lam, X = eigen(K, C, M, count, lu, vectors or (bool(names) and sp.issparse(K)), notes)
            except (np.linalg.LinAlgError, RuntimeError, ValueError, SolverError) as exc:  # ArpackError: RuntimeError
                raise SolverError(f"eigen solve failed at omega = {omega:g} rad/s: {exc}") from exc
            point.frequencies, point.growth, index = spectrum(lam, count)
            if vectors:
                point.shapes = [X[:, i] if i >= 0 else None for i in index]
            if names:  # each mode by the component that holds most of its kinetic energy
                found = index[index >= 0]
                shapes = X[:, found] if X is not None else shapes_at(K, C, M, lam[found])
                kinds = iter(names[int(np.argmax(model.mode_components(x)))] for x in shapes.T)
                point.kinds = [next(kinds) if i >= 0 else "" for i in index]
        point.static_s, point.eigen_s = t1 - t0, time.perf_counter() - t1
        return point


#: Most unknowns of a system with rigid-body coordinates (its eigen solve is dense).
DENSE_SYSTEM = 3000


def _system_point(system, omega, q, count, with_spectrum, vectors):
    """:meth:`_Sweep.analyse` of a system (the module's docstring): the steady state with its rigid-body
    coordinates held, the indicator on the others, the spectrum of the whole linearization less the
    rigid-body coordinates' zero roots."""
    t0 = time.perf_counter()
    n = system.ndof
    q0, _ = system.initial_state()
    start = q if q is not None and len(q) == n else q0
    held, rigid = held_rigid(system, 0.0, start)
    try:
        u = static_equilibrium(held, 0.0, start[held.free])
        check_held(held, 0.0, u, "steady state")
    except SolverError as exc:
        raise SolverError(f"no steady state at omega = {omega:g} rad/s: {exc}") from exc
    q = held.full(0.0, u)
    t1 = time.perf_counter()
    K, C, M = linearize(system, q)
    if rigid and sp.issparse(K):
        if n > DENSE_SYSTEM:
            raise SolverError(f"a system of {n} unknowns with rigid-body coordinates: its eigen solve is dense, "
                              f"for at most {DENSE_SYSTEM} (hold its joints with drives or springs)")
        K, C, M = (x.toarray() for x in (K, C, M))
    free = np.ix_(held.free, held.free)
    notes = []
    try:
        kappa = stiffness_indicator(K[free], M[free], None, notes)
    except (np.linalg.LinAlgError, RuntimeError, ValueError, SolverError) as exc:
        raise SolverError(f"stiffness eigenvalue failed at omega = {omega:g} rad/s: {exc}") from exc
    point = _Point(system, q, kappa, notes=notes)
    if with_spectrum:
        try:
            lam, X = eigen(K, C, M, count + len(rigid), None if rigid else (factorize(sp.csc_matrix(K))
                                                                        if sp.issparse(K) else None), vectors, notes)
        except (np.linalg.LinAlgError, RuntimeError, ValueError, SolverError) as exc:
            raise SolverError(f"eigen solve failed at omega = {omega:g} rad/s: {exc}") from exc
        keep = np.sort(np.argsort(np.abs(lam), kind="stable")[2 * len(rigid):])  # the rigid-body double zeros out
        lam = lam[keep]
        point.frequencies, point.growth, index = spectrum(lam, count)
        if vectors:
            point.shapes = [X[:, keep[i]] if i >= 0 else None for i in index]
    point.static_s, point.eigen_s = t1 - t0, time.perf_counter() - t1
    return point


@dataclass
class _Point:
    """The analysis at one speed: steady state ``q``, indicator ``kappa``, spectrum, mode shapes and
    the modes' kinds (``system``: the model, for its VTK fields); ``notes``: the eigen solves' fallbacks
    (:func:`flexdyn.solvers.eigen.eigen_sparse`)."""

    system: object
    q: np.ndarray
    kappa: float
    frequencies: np.ndarray = None
    growth: np.ndarray = None
    shapes: list = None
    kinds: list = None
    static_s: float = 0.0
    eigen_s: float = 0.0
    notes: list = field(default_factory=list)


def modes(scene, model="beam", omegas=None, count=DEFAULT_COUNT, out=None, xtol=DEFAULT_XTOL, plot=True,
          fresh=False, shapes=False, chunks=1, executor=None, progress=None):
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
        evaluates it in each speed's frame state, :class:`FrozenSpin`).
    shapes : bool
        With ``out``: write the mode shapes as a VTK series ``out/shapes/solution.pvd``, one
        frame per speed (its "time" is the speed in rad/s), see :func:`write_shapes`.
    chunks : int
        Runs of neighbouring speeds, each continued on its own (module docstring); with more than
        one, or an ``executor``, they are jobs.
    executor : concurrent.futures.Executor, optional
        Where the chunks run; default local worker processes (with ``chunks > 1``).
    progress : bool, optional
        On stderr, a line per speed as it finishes (its times, and any eigen fallback), or with chunks a
        counter of finished chunks; default: when stderr is a terminal (the command line: unless --quiet).

    Returns
    -------
    ModesResult
    """
    if model not in MODELS + ("system",):
        raise SceneError(f"unknown model {model!r}; expected one of {', '.join(MODELS)}", source=scene.source,
                         key="--model")
    if out is not None:
        output_folder(out, "out")  # before the sweep, not after it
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
    if not (isinstance(chunks, (int, np.integer)) and chunks >= 1):
        raise SceneError(f"expected a positive integer number of chunks, got {chunks!r}", source=scene.source,
                         key="--chunks")
    start = time.perf_counter()
    freqs, kappa, states = np.full((omegas.size, count), np.nan), np.zeros(omegas.size), []
    growth = np.full((omegas.size, count), np.nan)
    static_s = eigen_s = 0.0
    dofs = 0
    t_setup = time.perf_counter()
    reference = float(np.max(np.abs(omegas)))
    sweep = _Sweep(scene, model, reference, fresh)
    setup_s = time.perf_counter() - t_setup
    series = None
    if shapes and out is not None:
        from ..io.vtk import VTKSeries

        series = VTKSeries(Path(out) / "shapes", *sweep.at(omegas[0])[1].vtk_geometry())
    if chunks == 1 and executor is None:
        points = _continuation(sweep, omegas, count, series is not None,
                               Counter(omegas.size, "modes", "speeds", progress))
    else:
        jobs = [(scene, model, reference, fresh, part, count, series is not None)
                for part in np.array_split(omegas, min(chunks, omegas.size))]
        with owned_executor(executor, len(jobs)) as pool:
            points = [point for part in run_jobs(pool, _chunk_job, jobs, "modes", progress) for point in part]
    fallbacks = []
    kinds = np.full((omegas.size, count), "", dtype=object) if points and points[0].kinds is not None else None
    for i, (w, point) in enumerate(zip(omegas, points)):
        kappa[i], freqs[i], growth[i] = point.kappa, point.frequencies, point.growth
        if kinds is not None:
            kinds[i] = point.kinds
        fallbacks += [{"omega": float(w), "note": note} for note in point.notes]
        static_s, eigen_s, dofs = static_s + point.static_s, eigen_s + point.eigen_s, point.q.size
        states.append(point.q)
        if series is not None:
            write_shapes(series, w, point if point.system is not None else replace(point, system=sweep.at(w)[1]))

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
                point = sweep.analyse(w, start_q, count, with_spectrum=False)
                fallbacks.extend({"omega": float(w), "note": note} for note in point.notes)  # the indicator's
                calls.append((w, point.kappa))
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
    critical["eigen_fallbacks"] = fallbacks  # speeds (grid and search) whose ARPACK solve needed a fallback
    root_s = time.perf_counter() - t_root
    timings = {"setup_s": setup_s, "static_s": static_s, "eigen_s": eigen_s, "critical_s": root_s,
               "total_s": time.perf_counter() - start}
    critical["dofs"] = dofs
    critical["wall_s"] = timings["total_s"]
    result = ModesResult(omegas, freqs, critical, model, dofs, timings, kappa, growth,
                         title=f"{Path(str(scene.source)).name} ({model})", kinds=kinds)
    if out is not None:
        result.out = write_outputs(result, out, title=result.title, plot=plot)
    return result


def _continuation(sweep, omegas, count, vectors, counter=None):
    """The analyses (:class:`_Point`) along ``omegas``, each steady state started from the one before it;
    ``counter`` (a :class:`flexdyn.io.progress.Counter`) told of each speed as it finishes."""
    points, q = [], None
    for i, w in enumerate(omegas):
        if q is not None and omegas[i - 1] != 0.0:  # the centrifugal state grows like omega^2
            q = q * (w / omegas[i - 1]) ** 2
        point = sweep.analyse(w, q, count, vectors=vectors)
        points.append(point)
        if counter is not None:
            counter.done(f"omega = {w:g} rad/s (steady state {point.static_s:.1f} s, eigen {point.eigen_s:.1f} s)"
                         + "".join(f"; {note}" for note in point.notes))
        q = point.q
    return points


def _chunk_job(args):
    """One chunk of a sweep (a job of :func:`modes`): its own model, continued from a start at rest."""
    scene, model, reference, fresh, omegas, count, vectors = args
    return [replace(point, system=None)  # the model stays where it was built
            for point in _continuation(_Sweep(scene, model, reference, fresh), omegas, count, vectors)]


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
