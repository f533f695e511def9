"""flexdyn.compare: both paths on one time base, the files, and the numbers they report."""

import json

import numpy as np
import pytest

import flexdyn
from flexdyn.analysis.compare import compare

EX1 = "examples/weng1992_ex1.toml"


def test_compare_example1_short(tmp_path):
    """Example 1 for 3 s on 8 hex2 elements: the solid trails the beam by a few percent
    (the sliding clamp's -1.6 % at 10 elements, benchmarks/RESULTS.md), and compare.json's
    figures are the largest differences of the two histories."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=3.0", "time.step=0.02", "solid.elements=8"])
    result = compare(scene, out=tmp_path)
    diff = np.abs(result.beam["tip"][:, 1] - result.solid["tip"][:, 1]).max()
    facts = json.loads((tmp_path / "compare.json").read_text())
    assert facts["components"]["tip.v"]["max_abs"] == pytest.approx(diff, rel=1e-12)
    assert 0.0 < facts["components"]["tip.v"]["rel_peak"] < 0.05
    assert facts["beam"]["status"] == facts["solid"]["status"] == "ok"
    assert facts["beam"]["dofs"] == 24 and facts["solid"]["dofs"] > 100
    header = (tmp_path / "compare.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["t", "beam.tip.u", "beam.tip.v", "beam.tip.w"] and "solid.tip.v" in header
    assert (tmp_path / "compare.png").stat().st_size > 10_000
    assert (tmp_path / "beam" / "history.csv").exists() and (tmp_path / "solid" / "history.csv").exists()
