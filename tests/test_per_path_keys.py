"""Per-path keys: one scene for two paths, and never an input dropped silently (flexdyn.scene.ledger).

- A solid meshed from a file (examples/twisted_blade.toml) takes the beam3d path's ``[section]`` and
  ``body.reference_line`` as its geometry told the beam's way: no error, listed under ``unused``; on a
  generated mesh they stay exit 2 (the solid would mesh the square of ``body.area``, not that section).
- ``compare --models A,B`` (:func:`flexdyn.scene.ledger.path_scene`) runs each path without the keys
  only the other reads; a key neither reads is exit 2 naming it.
"""

from pathlib import Path

import pytest

from flexdyn.cli import main
from flexdyn.errors import SceneError
from flexdyn.scene import ledger, load_scene

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TWISTED, EX1 = EXAMPLES / "twisted_blade.toml", EXAMPLES / "weng1992_ex1.toml"
BEAM3D_ONLY = ("body.reference_line", "section.shape", "section.width", "section.height")
SECTION = ["section.ei_flap=2.0e5", "section.ei_lag=2.0e5"]  # typed-in section numbers: the beam3d path's


@pytest.mark.parametrize("model", ["solid", "reduced", "rigid"])
def test_a_mesh_file_takes_the_beam3d_description_of_its_geometry(model):
    scene = load_scene(TWISTED)
    if model == "rigid":  # the rigid path moves by itself: no prescribed spin
        scene = scene.replace(**{"motion.kind": "none", "motion.omega": None, "motion.spinup_time": None})
    ledger.check(scene, model)
    assert set(BEAM3D_ONLY) <= set(ledger.unused(scene, model))


def test_the_beam3d_path_takes_the_plate_and_lists_the_mesh_unused():
    scene = load_scene(TWISTED)
    ledger.check(scene, "beam3d")
    assert ledger.unused(scene, "beam3d") == ["solid.element", "solid.mesh"]


@pytest.mark.parametrize("model", ["solid", "beam"])
def test_a_run_still_refuses_a_section_it_would_drop(model):
    scene = load_scene(EX1, SECTION)  # a generated mesh: [section] would be dropped on the solid
    with pytest.raises(SceneError, match="not read by --model") as error:
        ledger.check(scene, model)
    assert error.value.key == "section.ei_lag" and "--model beam3d" in error.value.message


def test_each_compared_path_runs_on_the_keys_it_reads():
    scene = load_scene(EX1, SECTION)
    solid = ledger.path_scene(scene, "solid", ("beam3d", "solid"))
    ledger.check(solid, "solid")
    assert not any(key.startswith("section.") for key in solid.given) and solid.section.ei_flap is None
    assert ledger.path_scene(scene, "beam3d", ("beam3d", "solid")) is scene  # it reads them all


def test_a_key_no_compared_path_reads_is_exit_2(tmp_path, capsys):
    scene = load_scene(EX1, ["hub.inertia=5.0"])  # the torque-driven hub's
    with pytest.raises(SceneError, match="not read by --model beam3d or --model solid") as error:
        ledger.path_scene(scene, "solid", ("beam3d", "solid"))
    assert error.value.key == "hub.inertia"
    assert main(["compare", str(EX1), "--models", "beam3d,solid", "--set", "hub.inertia=5.0", "--quiet",
                 "--out", str(tmp_path)]) == 2
    assert "hub.inertia" in capsys.readouterr().err
