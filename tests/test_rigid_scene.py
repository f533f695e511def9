"""A scene's body declared rigid (``flexdyn run --model rigid``, Eq. 59): its mass properties from the
solid path's mesh, and the run against Euler's equations."""

import csv

import numpy as np
import pytest
from test_examples import ROOT, load

import flexdyn
from flexdyn.cli import main
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

SCENE = ROOT / "examples" / "rigid_box_flip.toml"


def test_mass_properties_of_a_box_are_the_closed_forms():
    """1 m x 0.5 m x 0.25 m, rho = 3000, origin at the centre of the end face x = 0:
    m = rho V, c = (L/2, 0, 0), I_G = m diag((d^2 + w^2)/12, L^2/3 + w^2/12, L^2/3 + d^2/12), to 1e-12."""
    scene = flexdyn.load_scene(SCENE)
    m, c, I = build_model(scene, "solid", build_motion(scene)).mass_properties()
    assert build_model(scene, "rigid", build_motion(scene)).mass == pytest.approx(m, rel=1e-15)
    L, d, w = 1.0, 0.5, 0.25
    assert m == pytest.approx(3000.0 * L * d * w, rel=1e-12)
    np.testing.assert_allclose(c, [L / 2, 0, 0], atol=1e-12)
    exact = m * np.diag([(d * d + w * w) / 12, L * L / 3 + w * w / 12, L * L / 3 + d * d / 12])
    np.testing.assert_allclose(I, exact, rtol=1e-12, atol=1e-12 * exact.max())


def test_rigid_box_flips_with_the_closed_form_period(tmp_path):
    """Pinned at G, torque-free: omega_y changes sign every 2 K(k)/lambda (moments about G) = 6.644 s.
    Measured from the run's rigid.csv (trapezoidal rule, h = 0.01 s, three flips in 20 s): the period
    to -1.2e-6, the inertial angular momentum to 1.0e-4 and the energy to 5.3e-5 (the trapezoidal
    rule's second-order drift; bounds twice that); the far corner keeps its distance from the pin."""
    assert main(["run", str(SCENE), "--model", "rigid", "--out", str(tmp_path), "--quiet"]) == 0
    with open(tmp_path / "rigid.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    wy = np.array([float(r["omega_y"]) for r in rows])
    H = np.array([[float(r[k]) for k in ("H_X", "H_Y", "H_Z")] for r in rows])
    E = np.array([float(r["energy"]) for r in rows])
    example = load("rigid_dzhanibekov")
    scene = flexdyn.load_scene(SCENE)
    m = 375.0
    moments = m * np.array([(0.25 + 0.0625) / 12, 1 / 3 + 0.0625 / 12, 1 / 3 + 0.25 / 12])
    period = example.flip_period(moments, scene.rigid.angular_velocity)
    flips = example.flip_times(t, wy)
    assert len(flips) >= 2
    assert np.mean(np.diff(flips)) == pytest.approx(period, rel=1e-5)
    assert np.abs(H - H[0]).max() / np.linalg.norm(H[0]) < 2e-4 and np.abs(E / E[0] - 1).max() < 1e-4
    history = np.loadtxt(tmp_path / "history.csv", delimiter=",", skiprows=1)
    corner = np.array([1.0, 0.25, 0.125])
    distance = np.linalg.norm(corner + history[:, 1:4], axis=1)  # |R p|: a rigid rotation about G
    np.testing.assert_allclose(distance, np.linalg.norm(corner), rtol=1e-9)


def test_rigid_path_needs_motion_none(tmp_path, capsys):
    assert main(["run", str(SCENE), "--model", "rigid", "--set", "motion.kind='spinup'", "--out", str(tmp_path)]) == 2
    assert "motion.kind" in capsys.readouterr().err
