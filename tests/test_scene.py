"""Tests of flexdyn.scene: declaration, validation, overrides and documentation."""

import json
import os
import pickle

import pytest

from flexdyn.errors import SceneError
from flexdyn.scene import PARAMETERS, load_scene, reference_markdown, scene_from_dict

# Minimal valid scene: dotted key -> TOML literal.
MINIMAL = {
    "material.density": "2700",
    "material.young": "7e10",
    "material.poisson": "0.3",
    "body.length": "10",
    "body.area": "1e-3",
    "body.inertia": "1e-7",
    "time.end": "1",
    "time.step": "0.01",
}


def write_scene(folder, changes=None, name="scene.toml"):
    """Write MINIMAL with ``changes`` (TOML literals; None removes a key) and return the path."""
    entries = {**MINIMAL, **(changes or {})}
    tables = {}
    for key, literal in entries.items():
        if literal is not None:
            table, _, field = key.rpartition(".")
            tables.setdefault(table, []).append(f"{field} = {literal}")
    text = "\n".join(tables.pop("", []))
    text += "".join(f"\n[{table}]\n" + "\n".join(lines) + "\n" for table, lines in tables.items())
    path = folder / name
    path.write_text(text)
    return path


def scene_error(path, **overrides):
    """Load ``path`` expecting a SceneError; return it."""
    with pytest.raises(SceneError) as info:
        load_scene(path, **overrides)
    return info.value


def test_minimal_scene_and_defaults(tmp_path):
    path = write_scene(tmp_path)
    scene = load_scene(path)
    assert scene.source == str(path)
    assert scene.base_dir == str(tmp_path)
    assert scene.material.density == 2700.0 and isinstance(scene.material.density, float)
    assert scene.body.length == 10.0 and isinstance(scene.body.length, float)
    assert scene.time.end == 1.0 and isinstance(scene.time.end, float)
    assert scene.title == ""
    assert scene.material.shear is None
    assert scene.body.shear_coefficient == pytest.approx(5 / 6)
    assert scene.body.root_radius == 0.0
    assert scene.body.pointing == "outward"
    assert (scene.supports.root, scene.supports.tip) == ("clamped", "free")
    assert (scene.motion.kind, scene.motion.omega, scene.motion.spinup_time) == ("spinup", 0.0, 15.0)
    assert scene.motion.table == ""
    assert (scene.initial.shape, scene.initial.amplitude) == ("none", 0.0)
    assert scene.integrator.kind == "hht"
    assert scene.integrator.alpha == 0.05
    assert scene.integrator.max_iterations == 10
    assert scene.terms.strain == "green"
    assert scene.terms.drop == ()
    assert scene.loads.tip_force == (0.0, 0.0)
    assert scene.limits.max_displacement is None
    assert scene.max_displacement == 10.0
    assert (scene.output.every, scene.output.plot, scene.output.vtk_every) == (1, True, 0)
    assert (scene.beam.basis, scene.beam.elements, scene.beam.modes, scene.beam.quadrature) == ("fe", 8, 6, 0)
    assert scene.probes == {"tip": 10.0}


def test_shear_modulus_from_poisson(tmp_path):
    scene = load_scene(write_scene(tmp_path))
    assert scene.poisson == 0.3
    assert scene.shear_modulus == pytest.approx(7e10 / 2.6)


def test_poisson_from_shear(tmp_path):
    path = write_scene(tmp_path, {"material.poisson": None, "material.shear": "2.5e10"})
    scene = load_scene(path)
    assert scene.poisson == pytest.approx(0.4)
    assert scene.shear_modulus == 2.5e10


def test_an_override_of_poisson_replaces_the_files_shear(tmp_path):
    """``--set material.poisson=0.49`` on a scene that gives material.shear states the material by nu:
    G = E / (2 (1 + nu)); and the other way round.  Overriding both is still an error."""
    path = write_scene(tmp_path, {"material.poisson": None, "material.shear": "2.5e10"})
    scene = load_scene(path, overrides=["material.poisson=0.49"])
    assert scene.material.shear is None and scene.shear_modulus == pytest.approx(7e10 / 2.98, rel=1e-15)
    assert load_scene(write_scene(tmp_path), overrides=["material.shear=2.5e10"]).poisson == pytest.approx(0.4)
    with pytest.raises(SceneError, match="both are given"):
        load_scene(path, overrides=["material.poisson=0.49", "material.shear=2e10"])


@pytest.mark.parametrize("changes, fragment", [
    ({"material.shear": "2.5e10"}, "(both are given)"),
    ({"material.poisson": None}, "give exactly one"),
])
def test_shear_and_poisson_exactly_one(tmp_path, changes, fragment):
    path = write_scene(tmp_path, changes)
    message = str(scene_error(path))
    assert str(path) in message
    assert "material.shear" in message and "material.poisson" in message and fragment in message


