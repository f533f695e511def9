"""The one recorder of a time run: both time loops hand it their steps, it checks them and writes the outputs.

:func:`flexdyn.analysis.simulate.run` steps on the compiled loop (blocks of steps,
:mod:`flexdyn.solvers.blocks`) or on the Python loop (one step at a time); either way it hands
the steps to :meth:`Recorder.take` as arrays (one row a step), which

- checks them in the order the run stops on: the first inadmissible state
  (:meth:`~flexdyn.models.protocol.Model.first_inadmissible`, the step left out), then the first
  displacement past the divergence bound (that step kept);
- calls the run's ``monitor`` on each kept step;
- follows the summary facts (``max_displacement`` over every step; ``max_von_mises`` and
  ``max_von_mises_at`` over the recorded rows);
- keeps the rows at the output cadence (every ``output.every``-th step, and the step past the
  bound) in memory (:attr:`Recorder.t`, :meth:`Recorder.probes`) and hands them to each output;
- moves the progress line.

Outputs
-------
An output is an object with ``due(numbers, t, kept)`` (a boolean mask: which of the steps
numbered ``numbers``, ending at the times ``t``, it writes; ``kept`` is the run's output
cadence), ``write(rows)`` (a :class:`Rows`: times, coordinates, velocities and the probes
computed once on demand) and ``close()``.  :meth:`Recorder.begin` hands over the initial state
as step 0, kept (the shipped outputs all write it).  Each file is valid at every moment, so that
an interrupted or killed run leaves readable partial outputs: the CSV rows are appended
(:class:`flexdyn.io.history.HistoryWriter`), the VTK index is rewritten after each frame, and
the run rewrites ``summary.json`` when it ends, however it ends.

The outputs of a run are :func:`open_outputs`'s list: ``history.csv`` (:class:`HistoryFile`),
``rigid.csv`` when the model has rigid coordinates, the model's further
:attr:`~flexdyn.models.protocol.Model.tables` (a system's ``joints.csv`` and ``system.csv``; each
a :class:`TableFile`) and the VTK series (:class:`VTKFrames`).  A model's new table is one more
entry of its ``tables`` and ``table_row``.  Another output: write a class with the three members
and append it in :func:`open_outputs` under the condition that says when the run writes it.
Nothing else changes: both loops reach it through :meth:`Recorder.take`.
"""

import math
from functools import cached_property, partial
from types import SimpleNamespace

import numpy as np

from ..io.history import HistoryWriter, history_columns

__all__ = ["Recorder", "Rows", "VTKCadence", "HistoryFile", "TableFile", "VTKFrames", "open_outputs"]


class Rows:
    """Recorded steps: times ``t`` (m,), coordinates ``Q`` and velocities ``V`` (m, ndof), and the
    probes' body-frame displacements (m, n_probes, 3), m, computed once when first asked for."""

    def __init__(self, system, t, Q, V):
        self.system, self.t, self.Q, self.V = system, t, Q, V

    @cached_property
    def probes(self):
        return self.system.probe_history(self.Q)


class VTKCadence:
    """When a VTK series takes a frame: ``count`` frames evenly spaced in time over ``(0, end]``.

    A step takes a frame when it reaches the next of the times ``k end / count`` (to ``1e-9``
    of the step ``step``), so that a fixed step gives exactly ``count`` frames (every step when
    there are fewer), the last at ``end``; an adaptive step the first step past each time.
    """

    def __init__(self, end, count, step):
        self.end, self.count, self.slack = end, count, 1e-9 * step
        self.next = 1  # the next frame, counted from 1

    def due(self, t):
        """Whether the step that ended at ``t`` takes a frame."""
        if t < self.end * self.next / self.count - self.slack:
            return False
        self.next = math.floor((t + self.slack) / self.end * self.count) + 1
        return True


class HistoryFile:
    """``history.csv``: per recorded step, the probes' displacements and (when the frame is the prescribed
    motion) their inertial positions (:class:`flexdyn.analysis.frame_output.InertialView`)."""

    def __init__(self, path, system, view):
        self.view = view
        self.writer = HistoryWriter(path, system.probe_names,
                                    columns=history_columns(system.probe_names) + view.columns)

    @property
    def last_t(self):
        """The time of the last row written (s), None before the first."""
        return self.writer.last_t

    def due(self, numbers, t, kept):
        return kept

    def write(self, rows):
        self.writer.write_rows(rows.t, self.view.rows(rows.t, rows.probes, rows.Q))

    def close(self):
        self.writer.close()


