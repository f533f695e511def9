"""The planar beam path refuses, naming the key and the path that can, every driver out of its plane."""

from pathlib import Path

import numpy as np
import pytest

from flexdyn.cli import main
from flexdyn.errors import SceneError
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.scene import load_scene

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")


@pytest.mark.parametrize("overrides, key", [
    (["motion.axis=[1.0, 0.0, 0.0]"], "motion.axis"),
    (["motion.kind=precession", "motion.precession_axis=[0.0, 1.0, 0.0]"], "motion.kind"),
    (["motion.kind=slew", "motion.slew_axis=[0.0, 1.0, 0.0]"], "motion.slew_axis"),
    (["loads.gravity=[0.0, 0.0, -9.81]"], "loads.gravity"),
    (["loads.tip_force=[0.0, 0.0, 1.0]"], "loads.tip_force"),
    (["loads.line_load=[0.0, 1.0, 1.0]"], "loads.line_load"),
    (["loads.tip_force=[0.0, 1.0]", "loads.frame=inertial"], "loads.frame"),
    (["loads.traction={tip = [0.0, 1.0, 0.0]}"], "loads.traction"),
    (["motion.base_acceleration=[0.0, 0.0, 1.0]"], "motion.base_acceleration"),
    (["base.kind=harmonic", "base.amplitude=[0.0, 0.0, 0.01]", "base.frequency=[0.0, 0.0, 1.0]"],
     "base.amplitude"),
])
def test_beam_refuses_what_is_not_planar(overrides, key):
    scene = load_scene(EX1, overrides)
    with pytest.raises(SceneError) as error:
        build_model(scene, "beam", build_motion(scene))
    assert error.value.key == key and "--model solid" in error.value.message


def test_gravity_along_the_spin_axis_exits_2_instead_of_a_silent_zero(tmp_path, capsys):
    """The bug of issue 12: gravity along Z gave zero deflection, status ok, "gravity" among the terms."""
    code = main(["run", EX1, "--out", str(tmp_path), "--set", "time.end=0.05", "--set",
                 "loads.gravity=[0.0, 0.0, -9.81]"])
    err = capsys.readouterr().err
    assert code == 2 and "loads.gravity" in err and "--model solid" in err
    assert not (tmp_path / "history.csv").exists()


def test_in_plane_drivers_still_run_and_a_minus_z_spin_mirrors_the_plus_z_one():
    """A spin about -z is the +z spin seen in a mirror (y -> -y): the same u, the opposite v."""
    plus = load_scene(EX1, ["time.end=0.5", "motion.spinup_time=1.0", "loads.gravity=[0.0, -9.81, 0.0]",
                            "loads.tip_force=[0.0, 0.01, 0.0]"])
    minus = plus.replace("motion.axis=[0.0, 0.0, -1.0]", "loads.gravity=[0.0, 9.81, 0.0]",
                         "loads.tip_force=[0.0, -0.01, 0.0]")
    from flexdyn.analysis.simulate import run

    a, b = run(plus), run(minus)
    assert "gravity" in a.summary["terms"] and "applied_load" in a.summary["terms"]
    tip_a, tip_b = a.probes["tip"], b.probes["tip"]
    assert np.abs(tip_a[-1, 1]) > 1e-3
    np.testing.assert_allclose(tip_b[:, 0], tip_a[:, 0], atol=1e-12)
    np.testing.assert_allclose(tip_b[:, 1], -tip_a[:, 1], atol=1e-12)


def test_beam_refuses_a_base_table_along_z_and_takes_one_in_plane(tmp_path):
    t = np.linspace(0.0, 1.0, 11)
    for name, z in (("plane.csv", 0 * t), ("lift.csv", 0.01 * t * t)):
        np.savetxt(tmp_path / name, np.column_stack([t, 0 * t, 0.01 * t * t, z]), delimiter=",",
                   header="t,X,Y,Z", comments="")
    scene = load_scene(EX1, ["base.kind=table", f"base.table='{tmp_path / 'plane.csv'}'"])
    assert "base_translation" in build_model(scene, "beam", build_motion(scene)).terms
    scene = scene.replace(f"base.table='{tmp_path / 'lift.csv'}'")
    with pytest.raises(SceneError) as error:
        build_model(scene, "beam", build_motion(scene))
    assert error.value.key == "base.table"
