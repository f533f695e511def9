"""The command line, ``flexdyn run``: outputs, exit codes and messages (DESIGN.md, "Contract")."""

import csv
import importlib.util
import json
import os
import re
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import pytest

from flexdyn.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1, EX3 = str(EXAMPLES / "weng1992_ex1.toml"), str(EXAMPLES / "weng1992_ex3.toml")
SUMMARY_KEYS = {"scene", "model", "dofs", "steps", "wall_s", "setup_s", "newton_iterations", "status", "message",
                "terms"}


def history(folder):
    with open(folder / "history.csv", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def summary(folder):
    return json.loads((folder / "summary.json").read_text())


def test_run_writes_history_summary_and_plot(tmp_path, capsys):
    assert main(["run", EX1, "--out", str(tmp_path), "--set", "time.end=0.5", "--set", "time.step=0.01"]) == 0
    header, rows = history(tmp_path)
    assert header == ["t", "tip.u", "tip.v", "tip.w", "tip.X", "tip.Y", "tip.Z"]
    assert rows.shape == (51, 7)  # t = 0 and 50 steps of 0.01 s
    np.testing.assert_allclose(rows[:, 0], np.linspace(0.0, 0.5, 51), atol=1e-12)
    np.testing.assert_array_equal(rows[0, 1:], [0.0, 0.0, 0.0, 10.0, 0.0, 0.0])  # at rest, the tip at X = L
    s = summary(tmp_path)
    assert SUMMARY_KEYS <= set(s)
    assert s["status"] == "ok" and s["model"] == "beam" and s["steps"] == 50
    assert Path(s["scene"]).resolve() == Path(EX1).resolve()
    assert s["dofs"] == 24  # 8 modes for each of u, v_b, v_s
    assert s["wall_s"] >= s["setup_s"] > 0 and s["newton_iterations"] >= s["steps"]
    assert {"coriolis", "centrifugal_d", "euler_r0", "elastic_axial", "shear"} <= set(s["terms"])
    assert (tmp_path / "history.png").stat().st_size > 0
    assert "ok" in capsys.readouterr().out


def _input_error(capsys, *argv):
    code = main(["run", *argv])
    return code, capsys.readouterr().err


def test_unknown_key_is_an_input_error(tmp_path, capsys):
    code, err = _input_error(capsys, EX1, "--out", str(tmp_path), "--set", "time.ned=1")
    assert code == 2
    assert "weng1992_ex1.toml" in err and "time.ned" in err and "unknown" in err
    assert "time.end" in err  # the suggestion


def test_missing_scene_file_is_an_input_error(tmp_path, capsys):
    missing = tmp_path / "nope.toml"
    code, err = _input_error(capsys, str(missing), "--out", str(tmp_path / "out"))
    assert code == 2 and str(missing) in err and "no such" in err
    assert not (tmp_path / "out").exists()


def test_probe_outside_the_body_is_an_input_error(tmp_path, capsys):
    code, err = _input_error(capsys, EX1, "--out", str(tmp_path), "--set", "probes.tip.s=12")
    assert code == 2 and "weng1992_ex1.toml" in err and "probes.tip.s" in err and "outside" in err


def test_unknown_model_is_a_usage_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["run", EX1, "--out", str(tmp_path), "--model", "shell"])
    assert info.value.code == 2 and "shell" in capsys.readouterr().err


def test_solver_failure_exit_3(tmp_path, capsys):
    code = main(["run", EX1, "--out", str(tmp_path), "--set", "time.end=0.2", "--set", "time.step=0.01",
                 "--set", "integrator.max_iterations=1", "--set", "integrator.max_reductions=0",
                 "--set", "integrator.tolerance=1e-30"])
    err = capsys.readouterr().err
    assert code == 3
    assert re.search(r"t = 0\.01 s \(step 0\.01 s\); residual norms: \d", err), err
    s = summary(tmp_path)
    assert s["status"] == "failed" and "residual norms" in s["message"]
    header, rows = history(tmp_path)
    assert header[0] == "t" and rows.shape == (1, 7)  # only the initial state


def test_diverged_run_exits_0(tmp_path, capsys):
    """Example 3 well above its critical speed (3.234 rad/s): buckling is a result."""
    code = main(["run", EX3, "--out", str(tmp_path), "--set", "motion.omega=3.4", "--set", "time.end=10"])
    assert code == 0
    s = summary(tmp_path)
    assert s["status"] == "diverged" and s["t"] < 10.0
    _, rows = history(tmp_path)
    assert np.abs(rows[-1, 2]) > 5.0  # the last row is the one past the bound (10 m of displacement)
    assert "diverged" in capsys.readouterr().out


