"""flexdyn.study: ladders, errors against the extrapolated reference, observed orders."""

import json

import pytest

import flexdyn
from flexdyn.study import ladder_levels, study

EX1 = "examples/weng1992_ex1.toml"


def test_time_ladder_of_the_trapezoidal_rule_shows_order_two(tmp_path):
    """Example 1 on 6 modes for 10 s, dt 0.04 to 0.005: the second-order scheme's errors fall
    by 4 per halving (observed orders within 2 +- 0.3; the modes' own span error does not
    enter, the reference is the same span)."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=10.0", "time.step=0.02", "beam.modes=6"])
    result = study(scene, "beam", "time", workers=2, out=tmp_path)
    assert [r["dt"] for r in result.rows] == pytest.approx([0.04, 0.02, 0.01, 0.005])
    errors = [r["error"] for r in result.rows]
    assert errors == sorted(errors, reverse=True)
    assert all(abs(p - 2.0) < 0.3 for p in result.orders), result.orders
    header = (tmp_path / "study.csv").read_text().splitlines()[0]
    assert header == "level,dofs,dt,wall_s,newton_iterations,error"
    assert json.loads((tmp_path / "study.json").read_text())["orders"] == result.orders
    assert (tmp_path / "study.png").stat().st_size > 10_000


def test_space_ladders():
    scene = flexdyn.load_scene(EX1)
    assert [lv[0] for lv in ladder_levels(scene, "beam", "space")] == ["modes 4", "modes 8", "modes 16", "modes 32"]
    assert [lv[2] for lv in ladder_levels(scene, "solid", "space")][0] == ["solid.elements=10"]
    with pytest.raises(ValueError, match="unknown ladder"):
        ladder_levels(scene, "beam", "both")
