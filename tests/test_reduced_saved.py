"""A reduced run from its saved file (flexdyn.models.reduced.store): the full solid is not built for it.

* the run from the file gives the history and summary of the run whose model is built from the full
  solid (the same arithmetic: equal to round-off; measured: bit-identical on Example 1);
* the error estimate's rows (flexdyn.models.reduced.probe_rows) are the full solid's Newton correction at
  the probes, to the accuracy of a solve with its tangent;
* nothing assembles the full solid on a plain run, its error estimate included: the solid's constructor
  made to raise; VTK frames build it and the summary says so;
* a file of the previous layout is refused (exit 2 naming the file and ``flexdyn reduce``);
* a large mesh's file (no dense recovery) gives the run its peak stress without the solid.
"""

import json

import numpy as np
import pytest

import flexdyn
from flexdyn.cli import main
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.reduced import ReducedModel
from flexdyn.models.reduced.probe_rows import ProbeRows, reference_tangent
from flexdyn.models.solid import SolidModel
from flexdyn.solvers.linear import factorize

EX1 = "examples/weng1992_ex1.toml"
SPAN = ["--set", "time.end=2", "--set", "time.step=0.02", "--set", "output.plot=false", "--set", "solid.elements=6"]


@pytest.fixture
def saved(tmp_path):
    path = tmp_path / "ex1.reduced.npz"
    assert main(["reduce", EX1, "--quiet", "--out", str(path), *SPAN[:4], *SPAN[-2:]]) == 0
    return path


def _run(tmp_path, name, *extra):
    out = tmp_path / name
    assert main(["run", EX1, "--model", "reduced", "--quiet", "--out", str(out), *SPAN, *extra]) == 0
    return np.loadtxt(out / "history.csv", delimiter=",", skiprows=1), json.loads((out / "summary.json").read_text())


def test_the_probe_rows_are_the_full_solids_corrections():
    """ProbeRows' ``Y^T R`` is the probes' part of the full solid's Newton correction ``P K^-1 R(Phi q, Phi v,
    Phi a)`` at random states, with gravity, a dead load and Rayleigh damping: to the accuracy of a solve with
    the tangent, whose condition number is 5e11 on this mesh (SuperLU's and LAPACK's solutions of the same system
    differ by 1.6e-5 of the probes' largest value; the rows agree to 4e-6)."""
    scene = flexdyn.load_scene(EX1, **{"solid.elements": 4, "loads.tip_force": [0.0, 1.0, 0.5], "reduced.speed": 0.0,
                                       "loads.frame": "inertial", "loads.gravity": [0.0, 0.0, -1.0],
                                       "damping.alpha": 0.3, "damping.beta": 1e-3, "reduced.modes": 4})
    model = ReducedModel.from_scene(scene, build_motion(scene))
    solid = model.solid
    assert solid.dead_load is not None and "gravity" in model.terms and solid.damping is not None
    rows, lu = ProbeRows.of(model), factorize(reference_tangent(model))
    rng = np.random.default_rng(3)
    for t in (2.0, 9.0):
        q, v, a = 0.1 * rng.standard_normal((3, model.ndof))
        full = solid.probe(lu.solve(solid.residual(t, model.expand(q), model.expand(v), model.expand(a)))).ravel()
        np.testing.assert_allclose(rows(model, t, q, v, a, (0.3, 1e-3)), full, rtol=0, atol=2e-5 * np.abs(full).max())


