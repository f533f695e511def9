"""The one recorder both time loops use (flexdyn.analysis.record): the order it stops in, the rows it
keeps and what each output receives, on a one-coordinate model whose every number is known by hand."""

import numpy as np

from flexdyn.analysis.record import Recorder
from flexdyn.io.progress import Progress
from flexdyn.models.protocol import DisplacementCoordinates


class Line(DisplacementCoordinates):
    """One coordinate ``x``: the probe is ``(x, 0, 0)``, the displacement ``|x|``; ``x < -1`` is inadmissible."""

    ndof, probe_names, terms, size = 1, ["p"], (), 1.0

    def probe(self, q):
        return np.array([[q[0], 0.0, 0.0]])

    def max_displacement(self, q):
        return abs(float(q[0]))

    def check_state(self, t, q):
        return f"x = {q[0]:g} at t = {t:g}" if q[0] < -1 else None


class Spy:
    """An output that keeps what it was handed: every third step (the run's cadence) and step 4."""

    def __init__(self):
        self.t, self.probes = [], []

    def due(self, numbers, t, kept):
        return kept | (numbers == 4)

    def write(self, rows):
        self.t += rows.t.tolist()
        self.probes += rows.probes[:, 0, 0].tolist()

    def close(self):
        pass


def recorder(spy, monitor=None):
    summary = {"max_displacement": 0.0}
    return Recorder(Line(), summary, [spy], every=3, bound=5.0, progress=Progress(1.0, enabled=False),
                    monitor=monitor), summary


def steps(first, x):
    """The arguments of Recorder.take for steps ``first, first + 1, ...`` at t = step / 10 with coordinates ``x``."""
    t = (first + np.arange(len(x))) / 10
    Q = np.array(x, dtype=float)[:, None]
    return first, t, Q, np.zeros_like(Q), lambda i: (t[i], Q[i, 0])


def test_the_recorder_keeps_the_cadence_and_the_step_past_the_bound():
    """Steps 1-7 at x = 1, 2, 3, 4, 6, 7, 8 with the bound 5: the run stops after step 5 (the first past
    it, kept); the memory holds steps 0, 3 and 5, the output steps 0, 3, 4 and 5; the monitor saw
    steps 1 to 5; max_displacement is step 5's 6."""
    spy, seen = Spy(), []
    rec, summary = recorder(spy, monitor=lambda system, state: seen.append(state))
    rec.begin(np.zeros(1), np.zeros(1))
    end, stop = rec.take(*steps(1, [1, 2, 3, 4, 6, 7, 8]))
    assert (end, stop, rec.largest) == (5, "diverged", 6.0)
    assert rec.t.tolist() == [0.0, 0.3, 0.5] and rec.probes()["p"][:, 0].tolist() == [0.0, 3.0, 6.0]
    assert spy.t == [0.0, 0.3, 0.4, 0.5] and spy.probes == [0.0, 3.0, 4.0, 6.0]
    assert [x for _, x in seen[1:]] == [1, 2, 3, 4, 6] and summary["max_displacement"] == 6.0


def test_an_inadmissible_step_stops_the_run_before_the_bound_and_is_left_out():
    """Steps 1-4 at x = 1, 2, -3, 9: step 3 is inadmissible (checked before the bound that step 4
    passes): the run keeps steps 1 and 2 only, records nothing of step 3 and says why."""
    spy = Spy()
    rec, summary = recorder(spy)
    rec.begin(np.zeros(1), np.zeros(1))
    end, stop = rec.take(*steps(1, [1, 2, -3, 9]))
    assert (end, stop) == (2, (2, "x = -3 at t = 0.3")) and rec.largest is None
    assert spy.t == [0.0] and summary["max_displacement"] == 2.0


def test_one_block_or_one_step_at_a_time_records_the_same():
    """The compiled loop hands blocks, the Python loop single steps: the same rows either way."""
    x = [0.5, -0.2, 1.5, 2.5, 0.1, 3.0, 4.0]
    whole, single = Spy(), Spy()
    a, _ = recorder(whole)
    a.begin(np.zeros(1), np.zeros(1))
    a.take(*steps(1, x))
    b, _ = recorder(single)
    b.begin(np.zeros(1), np.zeros(1))
    for k, xk in enumerate(x, start=1):
        b.take(*steps(k, [xk]))
    assert whole.t == single.t and whole.probes == single.probes
    assert a.t.tolist() == b.t.tolist()
