"""Every plot flexdyn draws: the probe history, the comparison, the study, the Campbell diagram.

The only module that touches matplotlib.  Figures are made with the object-oriented API
(:class:`matplotlib.figure.Figure`, saved by ``fig.savefig``, which renders through Agg for a
PNG): no pyplot and no backend switch, so a notebook user's backend is never changed.  Each
``*_figure`` function returns the Figure (what the result objects' ``plot()`` hands to a
notebook); each ``plot_*`` function writes it as a PNG.
"""

import numpy as np

__all__ = ["ROUNDOFF", "roundoff_components", "history_figure", "plot_history", "compare_figure", "plot_compare",
           "study_figure", "plot_study", "campbell_figure", "plot_campbell", "stress_figure"]


def _figure(width, height):
    """A Figure laid out tightly when drawn, with no pyplot and no backend behind it."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="tight")


def _save(fig, path, dpi):
    fig.savefig(path, dpi=dpi)
    return path


ROUNDOFF = 1e-9  #: a component whose peak stays below this fraction of the largest displacement is round-off


def roundoff_components(probes, ratio=ROUNDOFF):
    """``{component: peak}`` (0 u, 1 v, 2 w; peak in m) of the components that never rise above round-off.

    A component is round-off when it moves at all but its peak over every probe stays below ``ratio``
    times the largest displacement component of the run (a solid's out-of-plane ``w`` of 1e-11 m
    beside a 1 m in-plane motion).
    """
    peaks = np.array([max((float(np.abs(d[:, c]).max(initial=0.0)) for d in probes.values()), default=0.0)
                      for c in range(3)])
    largest = peaks.max(initial=0.0)
    return {c: float(peaks[c]) for c in range(3) if 0.0 < peaks[c] < ratio * largest}


def history_figure(t, probes, title=""):
    """Each probe's u and v (and w where it moves) against time (s).

    A component at round-off level (:func:`roundoff_components`) is drawn as zero, its panel noting
    its peak, so that noise is not read as a signal.
    """
    components = [c for c in range(3) if any(np.any(d[:, c] != 0) for d in probes.values())] or [0, 1]
    noise = roundoff_components(probes)
    fig = _figure(7, 2.4 * len(components) + 0.6)
    axes = np.atleast_1d(fig.subplots(len(components), 1, sharex=True))
    for ax, c in zip(axes, components):
        for name, d in probes.items():
            ax.plot(t, np.zeros_like(t) if c in noise else d[:, c], label=name)
        if c in noise:
            ax.text(0.5, 0.75, f"round-off, drawn as 0: |{'uvw'[c]}| <= {noise[c]:.2g} m, below "
                    f"{ROUNDOFF:g} of the largest displacement", transform=ax.transAxes, ha="center",
                    va="center", fontsize="small", color="0.3", bbox={"fc": "white", "ec": "0.6"})
        ax.set_ylabel(f"{'uvw'[c]} (m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t (s)")
    if title:
        axes[0].set_title(title, fontsize="medium")
    return fig


def plot_history(path, t, probes, title=""):
    """``history.png``: :func:`history_figure` as a PNG."""
    return _save(history_figure(t, probes, title), path, 110)


def compare_figure(result):
    """Both paths' u and v of each probe (top) and their difference (bottom) against time."""
    first, second = result.models
    names = list(result.histories[first])
    fig = _figure(6.5 * len(names), 5.5)
    axes = fig.subplots(2, 2 * len(names), squeeze=False)
    for i, name in enumerate(names):
        for j, letter in enumerate("uv"):
            col = 2 * i + j
            b, s = result.histories[first][name][:, j], result.histories[second][name][:, j]
            axes[0, col].plot(result.t, b, label=first)
            axes[0, col].plot(result.t, s, "--", label=second)
            axes[0, col].set_title(f"{name}.{letter}", fontsize="medium")
            axes[1, col].plot(result.t, s - b, color="k")
            axes[1, col].set_xlabel("t (s)")
            axes[0, col].legend(fontsize="small")
            for ax in axes[:, col]:
                ax.grid(True, alpha=0.3)
        axes[0, 2 * i].set_ylabel("displacement (m)")
        axes[1, 2 * i].set_ylabel(f"{second} - {first} (m)")
    return fig


def plot_compare(path, result):
    """``compare.png``: :func:`compare_figure` as a PNG."""
    return _save(compare_figure(result), path, 110)


