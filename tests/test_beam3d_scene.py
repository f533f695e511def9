"""The beam3d path from scenes and the command line: Example 1 against Exudyn's geometrically exact
beam, the curved reference line of a scene, and the input errors (exit 2 naming the key)."""

import json
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.cli import main
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")


def test_run_on_beam3d(tmp_path, capsys):
    """``flexdyn run SCENE --model beam3d`` writes its history and summary; the tip v at t = 2 s is the
    planar beam's to 1e-4 relative (measured 6e-5: early in the spin-up the two theories agree)."""
    out = tmp_path / "b3"
    assert main(["run", EX1, "--model", "beam3d", "--out", str(out), "--set", "time.end=2.0"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["model"] == "beam3d" and summary["dofs"] == 96
    assert {"coriolis", "centrifugal_r0", "euler_r0", "rotary_inertia", "elastic"} <= set(summary["terms"])
    planar = flexdyn.run(flexdyn.load_scene(EX1, overrides=["time.end=2.0", "output.plot=false"]), progress=False)
    ours = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1)
    assert ours[-1, 2] == pytest.approx(planar.probes["tip"][-1, 1], rel=1e-4)
    assert "ok" in capsys.readouterr().out


@pytest.mark.slow
def test_example1_follows_the_geometrically_exact_beam():
    """Peak tip |v| of Example 1 (0-8 s holds the peak, at 6.76 s): Exudyn's geometrically exact beam gives
    0.57384 m; beam3d (4 elements p = 4, the scene's 8 ms trapezoidal steps) 0.573847 m, within 2e-5 m (its
    error against the Richardson reference of benchmarks/bench_beam3d.py is 2.8e-5 m over 0-20 s). The
    planar Eq. (67) beam's 0.575349 m lies 0.26 % above: its strains are Green's with the small-rotation
    curvature v_b'', which stiffen nothing but differ from Reissner's exact rotations at O(v'^2)."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=8.0", "output.plot=false"])
    peak = np.abs(flexdyn.run(scene, model="beam3d", progress=False).probes["tip"][:, 1]).max()
    assert peak == pytest.approx(0.57384, abs=2e-5)
    assert (0.575349 - peak) / 0.575349 == pytest.approx(0.0026, abs=0.0001)


def test_curved_reference_line_from_a_csv(tmp_path):
    """``body.reference_line`` as a CSV of key points relative to the root (twist in degrees): the model's
    nodes lie on the arc, its root section frame is the arc's tangent frame turned by the twist."""
    a = np.radians(np.linspace(0.0, 45.0, 46))
    rows = np.column_stack([100 * np.sin(a), 100 * (1 - np.cos(a)), 0 * a, np.linspace(0.0, 10.0, 46)])
    text = "\n".join(",".join(f"{x:.17g}" for x in row) for row in rows)
    (tmp_path / "line.csv").write_text("x,y,z,twist_deg\n" + text)
    scene = flexdyn.load_scene(EX1, overrides=[f'body.reference_line="{tmp_path / "line.csv"}"',
                                               f"body.length={100 * np.pi / 4}", 'motion.kind="none"'])
    model = build_model(scene, "beam3d", build_motion(scene))
    radius = np.linalg.norm(model.X - [0.0, 100.0, 0.0], axis=1)
    assert np.abs(radius - 100.0).max() < 1e-6
    assert model._node_frames[-1][:, 0] == pytest.approx([np.cos(a[-1]), np.sin(a[-1]), 0.0], abs=1e-5)
    twist, e2 = np.radians(10.0), np.array([-np.sin(a[-1]), np.cos(a[-1]), 0.0])  # e2 = z x e1 before the twist
    assert model._node_frames[-1][:, 2] == pytest.approx(np.cos(twist) * np.array([0, 0, 1.0]) - np.sin(twist) * e2,
                                                          abs=1e-5)


def _input_error(capsys, *argv):
    code = main(["run", EX1, *argv])
    return code, capsys.readouterr().err


@pytest.mark.parametrize("overrides,key", [
    (["body.reference_line=[[0, 0, 0], [10, 0, 0]]"], "body.reference_line"),
    (['body.reference_line="no-such-file.csv"'], "body.reference_line"),
    (["body.reference_line=[[0, 0, 0, 0], [5, 5, 0, 0]]"], "body.length"),
    (['supports.tip="pinned"'], "supports"),
    (['terms.strain="linear"'], "terms.strain"),
    (["loads.traction={tip = [0, 0, 1]}"], "loads.traction"),
])
def test_beam3d_input_errors(tmp_path, capsys, overrides, key):
    args = [a for o in overrides for a in ("--set", o)]
    code, err = _input_error(capsys, "--model", "beam3d", "--out", str(tmp_path), *args)
    assert code == 2 and key in err


@pytest.mark.parametrize("model", ["beam", "solid"])
def test_tip_moment_is_the_beam3d_paths(tmp_path, capsys, model):
    """Another path does not read loads.tip_moment (or body.reference_line): exit 2 naming it and beam3d."""
    code, err = _input_error(capsys, "--model", model, "--out", str(tmp_path), "--set", "loads.tip_moment=[0, 0, 1]")
    assert code == 2 and "loads.tip_moment" in err and "beam3d" in err


#: A [section] of rho A = 1 kg/m and EI = 1e4 N m^2 on Example 1's 10 m span: rho A L^4 / EI = 1, so the
#: nondimensional speed of Hodges & Rutkowski is the speed in rad/s; EA = GA = 1e9 (inextensible, no shear).
SECTION = ["section.ea=1e9", "section.ga_lag=1e9", "section.ga_flap=1e9", "section.gj=1e4", "section.ei_lag=1e4",
           "section.ei_flap=1e4", "section.mass=1.0", "section.inertia_lag=1e-6", "section.inertia_flap=1e-6",
           "section.inertia_polar=2e-6"]


def test_section_table_through_the_modes_command(tmp_path):
    """``flexdyn modes --model beam3d`` on a scene's [section]: at eta = 4 the flapwise frequencies of Hodges &
    Rutkowski (5.5850, 24.2733) and the lag ones sqrt(flap^2 - eta^2), within the table's rounding (5e-5)
    plus 2e-5 relative (measured 1e-5)."""
    scene = flexdyn.load_scene(EX1, overrides=SECTION + ["beam3d.degree=5"])
    r = flexdyn.modes(scene, model="beam3d", omegas=[4.0], count=4, plot=False)
    flap = np.array([5.5850, 24.2733])
    lag = np.sqrt(flap ** 2 - 16.0)
    assert np.all(np.abs(r.frequencies[0, [1, 3]] - flap) <= 2e-5 * flap + 5e-5)
    assert np.all(np.abs(r.frequencies[0, [0, 2]] - lag) <= 2e-5 * lag + 5e-5 * flap / lag)


def test_section_needs_all_its_keys_and_the_beam3d_path(tmp_path, capsys):
    code, err = _input_error(capsys, "--model", "beam3d", "--out", str(tmp_path), "--set", "section.ea=1e9")
    assert code == 2 and "section.ga_lag" in err
    code, err = _input_error(capsys, "--model", "beam", "--out", str(tmp_path), "--set", "section.ea=1e9")
    assert code == 2 and "section" in err and "beam3d" in err


def test_yawing_blade_one_per_rev_flap():
    """Issue 12's closed form: a spin Omega about z with a yaw p about inertial Y loads the blade out of plane
    by 2 p Omega x cos(Omega t); the 1/rev tip flap is the static deflection 11 rho A p Omega L^5 / (60 EI) times
    1 / (1 - (Omega / omega_f)^2).  beam3d keeps the centrifugal stiffening the closed form leaves out, which
    raises the first flap stiffness by 1 + 1.193 Omega^2 / omega_f^2 (Southwell, 0.28 % here): with it, within
    5e-4 (measured -2e-4; without it the amplitude is 0.30 % short)."""
    scene = flexdyn.load_scene(Path(EX1).parent / "yawing_blade.toml", ["time.end=3.26", "output.plot=false"])
    m, rho_a, ei, length = scene.motion, 7800 * 4e-4, 2e11 * scene.body.inertia, scene.body.length
    result = flexdyn.run(scene, model="beam3d", progress=False)
    t, w = result.t, result.probes["tip"][:, 2]
    last = t >= t[-1] - 2 * np.pi / m.omega
    amplitude = (w[last].max() - w[last].min()) / 2
    omega_f = 1.8751040687 ** 2 * np.sqrt(ei / (rho_a * length ** 4))
    expected = 11 * rho_a * m.precession_rate * m.omega * length ** 5 / (60 * ei) / (1 - (m.omega / omega_f) ** 2)
    stiffening = 1 + 1.193 * (m.omega / omega_f) ** 2
    assert amplitude * stiffening / expected - 1 == pytest.approx(0.0, abs=5e-4)