class TableFile:
    """A CSV of one row per recorded step: ``t`` then ``columns``, a block's rows ``rows(t, Q, V)``:
    ``rigid.csv`` (:meth:`~flexdyn.models.protocol.Model.rigid_history` row by row: hub angle, speed,
    torque ...), and the model's :attr:`~flexdyn.models.protocol.Model.tables` (a system's ``joints.csv`` and
    ``system.csv``, :meth:`~flexdyn.models.protocol.Model.table_history`)."""

    def __init__(self, path, columns, rows):
        self.rows = rows
        self.writer = HistoryWriter(path, (), columns=["t", *columns])

    def due(self, numbers, t, kept):
        return kept

    def write(self, rows):
        self.writer.write_rows(rows.t, self.rows(rows.t, rows.Q, rows.V))

    def close(self):
        self.writer.close()


class VTKFrames:
    """The VTK series (``solution.pvd``, ``vtk/*.vtu``): every ``every``-th step, or when ``every`` is 0
    the frames of ``cadence`` (a :class:`VTKCadence`), each in the components of ``output.vtk_frame``."""

    def __init__(self, out, system, view, every, cadence):
        from ..io.vtk import VTKSeries

        self.system, self.view, self.every, self.cadence = system, view, every, cadence
        self.points, cells = system.vtk_geometry()
        self.series = VTKSeries(out, self.points, cells)

    def due(self, numbers, t, kept):
        if self.cadence is None:
            return numbers % self.every == 0
        return np.array([n == 0 or self.cadence.due(float(ti)) for n, ti in zip(numbers.tolist(), t.tolist())],
                        dtype=bool)

    def write(self, rows):
        for t, q, v in zip(rows.t.tolist(), rows.Q, rows.V):
            self.series.write(t, *self.view.vtk_fields(t, self.points, self.system.vtk_fields(q, v)))

    def close(self):
        pass


def _row_by_row(row, T, Q, V):
    """``row(t, q, v)`` of each recorded step."""
    return [row(t, q, v) for t, q, v in zip(T.tolist(), Q, V)]


def open_outputs(out, scene, system, view, vtk):
    """The output files of a run into the folder ``out`` (made here); ``vtk`` as for
    :func:`flexdyn.analysis.simulate.run` (True, False or None: as the scene says)."""
    out.mkdir(parents=True, exist_ok=True)
    outputs = [HistoryFile(out / "history.csv", system, view)]
    if system.rigid_columns:  # a model with rigid coordinates
        outputs.append(TableFile(out / "rigid.csv", system.rigid_columns, partial(_row_by_row, system.rigid_history)))
    for name, columns in system.tables:  # a system's joints.csv and system.csv
        outputs.append(TableFile(out / name, columns, partial(system.table_history, name)))
    every = 0 if vtk is False else scene.output.vtk_every
    if every or vtk:
        cadence = None if every else VTKCadence(scene.time.end, scene.output.vtk_frames, scene.time.step)
        outputs.append(view.vtk_frames(out, system, every, cadence))  # a system's: one part per body
    return outputs


