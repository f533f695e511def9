"""Inertial outputs: the probes' positions r_G + A^T (X0 + u) in history.csv and the VTK frame."""

import csv
import math
from pathlib import Path

import meshio
import numpy as np
import pytest

from flexdyn.analysis.simulate import run
from flexdyn.kinematics.motion import SpinUp
from flexdyn.scene import load_scene

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")


def test_history_has_the_probes_inertial_positions(tmp_path):
    """Example 1 spun up: the tip sits at radius |(10 + u, v)| and azimuth theta(t) + atan2(v, 10 + u), with
    theta the closed-form angle of Eq. (68); the base shaking along Y adds its a sin(2 pi f t)."""
    scene = load_scene(EX1, ["time.end=1.0", "motion.spinup_time=2.0", "base.kind=harmonic",
                             "base.amplitude=[0.0, 0.02, 0.0]", "base.frequency=[0.0, 1.5, 0.0]"])
    result = run(scene, out=tmp_path)
    with open(tmp_path / "history.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header[4:] == ["tip.X", "tip.Y", "tip.Z"]
    t, u, v = data[:, 0], data[:, 1], data[:, 2]
    theta = np.array([SpinUp(6.0, 2.0).angle(a) for a in t])
    X, Y = data[:, 4], data[:, 5] - 0.02 * np.sin(3 * math.pi * t)
    np.testing.assert_allclose(np.hypot(X, Y), np.hypot(10 + u, v), rtol=1e-10)
    np.testing.assert_allclose(np.unwrap(np.arctan2(Y, X)), theta + np.arctan2(v, 10 + u), atol=1e-9)
    np.testing.assert_allclose(result.inertial["tip"], data[:, 4:], rtol=1e-9, atol=1e-12)


def test_vtk_in_the_inertial_frame(tmp_path):
    """After a quarter turn about z (constant 0.5 rad/s, t = pi) the undeformed root-to-tip line points
    along inertial Y: with output.vtk_frame = "inertial" the tip's X + dX is about 0, Y + dY about 10."""
    scene = load_scene(EX1, ["motion.kind=constant", "motion.omega=0.5", f"time.end={math.pi}",
                             f"time.step={math.pi / 20}", "output.vtk_frame=inertial", "output.vtk_every=20",
                             "output.plot=false"])
    run(scene, out=tmp_path, vtk=True)
    last = sorted((tmp_path / "vtk").glob("*.vtu"))[-1]
    m = meshio.read(last)
    tip = np.argmax(m.points[:, 0])
    x = m.points[tip] + m.point_data["displacement"][tip]
    assert x[0] == pytest.approx(0.0, abs=0.1) and x[1] == pytest.approx(10.0, abs=0.01)
