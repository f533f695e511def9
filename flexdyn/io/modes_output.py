"""The files of a modes sweep: ``modes.csv``, ``critical.json``, ``mode_kinds.csv`` (what each mode is, where
the model names its modes' components), the mode shapes as a VTK series.

The sweep itself is :func:`flexdyn.analysis.modes.modes`; the Campbell diagram ``campbell.png``
is drawn by :func:`flexdyn.io.plots.plot_campbell`.
"""

from pathlib import Path

import numpy as np

from .history import write_json
from .plots import plot_campbell

__all__ = ["write_outputs", "write_shapes"]


def write_shapes(series, omega, point):
    """One VTK frame (its time = ``omega``) of the steady state and the mode shapes at one speed.

    Point data: ``steady`` (the steady displacement, m), ``mode{k}`` and ``mode{k}_imag`` (the real and
    imaginary displacement of mode k, phase-rotated to make the real part largest and scaled so that
    the largest displacement magnitude is 1; a gyroscopic mode is a travelling shape, real part at
    phase 0, imaginary part a quarter period later).  Mode k is column ``w{k}``/``g{k}`` of ``modes.csv``.
    """
    system = point.system
    data = {"steady": system.vtk_fields(point.q, point.q)[0]["displacement"]}
    for k, X in enumerate(point.shapes or [], start=1):
        if X is None:
            continue
        X = X * np.exp(-0.5j * np.angle(np.sum(X * X)))  # the phase that maximizes |Re X|
        fields = system.vtk_fields(X.real, X.imag)[0]
        re, im = fields["displacement"], fields["velocity"]  # the displacement maps of Re X and Im X
        size = np.sqrt((re**2 + im**2).sum(axis=1)).max()
        data[f"mode{k}"], data[f"mode{k}_imag"] = re / size, im / size
    series.write(float(omega), data)


def write_outputs(result, out, title="", plot=True):
    """``modes.csv``, ``critical.json``, ``mode_kinds.csv`` (with kinds) and (with ``plot``) ``campbell.png`` in
    folder ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    count = result.frequencies.shape[1]
    header = ",".join(["omega", *(f"w{k + 1}" for k in range(count)), *(f"g{k + 1}" for k in range(count))])
    table = np.column_stack([result.omegas, result.frequencies, result.growth])
    np.savetxt(out / "modes.csv", table, delimiter=",", header=header, comments="", fmt="%.12g")
    write_json(out / "critical.json", result.critical)
    if result.kinds is not None:  # what each mode of modes.csv is (flap, lag, torsion, axial)
        rows = [",".join([f"{w:.12g}", *row]) for w, row in zip(result.omegas, result.kinds)]
        header = ",".join(["omega", *(f"k{k + 1}" for k in range(count))])
        (out / "mode_kinds.csv").write_text("\n".join([header, *rows]) + "\n")
    if plot:
        plot_campbell(out / "campbell.png", result, title)
    return out
