"""flexdyn.study: ladders, errors against the extrapolated or a given reference, observed orders."""

import json

import numpy as np
import pytest

import flexdyn
from flexdyn.errors import SceneError
from flexdyn.analysis.ladders import ladder_levels
from flexdyn.analysis.study import read_reference, study

EX1 = "examples/weng1992_ex1.toml"
#: Fresh tangents: the orders are measured down to 1e-7 m, where the kept factors' solves (each step to
#: integrator.tolerance, 1e-10 m, not to round-off) add up over the 16,000 steps of the finest run.
SHORT = ["time.end=10.0", "time.step=0.02", "beam.modes=6", 'integrator.tangent="fresh"']


def test_time_ladder_of_the_trapezoidal_rule_shows_order_two(tmp_path):
    """Example 1 on 6 modes for 10 s, dt 0.01 to 0.00125: the second-order scheme's errors fall by 4 per
    halving.  The ladder sits in the asymptotic range: the spin-up's load is smooth (Eq. 68), and the
    motion it drives, mostly the first bending mode (3.8 rad/s), has w h <= 0.038, where the trapezoidal
    rule's next phase-error term, 0.15 (w h)^2 of its leading one, is 2e-4; the second mode (24 rad/s)
    has w h <= 0.24.  Measured orders 1.991, 1.993, 1.993 (the last two equal by construction: the
    reference is extrapolated with the order the three finest levels show).  The old ladder, dt 0.04 to
    0.005, takes the second mode to w h = 0.95 and measured 1.99, 1.95, 1.95."""
    scene = flexdyn.load_scene(EX1, overrides=[*SHORT, "study.steps=[0.01, 0.005, 0.0025, 0.00125]"])
    result = study(scene, "beam", "time", workers=2, out=tmp_path)
    assert [r["dt"] for r in result.rows] == pytest.approx([0.01, 0.005, 0.0025, 0.00125])
    errors = [r["error"] for r in result.rows]
    assert errors == sorted(errors, reverse=True)
    assert all(abs(p - 2.0) < 0.015 for p in result.orders["time"]), result.orders
    header = (tmp_path / "study.csv").read_text().splitlines()[0]
    assert header == "series,level,dofs,dt,wall_s,newton_iterations,status,error"
    assert json.loads((tmp_path / "study.json").read_text())["orders"] == result.orders
    assert (tmp_path / "study.png").stat().st_size > 10_000
    t, v = read_reference(tmp_path / "reference.csv", "tip", "v")
    assert t[-1] == pytest.approx(10.0) and np.abs(v).max() > 0.1


def test_each_integrator_is_second_order_against_a_run_at_a_sixteenth_of_the_step(tmp_path):
    """The integrator ladder (Newmark's trapezoidal rule, HHT alpha 0.05, generalized-alpha
    rho_inf 0.9; dt 0.04 to 0.005) against a reference history the user gives: a trapezoidal
    run at dt 0.04/64 written to CSV, whose own time error is about 64^2 = 4096 times below the
    coarsest level's (7e-8 m). Every integrator's errors fall by 4 per halving (measured orders
    1.96 to 2.01). Each integrator's own Richardson extrapolation (observed order 1.95) lands
    within 3.2e-7 m of that run: a tenth of the finest level's error bounds it."""
    scene = flexdyn.load_scene(EX1, overrides=SHORT)
    flexdyn.run(scene.replace("time.step=0.000625", "output.plot=false"), out=tmp_path / "fine", progress=False)
    given = study(scene, "beam", "integrator", reference=tmp_path / "fine" / "history.csv", workers=2)
    own = study(scene, "beam", "integrator", workers=2)
    assert list(given.orders) == ["newmark", "hht", "generalized-alpha"]
    for kind, orders in given.orders.items():
        assert len(orders) == 3 and all(abs(p - 2.0) < 0.05 for p in orders), (kind, orders)  # 1.96 to 2.01
        finest = [r["error"] for r in given.rows if r["series"] == kind][-1]
        gap = np.abs(given.targets[kind][1] - own.targets[kind][1]).max()
        assert gap < 0.1 * finest, (kind, gap, finest)


