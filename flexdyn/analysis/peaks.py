"""Which components of a probe's history move, and their peaks: the run's headline and compare's peak times.

A component whose peak is at most :data:`ROUNDOFF` times the largest peak of its probe is round-off, not
a response (the planar beam's ``w`` is exactly 0; a solid's symmetric motion leaves ~1e-13 m in it): it
has no meaningful peak time, and the headline leaves it out.
"""

import numpy as np

__all__ = ["ROUNDOFF", "resolved", "peaks_line"]

#: A peak at most this fraction of the largest peak of its probe is round-off, not a response.  Below
#: it a component is within the Newton tolerance (``integrator.tolerance`` 1e-10 m on the correction,
#: against the shipped scenes' peaks of 1e-2 to 1 m: 1e-10 to 1e-8 relative) and within the round-off
#: of solves whose condition numbers reach 1e8 (2.2e-16 * 1e8 ~ 2e-8).  The round-off seen is far below
#: it (~1e-13 m against 0.017 m, 6e-12), a coupling a user would call a response far above it.
ROUNDOFF = 1e-8


def resolved(peak, scale):
    """Whether a peak magnitude ``peak`` is a response, not round-off, next to ``scale`` (the largest
    peak of its probe, :data:`ROUNDOFF`)."""
    return peak > ROUNDOFF * scale


def peaks_line(t, d):
    """One probe's summary: the peak of each component that moves, largest first, then the final values.

    Parameters
    ----------
    t : (n,) array
        Output times (s).
    d : (n, 3 or more) array
        The probe's ``u, v, w`` (m) in its first three columns.
    """
    peaks = np.abs(d[:, :3]).max(axis=0)
    moving = [c for c in np.argsort(-peaks, kind="stable") if resolved(peaks[c], peaks.max())]
    if not moving:
        return "at rest (every component 0)"
    shown = "; ".join(f"peak |{'uvw'[c]}| {peaks[c]:.6g} m at t = {t[np.abs(d[:, c]).argmax()]:.6g} s"
                      for c in moving)
    final = ", ".join(f"{'uvw'[c]} = {d[-1, c]:.6g} m" for c in sorted(moving))
    return f"{shown}; final {final}"
