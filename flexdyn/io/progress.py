"""Progress on stderr: a one-line display for long runs (:class:`Progress`, on a terminal), and a line per
finished item of a sweep (:class:`Counter`)."""

import sys
import time

__all__ = ["Progress", "Counter"]


class Progress:
    """Shows simulated time, percentage and an estimate of the time left.

    Parameters
    ----------
    t_end : float
        Time at which the run ends (s).
    enabled : bool or None
        None: on when stderr is a terminal.
    """

    def __init__(self, t_end, enabled=None, stream=None, every_s=0.2):
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.t_end = t_end
        self.every_s = every_s
        self.start = self._last = time.perf_counter()

    def update(self, t, steps):
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self._last < self.every_s:
            return
        self._last = now
        done = t / self.t_end if self.t_end > 0 else 1.0
        elapsed = now - self.start
        left = elapsed * (1 - done) / done if done > 0 else float("nan")
        bar = "#" * int(30 * done)
        self.stream.write(f"\r[{bar:<30}] t = {t:9.4g} s  {100 * done:5.1f}%  "
                          f"{steps} steps  {elapsed:6.1f} s elapsed, ~{left:6.1f} s left ")
        self.stream.flush()

    def close(self):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


class Counter:
    """A line per finished item (``modes: 2/4 speeds, omega = 26.2 rad/s (...), 31.4 s elapsed``).

    Whole lines, not a line redrawn: they read as well in a log file as on a terminal.

    Parameters
    ----------
    total : int
        Items to come.
    label, items : str
        What the line names the computation and its items.
    enabled : bool or None
        None: on when stderr is a terminal.
    """

    def __init__(self, total, label, items, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.total, self.label, self.items, self.count = total, label, items, 0
        self.start = time.perf_counter()

    def done(self, what):
        """One more item finished: ``what`` says which, and how it went."""
        self.count += 1
        if self.enabled:
            self.stream.write(f"{self.label}: {self.count}/{self.total} {self.items}, {what}, "
                              f"{time.perf_counter() - self.start:.1f} s elapsed\n")
            self.stream.flush()
