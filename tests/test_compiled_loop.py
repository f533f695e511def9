"""The compiled time loop (flexdyn.solvers.compiled, flexdyn.solvers.blocks) against the Python loop.

The Python loop (``run(..., compiled=False)``: flexdyn.solvers.integrator with
flexdyn.solvers.newton) is the readable oracle, itself verified in
test_integrator.py and test_avf.py; the compiled loop must give the same
history to round-off, the same counts, and on its failure paths (step halving,
a step that fails after all halvings, a solution that grows past the bound) the
same outcome and message.
"""

import numpy as np
import pytest

import flexdyn
from flexdyn.io.history import HistoryWriter

from helpers import assert_same_runs, on_both_loops

SCENE = "examples/weng1992_ex1.toml"


#: Example 1 on 10 ms steps with a fresh tangent every iteration (Newton's method), unless a test says otherwise.
FRESH = ["output.plot=false", "time.step=0.01", 'integrator.tangent="fresh"']


def both(overrides, out=None):
    """The runs of Example 1 (:data:`FRESH`) with ``overrides`` on the compiled loop and on the Python loop."""
    return on_both_loops(flexdyn.load_scene(SCENE, overrides=[*FRESH, *overrides]), out=out)


def assert_same(compiled, python):
    """:func:`assert_same_runs`, the same peak stress (the compiled loop's run bounds each block's rows
    first) and the same linear solver's counts (the compiled loop's own LU is counted into them)."""
    assert_same_runs(compiled, python, 1e-12)  # m
    counts = ("name", "factorizations", "solves", "iterations", "refreshes")
    assert {k: compiled.summary["linear_solver"][k] for k in counts} == {k: python.summary["linear_solver"][k]
                                                                         for k in counts}
    assert compiled.summary["linear_solver"]["compiled_solves"] > 0
    peak, at = (python.summary[k] for k in ("max_von_mises", "max_von_mises_at"))
    assert compiled.summary["max_von_mises"] == pytest.approx(peak, rel=1e-12)
    assert compiled.summary["max_von_mises_at"] == at


@pytest.mark.parametrize("kind", ["newmark", "hht", "generalized-alpha", "energy"])
def test_example1_same_history(kind):
    """The first 3 s of the spin-up (omega and omega' both varying) with each integrator."""
    compiled, python = both(["time.end=3.0", f'integrator.kind="{kind}"'])
    assert compiled.summary["status"] == "ok" and compiled.summary["steps"] == 300
    assert_same(compiled, python)


@pytest.mark.parametrize("kind", ["newmark", "energy"])
def test_kept_tangent_same_history(kind):
    """integrator.tangent = "kept" (modified Newton, the iterations on kept factors evaluating the
    residual alone): the compiled loop keeps and renews the factors as the Python loop's Tangent does
    (the same iterations and factorizations, far fewer of them than iterations)."""
    compiled, python = both(["time.end=3.0", f'integrator.kind="{kind}"', 'integrator.tangent="kept"'])
    assert compiled.summary["factorizations"] < compiled.summary["newton_iterations"] / 10
    assert_same(compiled, python)


@pytest.mark.parametrize("every", [1, 3])
def test_kept_tangent_step_halving_same_history(every, tmp_path):
    """Kept factors on 50 ms steps with two Newton iterations allowed: a failed step is tried again with
    fresh tangents, then halved (by the Python path), and the compiled loop resumes with the factors the
    Python path kept; also on a run that fails after all halvings."""
    compiled, python = both(["time.end=4.0", "time.step=0.05", "integrator.max_iterations=2",
                             'integrator.tangent="kept"', f"output.every={every}"], out=tmp_path)
    assert compiled.summary["status"] == "ok" and compiled.summary["step_reductions"] > 10
    assert_same(compiled, python)
    # fails after 19 steps (Newton's stop needs a measured rate: two iterations at least)
    compiled, python = both(["time.end=4.0", "time.step=0.1", "integrator.max_iterations=2",
                             "integrator.max_reductions=1", 'integrator.tangent="kept"'])
    assert compiled.summary["status"] == "failed" and compiled.summary["steps"] > 10
    assert_same(compiled, python)


def test_constant_spin_and_output_every():
    """ConstantSpin's compiled rate, a shortened last step, and output.every thinning the history."""
    compiled, python = both(['motion.kind="constant"', "motion.omega=4.0", "time.end=1.005", "output.every=7",
                             'initial.shape="cantilever"', "initial.amplitude=0.1"])
    assert compiled.summary["steps"] == 101 and compiled.t.size == 1 + 101 // 7
    assert_same(compiled, python)


