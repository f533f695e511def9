"""A reduced run from its saved file (flexdyn.models.reduced.store): the full solid is not built for it.

* the run from the file gives the history and summary of the run whose model is built from the full
  solid (the same arithmetic: equal to round-off; measured: bit-identical on Example 1);
* nothing assembles the full solid on a plain run but the a-posteriori error estimate (which evaluates
  the full solid's residual), and with the estimate off (past its size limit) nothing at all: the
  solid's constructor made to raise;
* a file of the previous layout is refused (exit 2 naming the file and ``flexdyn reduce``).
"""

import json

import numpy as np
import pytest

from flexdyn.cli import main
from flexdyn.models.reduced import estimate
from flexdyn.models.solid import SolidModel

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
    for key, value in built_summary["reduction"]["estimate"].items():
        if key == "probes":
            for name, errors in value.items():
                np.testing.assert_allclose(summary["reduction"]["estimate"][key][name], errors, rtol=1e-9)
        else:
            assert summary["reduction"]["estimate"][key] == pytest.approx(value, rel=1e-9), key


def test_only_the_error_estimate_builds_the_solid(saved, tmp_path, monkeypatch):
    made = []
    init = SolidModel.__init__

    def counted(self, *args, **kwargs):
        made.append(1)
        init(self, *args, **kwargs)

    monkeypatch.setattr(SolidModel, "__init__", counted)
    _, summary = _run(tmp_path, "read", "--set", f'reduced.file="{saved}"')
    assert len(made) == 1 and summary["reduction"]["estimate"]["samples"] > 0
    assert summary["reduction"]["full_solid"] == "built, first for SolidModel.evaluate_in_frame"  # the estimate's


def test_a_plain_run_without_the_estimate_assembles_no_solid(saved, tmp_path, monkeypatch):
    def refuse(self, *args, **kwargs):
        raise AssertionError("the full solid was built")

    monkeypatch.setattr(SolidModel, "__init__", refuse)
    monkeypatch.setattr(estimate, "LARGEST", 0)  # the estimate's residual is skipped past this many unknowns
    history, summary = _run(tmp_path, "read", "--set", f'reduced.file="{saved}"')
    assert summary["status"] == "ok" and summary["reduction"]["full_solid"] == "not built"
    assert summary["max_von_mises"] > 0 and history.shape[0] == summary["steps"] + 1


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