class Recorder:
    """What a run records of its steps (see the module's docstring).

    Parameters
    ----------
    system : model
        The run's model (:class:`flexdyn.models.protocol.Model`).
    summary : dict
        The run's ``summary.json``: :meth:`take` raises its ``max_displacement`` and, when present,
        its ``max_von_mises`` and ``max_von_mises_at``.
    outputs : list
        The output files (:func:`open_outputs`; empty for a run without ``out``).
    every : int
        ``output.every``: the output cadence in steps.
    bound : float
        The divergence bound (m): the run stops after the first step whose largest displacement passes it.
    progress : Progress
        The progress line (:class:`flexdyn.io.progress.Progress`).
    monitor : callable or None
        ``monitor(system, state)`` on the initial state and each kept step.
    """

    def __init__(self, system, summary, outputs, every, bound, progress, monitor=None):
        self.system, self.summary, self.outputs = system, summary, outputs
        self.every, self.bound, self.progress, self.monitor = every, bound, progress, monitor
        self._t, self._probes = [], []  # the recorded rows' times and probes, a block at a time
        self.largest = None  # the largest displacement of the step that passed the bound

    def begin(self, q0, v0, t0=0.0):
        """Record the initial state (step 0): a row of every output."""
        self._record(np.array([t0]), q0[None], v0[None], np.zeros(1, dtype=int), np.ones(1, dtype=bool))
        if self.monitor:
            self.monitor(self.system, SimpleNamespace(t=t0, q=q0, v=v0))

    def take(self, first, t, Q, V, state):
        """Check and record the steps numbered ``first, first + 1, ...``, ending at the times ``t`` (m,) with
        coordinates ``Q`` and velocities ``V`` (m, ndof); ``state(i)`` is the i-th step's
        :class:`flexdyn.solvers.newton.State` (for the monitor and the run's last state).

        Returns
        -------
        end : int
            How many of the steps the run keeps (the first ``end``).
        stop : None, "diverged" or (int, str)
            None when the run goes on; ``"diverged"`` when step ``end - 1`` passed the bound
            (:attr:`largest` holds its displacement); ``(i, message)`` when step ``i`` (= ``end``) is
            inadmissible (:meth:`~flexdyn.models.protocol.Model.check_state`): the run fails there.
        """
        largest = self.system.max_displacement_history(Q)
        over = np.flatnonzero(largest > self.bound)
        end = int(over[0]) + 1 if over.size else largest.size
        stop = self.system.first_inadmissible(t[:end], Q[:end])
        if stop:  # the check before the bound, the inadmissible step left out
            end, over = stop[0], over[:0]
        elif over.size:
            stop, self.largest = "diverged", float(largest[end - 1])
        if end == 0:
            return end, stop
        numbers = first + np.arange(end)
        if self.monitor:
            for i in range(end):
                self.monitor(self.system, state(i))
        self.summary["max_displacement"] = max(self.summary["max_displacement"], float(largest[:end].max()))
        kept = numbers % self.every == 0
        kept[-1] |= bool(over.size)
        self._record(t[:end], Q[:end], V[:end], numbers, kept)
        self.progress.update(float(t[end - 1]), int(numbers[-1]))
        return end, stop

    def _record(self, t, Q, V, numbers, kept):
        """Keep the rows ``kept`` in memory, follow the peak stress on them, and write each output's rows."""
        rows = Rows(self.system, t[kept], Q[kept], V[kept])
        if rows.t.size:
            self.system.observe(rows.t, rows.Q, rows.V)
            self._t.append(rows.t)
            self._probes.append(rows.probes)
            self._peak_stress(rows)
        for output in self.outputs:
            due = output.due(numbers, t, kept)
            if due is kept:
                output.write(rows)
            elif due.any():
                output.write(Rows(self.system, t[due], Q[due], V[due]))

    def _peak_stress(self, rows):
        """Raise ``max_von_mises`` (Pa) and ``max_von_mises_at`` (t, and the undeformed position in the body
        frame) to the largest stress of the rows, if larger (models with a ``stress_measure``)."""
        if "max_von_mises" not in self.summary:
            return
        found = self.system.largest_peak_stress(rows.Q, self.summary["max_von_mises"])
        if found is not None:
            k, value, position = found
            self.summary["max_von_mises"] = value
            self.summary["max_von_mises_at"] = {"t": float(rows.t[k]), "position": [float(x) for x in position]}

    @property
    def t(self):
        """The recorded times (s), (n,)."""
        return np.concatenate(self._t)

    @property
    def last_t(self):
        """The time of the last recorded row (s): what ``history.csv`` holds when the run writes one."""
        history = [o for o in self.outputs if isinstance(o, HistoryFile)]
        return history[0].last_t if history else float(self._t[-1][-1])

    def probes(self):
        """Probe name -> (n, 3) recorded body-frame displacements (m)."""
        P = np.concatenate(self._probes)
        return {name: P[:, i] for i, name in enumerate(self.system.probe_names)}

    def close(self):
        """Close the progress line and the output files."""
        self.progress.close()
        for output in self.outputs:
            output.close()

