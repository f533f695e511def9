"""Shared test helpers (imported by the test modules; pytest puts tests/ on the path)."""

import numpy as np


def fd_jacobian(model, t, state, which, h):
    """Central differences of ``model.residual`` in ``state[which]`` (0: q, 1: v, 2: a), by column."""
    n = model.ndof
    D = np.empty((n, n))
    for j in range(n):
        plus, minus = [s.copy() for s in state], [s.copy() for s in state]
        plus[which][j] += h
        minus[which][j] -= h
        D[:, j] = (model.residual(t, *plus) - model.residual(t, *minus)) / (2 * h)
    return D


def assert_tangent(model, t, state, h, coupled, rtol=1e-9):
    """The combined tangent of each of q, v, a against :func:`fd_jacobian`.

    The rows and columns of the ``coupled`` coordinates (a slice) must agree to
    ``rtol`` of their largest entry, the whole matrix to ``rtol`` of its largest
    entry, both up to the round-off of the differences, ``10 eps max|R| / h``.
    """
    roundoff = 10 * np.finfo(float).eps * np.abs(model.residual(t, *state)).max() / h
    for which, coefficients in enumerate(np.eye(3)):
        J = model.evaluate(t, *state, *coefficients)[1]
        J = J if isinstance(J, np.ndarray) else J.toarray()
        D = fd_jacobian(model, t, state, which, h)
        for part in ((coupled, slice(None)), (slice(None), coupled)):
            assert np.abs(J[part] - D[part]).max() < rtol * np.abs(J[part]).max() + roundoff
        assert np.abs(J - D).max() < rtol * np.abs(J).max() + roundoff


#: The run facts that the compiled time loop and the Python loop must share.
LOOP_COUNTS = ("status", "steps", "t", "newton_iterations", "factorizations", "step_reductions", "message")


def on_both_loops(scene, model="beam", out=None):
    """The runs of ``scene`` on the compiled loop and on the Python loop (a failed run's partial result)."""
    from flexdyn import run
    from flexdyn.errors import SolverError

    runs = []
    for compiled in (True, False):
        folder = None if out is None else out / ("compiled" if compiled else "python")
        try:
            runs.append(run(scene, model=model, progress=False, compiled=compiled, out=folder))
        except SolverError as exc:
            runs.append(exc.result)
    return runs


def assert_same_runs(compiled, python, tolerance):
    """The compiled loop's run equals the Python loop's: the same counts and output times, the tip
    history and the largest displacement within ``tolerance`` (m)."""
    assert compiled.summary["loop"] == "compiled"
    assert python.summary["loop"].startswith("python")
    assert {k: compiled.summary[k] for k in LOOP_COUNTS} == {k: python.summary[k] for k in LOOP_COUNTS}
    assert np.array_equal(compiled.t, python.t)
    assert np.abs(compiled.probes["tip"] - python.probes["tip"]).max() < tolerance
    assert abs(compiled.summary["max_displacement"] - python.summary["max_displacement"]) <= tolerance
