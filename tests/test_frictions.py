"""What a new user tripped on (issue 15, item 6): quiet mesh reading, modes without a time span,
a predictable VTK cadence, and the README's output folder ignored by git."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from flexdyn.analysis.record import VTKCadence
from flexdyn.cli import main

ROOT = Path(__file__).resolve().parents[1]
EX1, EX3 = ROOT / "examples" / "weng1992_ex1.toml", ROOT / "examples" / "weng1992_ex3.toml"
DISK = ROOT / "examples" / "spinning_disk.toml"


def test_garbage_mesh_gives_only_flexdyn_message(tmp_path, capfd):
    """meshio's blank lines and its own "Error:" stay off the terminal; its reason is in flexdyn's message."""
    (tmp_path / "bad.msh").write_text("garbage\nnot a mesh\n")
    scene = DISK.read_text().replace('"../meshes/disk_hex.msh"', '"bad.msh"')
    (tmp_path / "bad.toml").write_text(scene)
    assert main(["run", str(tmp_path / "bad.toml"), "--model", "solid", "--quiet"]) == 2
    out, err = capfd.readouterr()
    assert out == ""
    assert err.splitlines() == [f"flexdyn: {tmp_path / 'bad.toml'}: solid.mesh: cannot read the mesh "
                                f"{tmp_path / 'bad.msh'}: not a mesh meshio can read (Couldn't read file "
                                f"{tmp_path / 'bad.msh'} as either of ansys, gmsh)"]


def test_quiet_mesh_run_prints_nothing(tmp_path, capfd):
    assert main(["run", str(DISK), "--model", "solid", "--quiet", "--out", str(tmp_path),
                 "--set", "time.end=0.001", "--set", "output.plot=false"]) == 0
    assert capfd.readouterr().out == ""


def test_modes_need_no_time_span(tmp_path, capsys):
    text = EX3.read_text()
    start = text.index("[time]")
    end = text.index("\n[", start + 1)
    (tmp_path / "ex3.toml").write_text(text[:start] + text[end + 1:])
    assert main(["modes", str(tmp_path / "ex3.toml"), "--omega", "0:1:2", "--count", "1", "--quiet",
                 "--out", str(tmp_path / "modes")]) == 0
    assert (tmp_path / "modes" / "modes.csv").is_file() and (tmp_path / "modes" / "critical.json").is_file()
    # a run still needs it, and says so
    assert main(["run", str(tmp_path / "ex3.toml"), "--quiet", "--out", str(tmp_path / "run")]) == 2
    assert "time.end: missing required parameter" in capsys.readouterr().err


@pytest.mark.parametrize("end, step, frames, expected", [
    (5.0, 0.01, 200, 200),    # the mesh scene's 500 steps: 251 frames before
    (20.0, 0.01, 200, 200),   # Example 1's 2,000 steps: 201 before
    (0.05, 0.01, 200, 5),     # fewer steps than frames: every step
    (2.0, 0.01, 7, 7),
])
def test_vtk_cadence(end, step, frames, expected):
    """Exactly ``vtk_frames`` frames after the initial state (every step when there are fewer),
    the last at time.end, spaced by the step-rounded ``end / vtk_frames``."""
    cadence = VTKCadence(end, frames, step)
    n = round(end / step)
    taken = [k * step for k in range(1, n + 1) if cadence.due(k * step)]
    assert len(taken) == expected
    assert taken[-1] == pytest.approx(end)
    gaps = np.diff(taken)
    assert gaps.max() - gaps.min() <= step * (1 + 1e-6)


def test_vtk_frames_of_a_run(tmp_path):
    assert main(["run", str(EX1), "--vtk", "--quiet", "--out", str(tmp_path), "--set", "time.end=0.5",
                 "--set", "time.step=0.01", "--set", "output.vtk_frames=10", "--set", "output.plot=false"]) == 0
    rows = ET.parse(tmp_path / "solution.pvd").getroot().findall("./Collection/DataSet")
    np.testing.assert_allclose([float(r.get("timestep")) for r in rows], np.linspace(0.0, 0.5, 11), atol=1e-12)


def test_out_folder_is_ignored():
    """The README writes to out/: git must not offer it for commit."""
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    done = subprocess.run(["git", "check-ignore", "-q", "out/ex1-beam/summary.json"], cwd=ROOT)
    assert done.returncode == 0