def test_a_run_from_the_file_is_the_run_built_from_the_solid(saved, tmp_path):
    built, built_summary = _run(tmp_path, "built")  # no default file in the test's cache: built in memory
    read, summary = _run(tmp_path, "read", "--set", f'reduced.file="{saved}"')
    assert built_summary["reduction"]["full_solid"] == "built" and summary["reduction"]["file"] == str(saved)
    np.testing.assert_allclose(read, built, rtol=0, atol=1e-12 * np.abs(built).max())
    for key in ("newton_iterations", "steps", "status"):
        assert summary[key] == built_summary[key], key
    for key in ("max_displacement", "max_von_mises"):
        assert summary[key] == pytest.approx(built_summary[key], rel=1e-12), key
    assert summary["max_von_mises_at"]["t"] == built_summary["max_von_mises_at"]["t"]
    np.testing.assert_allclose(summary["max_von_mises_at"]["position"], built_summary["max_von_mises_at"]["position"])
    # the estimate's rows are solves with the tangent (condition number 5e11: two solvers agree to 1.6e-5,
    # test_the_probe_rows_are_the_full_solids_corrections); the file's and the run's agree to 1.6e-6
    for key, value in built_summary["reduction"]["estimate"].items():
        if key == "probes":
            for name, errors in value.items():
                np.testing.assert_allclose(summary["reduction"]["estimate"][key][name], errors, rtol=2e-5)
        elif value is None:  # the field's norm: not evaluated on a scene with probes
            assert summary["reduction"]["estimate"][key] is None, key
        else:
            assert summary["reduction"]["estimate"][key] == pytest.approx(value, rel=2e-5), key


def test_a_plain_run_assembles_no_solid(saved, tmp_path, monkeypatch):
    """The run from the file, its error estimate included, with the solid's constructor made to raise."""
    def refuse(self, *args, **kwargs):
        raise AssertionError("the full solid was built")

    monkeypatch.setattr(SolidModel, "__init__", refuse)
    history, summary = _run(tmp_path, "read", "--set", f'reduced.file="{saved}"')
    assert summary["status"] == "ok" and summary["reduction"]["full_solid"] == "not built"
    assert summary["max_von_mises"] > 0 and history.shape[0] == summary["steps"] + 1
    estimate = summary["reduction"]["estimate"]
    assert estimate["samples"] > 0 and 0 < estimate["residual"] in estimate["probes"]["tip"]


def test_vtk_builds_the_solid_and_says_so(saved, tmp_path):
    _, summary = _run(tmp_path, "vtk", "--vtk", "--set", f'reduced.file="{saved}"')
    assert summary["reduction"]["full_solid"].startswith("built, first for SolidModel.vtk_geometry")
    assert (tmp_path / "vtk" / "solution.pvd").is_file()


def test_a_file_of_the_previous_layout_is_refused(saved, tmp_path, capsys):
    with np.load(saved) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(str(arrays.pop("meta")))
    meta["format"] = 3
    with open(saved, "wb") as f:
        np.savez(f, **arrays, meta=np.array(json.dumps(meta)))
    code = main(["run", EX1, "--model", "reduced", "--quiet", "--out", str(tmp_path / "o"), *SPAN,
                 "--set", f'reduced.file="{saved}"'])
    err = capsys.readouterr().err
    assert code == 2 and str(saved) in err and "format is 3" in err and "flexdyn reduce" in err


def test_a_large_meshs_file_needs_no_solid(tmp_path, monkeypatch):
    """Without the dense recovery (a large mesh: here forced) the file holds the recovery's moments and the
    recovered strain instead (format 5 on): the run builds neither the solid (its constructor made to raise) nor a
    factorization, and gives the built run's history and peak stress, its value, time and place."""
    from flexdyn.models.reduced import outputs

    monkeypatch.setattr(outputs, "DENSE", 0)
    path = tmp_path / "large.npz"
    assert main(["reduce", EX1, "--quiet", "--out", str(path), *SPAN[:4], *SPAN[-2:]]) == 0
    with np.load(path) as data:
        assert {"recovery_moments", "recovered_strain_linear", "expansion_gradients"} <= set(data.files)
        assert "solid_recovery" not in data.files
    built, built_summary = _run(tmp_path, "built")

    def refuse(self, *args, **kwargs):
        raise AssertionError("the full solid was built")

    monkeypatch.setattr(SolidModel, "__init__", refuse)
    read, summary = _run(tmp_path, "read", "--set", f'reduced.file="{path}"')
    assert summary["reduction"]["full_solid"] == "not built"
    np.testing.assert_allclose(read, built, rtol=0, atol=1e-12 * np.abs(built).max())
    assert summary["max_von_mises"] == pytest.approx(built_summary["max_von_mises"], rel=1e-12)
    assert summary["max_von_mises_at"]["t"] == built_summary["max_von_mises_at"]["t"]
    np.testing.assert_allclose(summary["max_von_mises_at"]["position"], built_summary["max_von_mises_at"]["position"])
