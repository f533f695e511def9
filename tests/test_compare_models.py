"""``flexdyn compare --models A,B``: any two paths, the first the reference.

On the yawing blade (examples/yawing_blade.toml: a 1 m steel blade spinning at 5 rad/s while its rotor
yaws at 0.5 rad/s, so that it flaps out of the plane of rotation, which the planar beam refuses), the
geometrically exact 3D beam (4 elements of degree 4) and the solid (8 quadratic hexahedra along the
span, a sliding clamp) agree: their peak gaps are -0.52 % in lag (v), -0.53 % in flap (w) and -0.91 %
in the 0.6 micrometre stretch (u), all of them the peak amplitude's (no phase drift).  They are the solid's
discretization: on 16 x 2 x 2 hexahedra (and beam3d on 8 elements, whose peaks do not move) they are
-0.083 %, -0.084 % and -0.13 % (``flexdyn compare examples/yawing_blade.toml --models beam3d,solid --set
solid.elements=16 --set solid.section_elements=2 --set beam3d.elements=8``, 45 s: not run here).
"""

import json
from pathlib import Path

import pytest

from flexdyn.cli import main

YAWING = str(Path(__file__).resolve().parents[1] / "examples" / "yawing_blade.toml")


@pytest.mark.slow  # two runs of 3 and 6 s
def test_beam3d_against_solid_on_the_yawing_blade(tmp_path, capsys):
    assert main(["compare", YAWING, "--models", "beam3d,solid", "--out", str(tmp_path)]) == 0
    facts = json.loads((tmp_path / "compare.json").read_text())
    assert facts["models"] == ["beam3d", "solid"] and facts["beam_section"] is not None
    gaps = {c: facts["components"][f"tip.{c}"]["peak_gap"] for c in "uvw"}
    assert abs(gaps["v"]) < 0.008 and abs(gaps["w"]) < 0.008  # measured -0.524 %, -0.529 %
    assert abs(gaps["u"]) < 0.012  # measured -0.911 %
    assert facts["components"]["tip.w"]["beam3d_peak"] > 5e-4  # it flaps: 0.536 mm
    header = (tmp_path / "compare.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["t", "beam3d.tip.u", "beam3d.tip.v", "beam3d.tip.w"] and "solid.tip.w" in header
    assert "max |solid - beam3d|" in capsys.readouterr().out


@pytest.mark.parametrize("models", ["beam", "beam,beam", "beam,shell", "beam,solid,reduced"])
def test_bad_models_exit_2(models, tmp_path, capsys):
    assert main(["compare", YAWING, "--models", models, "--out", str(tmp_path)]) == 2
    assert "--models: expected two different paths" in capsys.readouterr().err


def test_default_stays_beam_solid_and_the_planar_beam_refuses_the_yaw(tmp_path, capsys):
    assert main(["compare", YAWING, "--quiet", "--out", str(tmp_path)]) == 2
    assert "motion.kind" in capsys.readouterr().err