def test_ladders_from_the_study_table_and_their_levels():
    scene = flexdyn.load_scene(EX1)
    assert [lv.label for lv in ladder_levels(scene, "beam", "space")] == ["modes 4", "modes 8", "modes 16", "modes 32"]
    assert ladder_levels(scene, "solid", "space")[0].overrides == ("solid.elements=10",)
    assert [lv.label for lv in ladder_levels(scene, "solid", "section")] == [
        "section_elements 1", "section_elements 2", "section_elements 4", "section_elements 8"]
    chosen = scene.replace("study.ladder=element", 'study.elements=["tetp2", "hex2"]')
    levels = ladder_levels(chosen, "solid")
    assert [lv.label for lv in levels] == ["tetp2", "hex2"] and levels[0].h is None
    assert [lv.dt for lv in ladder_levels(scene.replace("study.steps=[0.05, 0.01]"), "beam")] == [0.05, 0.01]
    levels = ladder_levels(scene.replace("study.levels=3", "study.integrators=['hht']"), "beam", "integrator")
    assert [lv.series for lv in levels] == ["hht"] * 3 and levels[0].overrides[0] == 'integrator.kind="hht"'
    counts = ladder_levels(scene.replace("study.counts=[3, 5]"), "beam", "space")
    assert [lv.h for lv in counts] == [1 / 3, 1 / 5]
    with pytest.raises(SceneError, match="study.ladder: the element ladder refines the solid path"):
        ladder_levels(scene, "beam", "element")


def test_element_ladder_on_the_solid_measures_against_the_last_element(tmp_path):
    """Hex2 (27 nodes) and the serendipity Hex20 on 4 elements for 0.6 s: the last level is the
    reference (no error of its own), the other's error is a small fraction of the motion."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=0.6", "time.step=0.02", "solid.elements=4"])
    result = study(scene.replace('study.elements=["hexs2", "hex2"]'), "solid", "element", workers=2, out=tmp_path)
    (hexs2, hex2), peak = result.rows, np.abs(result.targets["element"][1]).max()
    assert hex2["error"] is None and result.reference["element"] == "the last level (hex2)"
    assert 0 < hexs2["error"] < 0.05 * peak and hexs2["dofs"] < hex2["dofs"]
    assert result.orders["element"] == [None]
    assert (tmp_path / "study.csv").read_text().splitlines()[2].endswith(",ok,")


@pytest.mark.parametrize("override, key, message", [
    ("study.ladder=bogus", "study.ladder", "not one of"),
    ("study.steps=[0.01, -0.02]", "study.steps", "every entry must be > 0"),
    ("study.counts=[2.5]", "study.counts", "a list of integers"),
    ("study.levels=2", "study.levels", ">= 3"),
    ("study.probe=nope", "study.probe", "no probe 'nope'"),
    ("study.reference=missing.csv", "study.reference", "no such file"),
    ("study.elements=['hex3']", "study.elements", "not one of"),
])
def test_study_table_errors_name_file_and_key(override, key, message):
    with pytest.raises(SceneError, match=message) as info:
        flexdyn.load_scene(EX1, overrides=[override])
    assert info.value.key == key and info.value.source == EX1


def test_reference_file_errors(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,a,b\n0,1,2\n")
    with pytest.raises(SceneError, match="expected a header with t and tip.v"):
        read_reference(bad, "tip", "v")
    short = tmp_path / "short.csv"
    short.write_text("t,tip.v\n0,0\n1,0.1\n")
    scene = flexdyn.load_scene(EX1, overrides=["time.end=2.0", "study.levels=3"])
    with pytest.raises(SceneError, match="reference history spans t = 0 to 1 s"):
        study(scene, "beam", reference=short, workers=1)
