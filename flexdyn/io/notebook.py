"""A run in a notebook: its summary as a small HTML table, and its 3D view drawn inline.

:class:`flexdyn.analysis.simulate.Result` shows itself through these: ``_repr_html_`` (Jupyter calls it
when a result is a cell's value) and ``result.view()``.
"""

from html import escape
from pathlib import Path

import numpy as np

__all__ = ["summary_html", "inline_view"]


def _peak(t, history):
    """``(component, value, time)`` of the largest displacement component of one probe's history."""
    i, k = np.unravel_index(int(np.abs(history).argmax()), history.shape)
    return "uvw"[k], float(history[i, k]), float(t[i])


def summary_html(title, t, probes, summary):
    """The run's summary as an HTML table: status, size and cost, each probe's largest displacement
    component and when it peaks, and the peak von Mises stress with where and when it acts."""
    rows = [("status", f"{summary['status']}: {summary['message'].splitlines()[0]}"),
            ("model", f"{summary['model']}, {summary['dofs']} dofs"),
            ("steps", f"{summary['steps']} steps, {summary['newton_iterations']} Newton iterations, "
                      f"{summary['wall_s']:.3g} s")]
    for name, history in probes.items():
        if len(history):
            component, value, when = _peak(t, history)
            rows.append((f"probe {name}", f"peak {component} = {value:.6g} m at t = {when:.6g} s"))
    stress = summary.get("max_von_mises")
    if stress is not None:
        at = summary["max_von_mises_at"]
        where = ", ".join(f"{x:.4g}" for x in at["position"])
        rows.append(("peak von Mises", f"{stress / 1e6:.4g} MPa at t = {at['t']:.4g} s, "
                                       f"undeformed position ({where}) m"))
    body = "".join(f"<tr><th style='text-align:left'>{escape(key)}</th><td style='text-align:left'>"
                   f"{escape(value)}</td></tr>" for key, value in rows)
    return f"<table><caption style='text-align:left'><b>{escape(title)}</b></caption>{body}</table>"


def inline_view(out, field="von_mises", frame=-1, scale=None, window_size=(1200, 600)):
    """Render a run's VTK series off screen and return the picture for a notebook to show.

    Returns
    -------
    IPython.display.Image or Path or None
        The picture (an ``Image`` when IPython is there, else the PNG's path), or None, after printing
        why, when the run wrote no VTK series (``vtk=True``) or nothing can render off screen here.
    """
    if out is None or not (Path(out) / "solution.pvd").is_file():
        print("no 3D view: this run wrote no VTK series (run it with vtk=True and an out folder)")
        return None
    from .view import offscreen_problem, view

    problem = offscreen_problem()
    if problem:
        print(f"no 3D view: no off-screen rendering here ({problem})")
        return None
    png = view(out, field=field, frame=frame, scale=scale, window_size=window_size,
               screenshot=Path(out) / f"view-{field}-{frame}.png")
    try:
        from IPython.display import Image
    except ImportError:
        return png
    return Image(filename=str(png))
