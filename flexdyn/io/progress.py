"""A one-line progress display for long runs (stderr, only on a terminal)."""

import sys
import time

__all__ = ["Progress"]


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