def test_frame_loads_same_history():
    """Gravity and a base acceleration (turned into the spinning frame by the compiled attitude)."""
    compiled, python = both(["time.end=2.0", "loads.gravity=[3.0,-9.81,0.0]", "motion.base_acceleration=[1.0,2.0,0.0]"])
    assert {"gravity", "base_translation"} <= set(compiled.summary["terms"])
    assert_same(compiled, python)


@pytest.mark.parametrize("every", [1, 3])
def test_step_halving_same_history(every, tmp_path):
    """Two Newton iterations allowed on 50 ms steps: 26 steps are halved (by the Python path), the rest
    stay compiled; the history and the counts are the Python loop's, also when the halved steps are
    not output steps."""
    compiled, python = both(["time.end=4.0", "time.step=0.05", "integrator.max_iterations=2",
                             f"output.every={every}"], out=tmp_path)
    assert compiled.summary["status"] == "ok" and compiled.summary["step_reductions"] > 10
    assert_same(compiled, python)


def test_failure_same_message_and_partial_history(tmp_path):
    """One Newton iteration and two halvings cannot take a step: the run fails at the same step with
    the Python loop's message and the same history.csv up to there."""
    compiled, python = both(["time.end=4.0", "integrator.max_iterations=1", "integrator.max_reductions=2"],
                            out=tmp_path)
    assert compiled.summary["status"] == "failed"
    assert "gave up after 2 step halvings" in compiled.summary["message"]
    assert_same(compiled, python)
    rows = [np.loadtxt(tmp_path / name / "history.csv", delimiter=",", skiprows=1, ndmin=2)
            for name in ("compiled", "python")]
    assert rows[0].shape == rows[1].shape and np.abs(rows[0] - rows[1]).max() < 1e-12


def test_divergence_same_step():
    """The linear theory on Example 1 grows without bound (the paper's point): both loops stop at the
    same step past limits.max_displacement, in the middle of a compiled block."""
    compiled, python = both(['terms.strain="linear"', "limits.max_displacement=2.0"])
    assert compiled.summary["status"] == "diverged"
    assert 0 < compiled.summary["steps"] < 2000
    assert_same(compiled, python)
    assert compiled.final_state.t == python.final_state.t
    assert np.abs(compiled.final_state.v - python.final_state.v).max() < 1e-9


def test_monitor_and_vtk(tmp_path):
    """A monitor sees every step's state and the VTK series gets the same frames on both loops."""
    scene = flexdyn.load_scene(SCENE, overrides=[*FRESH, "time.end=0.5", "output.vtk_every=10"])
    seen = {True: [], False: []}
    for compiled in (True, False):
        flexdyn.run(scene, progress=False, compiled=compiled, out=tmp_path / str(compiled),
                    monitor=lambda system, state, c=compiled: seen[c].append((state.t, state.q.copy(), state.v.copy())))
    assert len(seen[True]) == len(seen[False]) == 51
    for (t1, q1, v1), (t2, q2, v2) in zip(seen[True], seen[False]):
        assert t1 == t2 and np.abs(q1 - q2).max() < 1e-13 and np.abs(v1 - v2).max() < 1e-11
    index = [(tmp_path / str(c) / "solution.pvd").read_text() for c in (True, False)]
    assert index[0] == index[1] and index[0].count("<DataSet") == 6


def test_fallbacks_say_why(tmp_path):
    """Motions and loads without a compiled form run on the Python loop, and the summary says why."""
    table = tmp_path / "spin.csv"
    table.write_text("t,omega\n0,0\n1,1\n2,1\n")
    cases = {f'motion.kind="table" motion.table="{table}"': "TabulatedSpin has no compiled form",
             "integrator.line_search=true": "line_search",
             "time.adaptive=true": "adaptive"}
    for overrides, reason in cases.items():
        scene = flexdyn.load_scene(SCENE, overrides=["output.plot=false", "time.end=0.05", *overrides.split(" ")])
        assert reason in flexdyn.run(scene, progress=False).summary["loop"]