def test_vtk_series(tmp_path):
    assert main(["run", EX1, "--out", str(tmp_path), "--set", "time.end=0.05", "--set", "time.step=0.01", "--vtk",
                 "--quiet"]) == 0
    frames = ET.parse(tmp_path / "solution.pvd").getroot().findall("./Collection/DataSet")
    times = [float(f.get("timestep")) for f in frames]
    np.testing.assert_allclose(times, np.linspace(0.0, 0.05, 6), atol=1e-12)
    assert len(list((tmp_path / "vtk").glob("*.vtu"))) == 6
    mesh = meshio.read(tmp_path / frames[-1].get("file"))
    for name in ("displacement", "velocity", "green_strain_centreline", "pk2_stress_centreline", "von_mises"):
        assert name in mesh.point_data, name
    d = mesh.point_data["displacement"]
    assert d.shape == (len(mesh.points), 3)
    np.testing.assert_allclose(mesh.points[[0, -1], 0], [0.0, 10.0])  # the centre line, root to tip
    np.testing.assert_allclose(d[0], 0.0, atol=1e-15)  # clamped root (modal constraints: to round-off)
    _, rows = history(tmp_path)
    np.testing.assert_allclose(d[-1, :2], rows[-1, 1:3], rtol=1e-9, atol=1e-15)  # the tip, as in history.csv
    S = mesh.point_data["pk2_stress_centreline"].reshape(-1, 3, 3)
    strain = mesh.point_data["green_strain_centreline"].reshape(-1, 3, 3)
    np.testing.assert_allclose(S[:, 0, 0], 7.0e10 * strain[:, 0, 0], rtol=1e-12, atol=1e-9)  # S = E E_xx
    top, bottom = mesh.point_data["fibre_stress_top"], mesh.point_data["fibre_stress_bottom"]
    np.testing.assert_allclose(0.5 * (top + bottom), S[:, 0, 0], rtol=1e-12, atol=1e-9)  # N/A between them


@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_interrupted_run_leaves_readable_outputs(tmp_path, stop):
    """Ctrl-C or SIGTERM (a batch system's limit): exit 130, status interrupted, a readable history.  Without the plot: in a fresh venv the
    first matplotlib import builds its font cache, which on a loaded machine outlasted the 30 s wait.
    The child gets SIGINT's default action back: a suite started in the background of a shell inherits
    SIGINT ignored, and so would the child, which then never sees the Ctrl-C."""
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    process = subprocess.Popen([sys.executable, "-m", "flexdyn", "run", EX1, "--out", str(out),
                                "--set", "time.end=100000", "--set", "output.plot=false", "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            csv_file = out / "history.csv"
            if csv_file.exists() and len(csv_file.read_text().splitlines()) > 5:
                break
            assert process.poll() is None, process.communicate()
            time.sleep(0.05)
        else:
            pytest.fail("no history rows within 60 s")
        process.send_signal(stop)
        _, err = process.communicate(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 130, err
    assert b"interrupted" in err
    s = summary(out)
    assert s["status"] == "interrupted" and "interrupted at t =" in s["message"]
    header, rows = history(out)
    assert header == ["t", "tip.u", "tip.v", "tip.w", "tip.X", "tip.Y", "tip.Z"]
    assert rows.shape[0] > 5 and np.all(np.isfinite(rows))
    assert s["steps"] >= rows.shape[0] - 1 and s["t"] == pytest.approx(rows[-1, 0])


def test_compare_and_study_commands(tmp_path, capsys):
    code = main(["compare", EX1, "--out", str(tmp_path / "c"), "--set", "time.end=0.5", "--set", "solid.elements=4",
                 "--quiet"])
    assert code == 0 and (tmp_path / "c" / "compare.json").exists()
    code = main(["study", EX1, "--model", "beam", "--out", str(tmp_path / "s"), "--set", "time.end=0.5",
                 "--workers", "1"])
    out = capsys.readouterr().out
    assert code == 0 and "order" in out and (tmp_path / "s" / "study.csv").exists()
    assert main(["study", EX1, "--model", "beam", "--set", "nope=1"]) == 2


def test_study_flags_override_the_study_table(tmp_path, capsys):
    """--ladder, --steps, --integrators and --reference reach the study; bad values exit 2 naming the key."""
    ref = tmp_path / "ref.csv"
    ref.write_text("t,tip.v\n0,0\n1,0\n")
    code = main(["study", EX1, "--model", "beam", "--out", str(tmp_path / "s"), "--set", "time.end=0.5",
                 "--ladder", "integrator", "--integrators", "hht,newmark", "--steps", "0.05,0.025",
                 "--reference", str(ref), "--workers", "1"])
    out = capsys.readouterr().out
    assert code == 0 and "hht: reference the given reference history" in out
    rows = (tmp_path / "s" / "study.csv").read_text().splitlines()[1:]
    assert [r.split(",")[:2] for r in rows] == [["hht", "dt 0.05"], ["hht", "dt 0.025"],
                                                ["newmark", "dt 0.05"], ["newmark", "dt 0.025"]]
    assert main(["study", EX1, "--model", "beam", "--steps", "0.1,x"]) == 2
    assert main(["study", EX1, "--model", "beam", "--ladder", "section"]) == 2
    err = capsys.readouterr().err
    assert "study.steps" in err and "study.ladder: the section ladder refines the solid path" in err
