"""The shipped scenes are found by name from any folder; a path given that names a file comes first."""

import subprocess
import sys
from pathlib import Path

import pytest

import flexdyn
from flexdyn.scene.shipped import scene_path, shipped_names

ROOT = Path(__file__).resolve().parents[1]


def test_bare_name_finds_the_shipped_scene(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = flexdyn.load_scene("weng1992_ex1.toml")
    assert Path(scene.source).resolve() == ROOT / "examples" / "weng1992_ex1.toml"
    assert scene.motion.omega == 6.0  # the paper's Example 1: spin-up to 6 rad/s


def test_scene_with_a_mesh_reads_it_from_the_shipped_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = flexdyn.load_scene("spinning_disk.toml")
    assert Path(scene.solid.mesh).resolve() == ROOT / "meshes" / "disk_hex.msh"


def test_the_path_as_given_comes_first(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = (ROOT / "examples" / "weng1992_ex1.toml").read_text().replace("omega = 6.0", "omega = 5.0")
    assert "omega = 5.0" in text
    (tmp_path / "weng1992_ex1.toml").write_text(text)
    assert scene_path("weng1992_ex1.toml") == "weng1992_ex1.toml"
    assert flexdyn.load_scene("weng1992_ex1.toml").motion.omega == 5.0


def test_unknown_name_is_exit_2_listing_the_shipped_scenes(tmp_path):
    done = subprocess.run([sys.executable, "-m", "flexdyn", "run", "no_such_scene.toml"], cwd=tmp_path,
                          capture_output=True, text=True, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 2
    message = done.stderr.strip().splitlines()
    assert len(message) == 1 and "no_such_scene.toml" in message[0]
    assert all(name in message[0] for name in ("weng1992_ex1.toml", "weng1992_ex2.toml", "weng1992_ex3.toml"))


def test_a_path_with_a_folder_is_not_looked_up_by_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(flexdyn.SceneError, match="no such scene file"):
        flexdyn.load_scene("elsewhere/weng1992_ex1.toml")
    assert "weng1992_ex1.toml" in shipped_names()
