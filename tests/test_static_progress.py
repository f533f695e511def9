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


def test_static_writes_the_section_forces(tmp_path):
    """The roll-up's sections.csv: the tip moment 2 pi EI / L about -y carried along the whole span (a pure
    bending: moment_flap = -62.83 N m at every element end, to 1e-6 of it (measured 7e-14); no force, no
    torque (measured 8e-13 of it))."""
    import numpy as np

    scene = tmp_path / "rollup.toml"
    scene.write_text(ROLLUP)
    assert main(["static", str(scene), "--model", "beam3d", "--out", str(tmp_path / "out"), "--quiet"]) == 0
    with open(tmp_path / "out" / "sections.csv") as f:
        columns = f.readline().strip().split(",")
    row = dict(zip(columns, np.loadtxt(tmp_path / "out" / "sections.csv", delimiter=",", skiprows=1)))
    moment = 2 * np.pi * 100.0 / 10.0
    flap = [v for k, v in row.items() if k.startswith("moment_flap@")]
    others = [v for k, v in row.items() if k.split("@")[0] in ("axial_force", "shear_lag", "shear_flap", "torque",
                                                               "moment_lag")]
    assert len(flap) == 5 and np.allclose(flap, -moment, rtol=1e-6) and np.abs(others).max() < 1e-6 * moment