def test_write_rows_is_write_row_by_row(tmp_path):
    """A block of history rows is byte for byte what row-by-row writing gives."""
    rng = np.random.default_rng(3)
    t, d = np.cumsum(rng.random(20)), rng.standard_normal((20, 2, 3))
    for name, rows in (("rows.csv", True), ("row.csv", False)):
        writer = HistoryWriter(tmp_path / name, ["a", "b"])
        if rows:
            writer.write_rows(t, d)
        else:
            for ti, di in zip(t, d):
                writer.write(ti, di)
        writer.close()
    assert (tmp_path / "rows.csv").read_bytes() == (tmp_path / "row.csv").read_bytes()
    d[5, 1, 2] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        HistoryWriter(tmp_path / "nan.csv", ["a", "b"]).write_rows(t, d)


# -- the hub model: its speed a coordinate, driven by a torque law --------------------------------

HUB = "examples/hub_torque_spinup.toml"
HUB_LAWS = {"pd": [], "pd, constant reference": ['motion.kind="constant"', "motion.omega=2.0"],
            "constant": ['hub.torque="constant"', "hub.torque_value=50.0"], "table": []}


@pytest.mark.parametrize("law", HUB_LAWS)
def test_hub_kernel_equals_evaluate(law):
    """The hub's compiled kernel against HubBeamModel.evaluate (numpy) at random states."""
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model
    from flexdyn.models.hub import TorqueLaw

    scene = flexdyn.load_scene(HUB, overrides=HUB_LAWS[law])
    model = build_model(scene, "beam", build_motion(scene))
    if law == "table":
        model.torque = TorqueLaw("table", times=[0.0, 2.0, 10.0], torques=[0.0, 80.0, -20.0])
    kernel, data, header = model.compiled_kernel()
    rng = np.random.default_rng(5)
    for t in (0.0, 4.2, 17.0):
        q, v, a = rng.normal(size=(3, model.ndof)) * 0.05
        r1, J1 = model.evaluate(t, q, v, a, 0.3, 0.2, 1.0)
        r2, J2 = np.empty(model.ndof), np.empty((model.ndof, model.ndof))
        kernel(t, q, v, a, 0.3, 0.2, 1.0, data, header, r2, J2)
        assert np.abs(r1 - r2).max() <= 1e-12 * np.abs(r1).max()
        assert np.abs(J1 - J2).max() <= 1e-12 * np.abs(J1).max()


def test_hub_same_history(tmp_path):
    """The torque-driven hub (PD law tracking Eq. 68) on both loops: the same probe and rigid.csv histories."""
    scene = flexdyn.load_scene(HUB, overrides=["output.plot=false", "time.end=3.0"])
    compiled, python = (flexdyn.run(scene, progress=False, compiled=c, out=tmp_path / str(c)) for c in (True, False))
    assert_same(compiled, python)
    rigid = [np.loadtxt(tmp_path / str(c) / "rigid.csv", delimiter=",", skiprows=1) for c in (True, False)]
    assert rigid[0].shape == (301, 5)
    assert np.allclose(rigid[0], rigid[1], rtol=1e-10, atol=1e-12)


def test_coordinate_weights_scale_the_tolerance():
    """Newton's test ``scale max_i(weights_i |da_i|) <= tolerance``: uniform weights 4 are the Python
    loop's test at a quarter of the tolerance (same iterations, same states); at this tolerance the
    quarter takes more iterations (57 against 51 in the first second of Example 1 on 50 ms steps; on
    10 ms steps every step takes two at both, the least the stop allows, the second correction at
    round-off)."""
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model
    from flexdyn.solvers.blocks import integrate_blocks
    from flexdyn.solvers.integrator import Scheme, StepStats, integrate

    scene = flexdyn.load_scene(SCENE)
    model = build_model(scene, "beam", build_motion(scene))
    zero = np.zeros(model.ndof)
    weighted, quarter, plain = StepStats(), StepStats(), StepStats()
    blocks = list(integrate_blocks(model, Scheme.newmark(), zero, zero, 0.0, 1.0, 0.05, 4e-12, stats=weighted,
                                   weights=np.full(model.ndof, 4.0)))
    states = list(integrate(model, Scheme.newmark(), zero, zero, 0.0, 1.0, 0.05, 1e-12, stats=quarter))
    list(integrate(model, Scheme.newmark(), zero, zero, 0.0, 1.0, 0.05, 4e-12, stats=plain))
    assert weighted.newton_iterations == quarter.newton_iterations > plain.newton_iterations
    assert np.abs(np.concatenate([b.q for b in blocks]) - np.array([s.q for s in states])).max() < 1e-15
