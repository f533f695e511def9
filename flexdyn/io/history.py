"""Run outputs: the probe history (CSV) and the run facts (JSON); the history plot is :mod:`flexdyn.io.plots`.

Files are written so that an interrupted run leaves valid, readable results:
history rows are appended (one by one, or a block of steps at a time) and
flushed at least every ``flush_s`` as the run goes, and the summary is
replaced atomically (written to a temporary file, then renamed).
"""

import json
import math
import os
import time
from pathlib import Path

import numpy as np

from ..errors import SolverError

__all__ = ["HistoryWriter", "write_json", "history_columns"]


def history_columns(probe_names):
    """Header of ``history.csv``: ``t`` then ``<probe>.u, <probe>.v, <probe>.w`` per probe."""
    return ["t"] + [f"{name}.{c}" for name in probe_names for c in "uvw"]


class HistoryWriter:
    """Appends rows of probe displacements to a CSV file, flushing at least every ``flush_s``.

    ``columns`` replaces the probe header (``t`` first) for other histories (``rigid.csv``).
    """

    def __init__(self, path, probe_names, flush_s=0.5, columns=None):
        self.path = Path(path)
        self._file = open(self.path, "w", encoding="ascii", newline="\n")
        self._file.write(",".join(columns or history_columns(probe_names)) + "\n")
        self._file.flush()
        self._flush_s, self._last = flush_s, time.perf_counter()
        self.last_t = None  # time of the last row written

    def write(self, t, displacements):
        """One row: time (s) and the (n_probes, 3) displacements (m); SolverError for non-finite values."""
        values = np.ravel(displacements)
        if not (math.isfinite(t) and np.all(np.isfinite(values))):
            raise SolverError(f"non-finite values at t = {t} s (the state overflowed); refusing to write them")
        self._file.write(f"{t:.10g}," + ",".join(f"{x:.12g}" for x in values) + "\n")
        self.last_t = t
        self._flush()

    def write_rows(self, t, displacements):
        """Rows at the times ``t`` (m,) of the displacements (m, n_probes, 3), as :meth:`write` would
        write them one by one; SolverError for non-finite values."""
        if not len(t):
            return
        values = np.reshape(displacements, (len(t), -1))
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(values))):
            raise SolverError(f"non-finite values between t = {t[0]} and {t[-1]} s (the state overflowed); "
                              "refusing to write them")
        row = "{:.10g}," + ",".join(["{:.12g}"] * values.shape[1]) + "\n"
        self._file.write("".join(row.format(ti, *x) for ti, x in zip(np.asarray(t).tolist(), values.tolist())))
        self.last_t = float(t[-1])
        self._flush()

    def _flush(self):
        """Flush when ``flush_s`` has passed since the last flush."""
        now = time.perf_counter()
        if now - self._last >= self._flush_s:
            self._file.flush()
            self._last = now

    def close(self):
        self._file.close()


def write_json(path, data):
    """Write ``data`` as JSON atomically (a reader never sees a half-written file)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=2, default=_plain)
        f.write("\n")
    os.replace(tmp, path)


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot write {type(value).__name__} to JSON")
