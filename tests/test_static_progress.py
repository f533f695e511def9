"""``flexdyn static`` on a terminal: a line per load step (the roll-up's 10 steps on beam3d), none with --quiet."""

import sys

from test_static import ROLLUP

from flexdyn.cli import main


def test_a_line_per_load_step_on_a_terminal(tmp_path, capsys, monkeypatch):
    scene = tmp_path / "rollup.toml"
    scene.write_text(ROLLUP)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["static", str(scene), "--model", "beam3d", "--out", str(tmp_path / "out")]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("static: ")]
    assert len(lines) == 10 and lines[0].startswith("static: 1/10 load steps, load 10%")
    assert lines[-1].startswith("static: 10/10 load steps, load 100%")
    assert main(["static", str(scene), "--model", "beam3d", "--out", str(tmp_path / "out"), "--quiet"]) == 0
    assert "static: " not in capsys.readouterr().err