def test_shear_implying_bad_poisson(tmp_path):
    path = write_scene(tmp_path, {"material.poisson": None, "material.shear": "1e10"})
    error = scene_error(path)
    assert error.key == "material.shear"
    assert "= 2.5, which must be in (-1, 0.5)" in str(error)


def test_missing_file(tmp_path):
    error = scene_error(tmp_path / "nope.toml")
    assert str(error) == f"{tmp_path / 'nope.toml'}: no such scene file"


def test_malformed_toml(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[material]\ndensity = \n")
    message = str(scene_error(path))
    assert message.startswith(f"{path}: invalid TOML:")
    assert "line 2" in message


@pytest.mark.parametrize("changes, key, expected", [
    ({"material.densty": "1"}, "material.densty", "unknown parameter; did you mean 'material.density'?"),
    ({"materal.density": "1"}, "materal", "unknown parameter; did you mean 'material'?"),
    ({"material.density": '"abc"'}, "material.density", "expected a number (float), got str 'abc'"),
    ({"material.density": "true"}, "material.density", "expected a number (float), got bool True"),
    ({"material.density": "nan"}, "material.density", "must be finite, got nan"),
    ({"beam.elements": "2.5"}, "beam.elements", "expected an integer (int), got float 2.5"),
    ({"output.plot": "1"}, "output.plot", "expected a boolean (true or false), got int 1"),
    ({"body.length": "-3"}, "body.length", "must be > 0, got -3.0"),
    ({"integrator.alpha": "0.5"}, "integrator.alpha", "must be in [0, 0.333333], got 0.5"),
    ({"integrator.max_iterations": "0"}, "integrator.max_iterations", "must be in [1, 1000], got 0"),
    ({"supports.root": '"glued"'}, "supports.root", "'glued' is not one of: clamped, pinned, free"),
    ({"time.step": None}, "time.step", "missing required parameter (Time step [s])"),
    ({"supports.root": '"free"'}, "supports", "supports.root and supports.tip cannot both be 'free'"),
    ({"terms.drop": '["coriolis", "coriolsi"]'}, "terms.drop",
     "'coriolsi' is not one of: relative_inertia, coriolis, centrifugal_r0"),
    ({"loads.tip_force": "[1.0]"}, "loads.tip_force",
     "expected a list of numbers with 2 or 3 entries, got list [1.0]"),
])
def test_value_errors_name_file_key_and_expectation(tmp_path, changes, key, expected):
    path = write_scene(tmp_path, changes)
    error = scene_error(path)
    assert (error.source, error.key) == (str(path), key)
    assert str(error).startswith(f"{path}: {key}: ")
    assert expected in error.message


def test_section_must_be_a_table(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text('material = 3\n')
    assert str(scene_error(path)) == f"{path}: material: expected a table, got int 3"


def test_terms_drop_is_a_tuple(tmp_path):
    scene = load_scene(write_scene(tmp_path, {"terms.drop": '["coriolis", "shear"]'}))
    assert scene.terms.drop == ("coriolis", "shear")


def test_string_overrides_parse_toml(tmp_path):
    path = write_scene(tmp_path)
    scene = load_scene(path, ["time.end=30", "integrator.kind=generalized-alpha", "output.plot=false",
                              'title="a b"', "terms.drop=['coriolis']"])
    assert scene.time.end == 30.0 and isinstance(scene.time.end, float)
    assert scene.integrator.kind == "generalized-alpha"
    assert scene.output.plot is False
    assert scene.title == "a b"
    assert scene.terms.drop == ("coriolis",)


def test_keyword_overrides(tmp_path):
    scene = load_scene(write_scene(tmp_path), ["time.end=30"], time__end=40.0, motion__omega=-2)
    assert scene.time.end == 40.0
    assert scene.motion.omega == -2.0


def test_override_errors(tmp_path):
    path = write_scene(tmp_path)
    error = scene_error(path, overrides=["time.ned=3"])
    assert (error.source, error.key) == (str(path), "time.ned")
    assert "did you mean 'time.end'" in error.message and "override" in error.message
    error = scene_error(path, time__end="abc")
    assert error.key == "time.end"
    assert error.message == "expected a number (float), got str 'abc' (value from override)"
    error = scene_error(path, overrides=["motion.table=a/b.csv"])
    assert error.key == "motion.table" and "not TOML and not a bare word" in error.message
    assert "KEY=VALUE" in scene_error(path, overrides=["time.end"]).message


def test_override_can_unset_with_none(tmp_path):
    scene = load_scene(write_scene(tmp_path), material__poisson=None, material__shear=2.5e10)
    assert scene.poisson == pytest.approx(0.4)


def test_probes_in_declaration_order(tmp_path):
    path = write_scene(tmp_path, {"probes.mid.s": "5", "probes.root.s": "0"})
    assert load_scene(path).probes == {"mid": 5.0, "root": 0.0}


def test_probe_outside_body(tmp_path):
    path = write_scene(tmp_path, {"probes.tip.s": "12"})
    error = scene_error(path)
    assert str(error) == f"{path}: probes.tip.s: probe 'tip' at s = 12.0 m lies outside the body (0 to 10.0 m)"


@pytest.mark.parametrize("changes, key, expected", [
    ({"probes.mid.x": "1"}, "probes.mid.x", "unknown probe parameter"),
    ({'probes."2nd".s': "1"}, "probes.2nd", "invalid probe name '2nd'"),
    ({"probes.tip.s": "-1"}, "probes.tip.s", "must be >= 0, got -1.0"),
])
def test_probe_errors(tmp_path, changes, key, expected):
    error = scene_error(write_scene(tmp_path, changes))
    assert error.key == key and expected in error.message


def test_probe_overrides(tmp_path):
    path = write_scene(tmp_path)
    assert load_scene(path, ["probes.tip.s=5"]).probes == {"tip": 5.0}
    assert load_scene(path, ["probes.root.s=0"]).probes == {"tip": 10.0, "root": 0.0}
    path = write_scene(tmp_path, {"probes.mid.s": "5"})
    assert load_scene(path, probes__mid__s=2).probes == {"mid": 2.0}


def test_motion_table_resolves_against_scene_folder(tmp_path, monkeypatch):
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "omega.csv").write_text("t,omega\n0,0\n1,2\n")
    path = write_scene(tmp_path, {"motion.kind": '"table"', "motion.table": '"data/omega.csv"'})
    monkeypatch.chdir(tmp_path / "data")
    assert load_scene(path).motion.table == str(tmp_path / "data" / "omega.csv")


def test_motion_table_errors(tmp_path):
    path = write_scene(tmp_path, {"motion.kind": '"table"'})
    error = scene_error(path)
    assert error.key == "motion.table" and "required when motion.kind = 'table'" in error.message
    error = scene_error(write_scene(tmp_path, {"motion.kind": '"table"', "motion.table": '"missing.csv"'}))
    assert str(error) == f"{tmp_path / 'scene.toml'}: motion.table: no such file: {tmp_path / 'missing.csv'}"


def test_replace_returns_new_validated_scene(tmp_path):
    scene = load_scene(write_scene(tmp_path), time__end=5.0)
    shorter = scene.replace("integrator.kind=newmark", body__length=4.0)
    assert (shorter.body.length, shorter.integrator.kind, shorter.time.end) == (4.0, "newmark", 5.0)
    assert shorter.probes == {"tip": 4.0} and shorter.max_displacement == 4.0
    assert scene.body.length == 10.0
    with pytest.raises(SceneError, match="body.length: must be > 0"):
        scene.replace(**{"body.length": 0})


def test_scene_is_read_only(tmp_path):
    scene = load_scene(write_scene(tmp_path))
    with pytest.raises(AttributeError):
        scene.body.length = 3.0
    with pytest.raises(AttributeError):
        scene.title = "x"


def test_to_dict_is_complete_and_round_trips(tmp_path):
    scene = load_scene(write_scene(tmp_path, {"terms.drop": '["shear"]'}))
    data = scene.to_dict()
    declared = {p.key for p in PARAMETERS if p.section != "probes"}
    flat = set()
    for section, table in data.items():
        if section != "probes":
            flat |= {f"{section}.{key}" for key in table} if isinstance(table, dict) else {section}
    assert flat == declared
    assert data["probes"] == {"tip": {"s": 10.0}}
    assert data["terms"]["drop"] == ["shear"]
    again = scene_from_dict(json.loads(json.dumps(data)))
    assert again.to_dict() == data
    assert again.source == "<dict>" and again.base_dir == os.path.abspath(".")


def test_scene_pickles(tmp_path):
    scene = load_scene(write_scene(tmp_path))
    assert pickle.loads(pickle.dumps(scene)).to_dict() == scene.to_dict()


def test_scene_from_dict_errors_name_source():
    with pytest.raises(SceneError) as info:
        scene_from_dict({"material": {"density": 1.0}}, source="sweep")
    assert str(info.value).startswith("sweep: material.young: missing required parameter")


def test_scene_error_format():
    assert str(SceneError("bad", source="a.toml", key="time.end")) == "a.toml: time.end: bad"
    assert str(SceneError("bad", source="a.toml")) == "a.toml: bad"
    assert str(SceneError("bad")) == "bad"


def test_reference_markdown_mentions_every_key():
    text = reference_markdown()
    for param in PARAMETERS:
        assert f"| `{param.key}` |" in text
    assert "## `[integrator]`" in text
    assert "one of `newmark`, `hht`, `generalized-alpha`" in text
