"""`flexdyn compare SYSTEM.toml --body NAME` (issue 21): two systems that differ only in one body's model, the
beam against the solid; against the single-body compare of the same body, and the bad inputs."""

import json

import pytest
from test_system_scene import EXAMPLES, write

from flexdyn.cli import main

EX1 = (EXAMPLES / "weng1992_ex1.toml").as_posix()

ONE_BLADE = f"""
[motion]
kind = "spinup"
omega = 6.0
spinup_time = 15.0

[time]
end = 0.3
step = 0.01

[integrator]
kind = "newmark"
beta = 0.25
gamma = 0.5

[[bodies]]
name = "blade"
model = "beam"
scene = "{EX1}"
set = ["solid.elements=6"]

[[joints]]
name = "root"
kind = "fixed"
parent = "ground"
child = "blade"
"""


@pytest.mark.slow
def test_system_compare_of_one_body_is_the_single_body_compare(tmp_path):
    """Example 1's blade on a fixed joint to the spinning ground, compared as a beam and as a solid (6 Hex2
    elements), 0-0.3 s: compare.json's peaks and differences equal `flexdyn compare weng1992_ex1.toml`'s (the
    single-body paths) to 1e-11 m (measured 2.9e-12 m on the solid's tip-v peak of 2.5e-4 m, the beam's to 1e-19 m:
    Newton's tolerance on the solid, the system on the Python loop), the beam on the solid's section on both."""
    assert main(["compare", write(tmp_path, ONE_BLADE), "--body", "blade", "--out", str(tmp_path / "system"),
                 "--quiet"]) == 0
    assert main(["compare", EX1, "--out", str(tmp_path / "single"), "--quiet", "--set", "solid.elements=6", "--set",
                 "time.end=0.3", "--set", "time.step=0.01", "--set", "integrator.tangent='fresh'"]) == 0
    system = json.loads((tmp_path / "system" / "compare.json").read_text())
    single = json.loads((tmp_path / "single" / "compare.json").read_text())
    assert system["body"] == "blade" and system["beam_section"] == single["beam_section"]
    assert system["solid"]["dofs"] == single["solid"]["dofs"] == 336
    for component in ("u", "v"):
        a, b = system["components"][f"blade.tip.{component}"], single["components"][f"tip.{component}"]
        for key in ("max_abs", "beam_peak", "solid_peak"):
            assert a[key] == pytest.approx(b[key], abs=1e-11, rel=0)
    assert system["components"]["blade.tip.v"]["solid_peak"] > 2e-4
    header = (tmp_path / "system" / "compare.csv").read_text().splitlines()[0]
    assert header.startswith("t,beam.blade.tip.u,") and (tmp_path / "system" / "solid" / "joints.csv").exists()


@pytest.mark.parametrize("extra, words", [([], "name it with --body"), (["--body", "hub"], "got 'hub'")])
def test_system_compare_needs_a_body_of_its_own(tmp_path, capsys, extra, words):
    assert main(["compare", write(tmp_path, ONE_BLADE), "--out", str(tmp_path / "o"), "--quiet", *extra]) == 2
    err = capsys.readouterr().err
    assert "--body" in err and words in err


def test_body_option_on_a_single_body_scene_is_exit_2(tmp_path, capsys):
    assert main(["compare", EX1, "--body", "blade", "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "--body" in capsys.readouterr().err