def study_figure(result, title=""):
    """Error against wall time (log-log) for each series of a study, each level labelled."""
    fig = _figure(6, 4.2)
    ax = fig.subplots()
    for series in result.orders:
        rows = [r for r in result.rows if r["series"] == series and r["error"]]
        ax.loglog([r["wall_s"] for r in rows], [r["error"] for r in rows], "o-", label=series)
        for r in rows:
            ax.annotate(r["level"], (r["wall_s"], r["error"]), textcoords="offset points", xytext=(4, 4),
                        fontsize="small")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"max error in {result.probe} (m)")
    ax.set_title(title, fontsize="medium")
    ax.grid(True, which="both", alpha=0.3)
    if len(result.orders) > 1:
        ax.legend(fontsize="small")
    return fig


def plot_study(path, result, title=""):
    """``study.png``: :func:`study_figure` as a PNG."""
    return _save(study_figure(result, title), path, 110)


def campbell_figure(result, title=""):
    """The Campbell diagram: the signed frequencies against spin speed (top) and, so that the lowest
    branch's fall to zero shows, its signed square ``w1 |w1|`` with the stiffness indicator ``kappa``
    (bottom; both cross zero with a finite slope at the critical speed, where ``w1`` itself has a
    vertical tangent).  The critical speed is a vertical line labelled with its value."""
    fig = _figure(7, 7)
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    for k in range(result.frequencies.shape[1]):
        kind = f" ({result.kinds[0, k]})" if result.kinds is not None and result.kinds[0, k] else ""
        top.plot(result.omegas, result.frequencies[:, k], "o-", ms=3, label=f"w{k + 1}{kind}")
    flutter = (result.frequencies > 0) & (result.growth > 0)
    if flutter.any():
        rows, cols = np.nonzero(flutter)
        top.plot(result.omegas[rows], result.frequencies[rows, cols], "kx", ms=7, label="flutter (Re lambda > 0)")
    lowest = result.frequencies[:, 0]
    bottom.plot(result.omegas, lowest * np.abs(lowest), "o-", ms=3, color="C0", label="w1 |w1|")
    if result.indicator is not None:
        bottom.plot(result.omegas, result.indicator, "--", color="C7", label="kappa (stiffness indicator)")
    wc = result.critical.get("critical_omega")
    for ax in (top, bottom):
        ax.axhline(0.0, color="k", lw=0.6)
        ax.grid(alpha=0.3)
        if wc is not None:
            ax.axvline(wc, color="r", ls="--", lw=1.0)
            ax.plot([wc], [0.0], "r*", ms=11)
    if wc is not None:
        bottom.annotate(f"critical speed {wc:.6g} rad/s", (wc, 0.0), xytext=(-8, -14), textcoords="offset points",
                        ha="right", color="r", fontsize="small",
                        bbox={"boxstyle": "round", "fc": "white", "ec": "r", "alpha": 0.9})
    top.set_ylabel("frequency (rad/s); < 0: divergence rate")
    top.set_title(title or "Campbell diagram", fontsize="medium")
    top.legend(fontsize=7, ncol=2, loc="best")
    bottom.set_ylabel("lowest branch ((rad/s)^2)")
    bottom.set_xlabel("spin speed omega (rad/s)")
    bottom.legend(fontsize=7, loc="best")
    return fig


def plot_campbell(path, result, title=""):
    """``campbell.png``: :func:`campbell_figure` as a PNG."""
    return _save(campbell_figure(result, title), path, 120)


def stress_figure(rows):
    """Each stress run's energy drift and wall time (log scales), one bar a run, coloured by status."""
    colours = {"ok": "C2", "diverged": "C1", "failed": "C3"}
    labels = [f"{r['case']} {r['model']} {r['integrator']}" for r in rows]
    fig = _figure(9, 1.2 + 0.18 * len(rows))
    drift_ax, wall_ax = fig.subplots(1, 2, sharey=True)
    y = np.arange(len(rows))
    colour = [colours.get(r["status"], "0.5") for r in rows]
    drift = [float(r["energy_drift"]) if r["energy_drift"] not in ("n/a", "0") else np.nan for r in rows]
    drift_ax.barh(y, drift, color=colour)
    wall_ax.barh(y, [float(r["wall_s"]) for r in rows], color=colour)
    drift_ax.set_yticks(y, labels, fontsize="x-small")
    drift_ax.invert_yaxis()
    drift_ax.set_xscale("log")
    wall_ax.set_xscale("log")
    drift_ax.set_xlabel("energy drift (relative; none: n/a or 0)")
    wall_ax.set_xlabel("wall time (s)")
    for status, c in colours.items():
        wall_ax.barh([], [], color=c, label=status)
    wall_ax.legend(fontsize="small", loc="lower right")
    for ax in (drift_ax, wall_ax):
        ax.grid(True, axis="x", alpha=0.3)
    return fig
