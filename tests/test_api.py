"""The public API (issue 11 item 6): flexdyn.load_scene, run, modes, compare, study and stress, each
returning a result object with a readable repr and a plot() that returns a matplotlib Figure."""

import numpy as np
from matplotlib.figure import Figure

import flexdyn
from flexdyn.analysis.compare import agreement

EX2 = "examples/weng1992_ex2.toml"


def test_the_api_is_exported():
    from flexdyn.analysis import compare, modes, simulate, stress, study

    assert flexdyn.run is simulate.run and flexdyn.modes is modes.modes and flexdyn.compare is compare.compare
    assert flexdyn.study is study.study and flexdyn.stress is stress.stress
    for name in ("load_scene", "run", "modes", "compare", "study", "stress", "Result", "ModesResult",
                 "CompareResult", "StudyResult", "StressResult"):
        assert name in flexdyn.__all__


def test_run_and_modes_results_print_their_figures_and_plot():
    """Example 2 for 1 s and its Campbell sweep: the reprs give the status, dofs and the critical speed
    (the sweep's own brentq root, 2.18177 rad/s, checked against the shooting in test_modes)."""
    scene = flexdyn.load_scene(EX2, overrides=["time.end=1"])
    result = flexdyn.run(scene, progress=False)
    text = repr(result)
    assert text.startswith("Result(weng1992_ex2.toml (beam): ok)") and "24 dofs, 100 steps" in text
    assert "mid: peak |v|" in text and len(text.splitlines()) <= 6
    fig = result.plot()
    assert isinstance(fig, Figure) and len(fig.axes) == 2  # u and v: w never moves
    sweep = flexdyn.modes(scene, omegas="0:3:4", count=2)
    text = repr(sweep)
    assert f"critical speed: {sweep.critical['critical_omega']:.9g} rad/s" in text
    assert abs(sweep.critical["critical_omega"] - 2.18177) < 1e-5
    assert "4 speeds from 0 to 3 rad/s" in text
    assert isinstance(sweep.plot(), Figure) and len(sweep.plot().axes) == 2


def test_compare_study_and_stress_results_print_and_plot():
    """The three sweep results, built from known data: the repr's lines say what dominates a compare
    (a pure frequency drift here), a study's smallest error and orders, a stress run's statuses."""
    t = np.linspace(0.0, 60.0, 3001)
    beam, solid = 0.2 * np.sin(2.0 * t), 0.2 * np.sin(2.02 * t)
    summary = {"scene": EX2, "t_end": 60.0, "components": {"mid.v": agreement(t, beam, solid, 0.0)},
               **{path: {"status": "ok", "dofs": n, "wall_s": 1.0} for path, n in (("beam", 24), ("solid", 900))}}
    both = flexdyn.CompareResult(t, ("beam", "solid"), {"beam": {"mid": np.column_stack([0 * t, beam, 0 * t])},
                                                        "solid": {"mid": np.column_stack([0 * t, solid, 0 * t])}},
                                 summary)
    text = repr(both)
    assert "beam: ok, 24 dofs" in text and "solid: ok, 900 dofs" in text
    assert "mid.v: max |solid - beam|" in text and "mostly phase drift of the free vibration" in text
    assert isinstance(both.plot(), Figure)

    rows = [{"series": "time", "level": f"dt={h:g}", "dofs": 24, "dt": h, "wall_s": 1.0 / h, "newton_iterations": 1,
             "status": "ok", "error": e} for h, e in ((0.02, 4e-4), (0.01, 1e-4), (0.005, None))]
    ladder = flexdyn.StudyResult(rows, [], {"time": [2.0, None]}, {"time": "the last level"}, {}, "mid.v", "ex2")
    text = repr(ladder)
    assert "time: 3 levels, smallest error 0.0001 m, observed orders 2.00" in text
    assert isinstance(ladder.plot(), Figure)

    runs = [{"case": c, "model": "beam", "integrator": "hht", "status": s, "energy_drift": d, "max_disp": "0.01",
             "newton_iterations": 10, "step_reductions": 0, "wall_s": "0.5", "message": m}
            for c, s, d, m in (("a", "ok", "1e-9", "reached t = 1 s"), ("b", "failed", "n/a", "Newton did not converge"),
                               ("c", "ok", "0", "reached t = 0 s"))]
    suite = flexdyn.StressResult(runs)
    text = repr(suite)
    assert text.splitlines()[0] == "StressResult(3 runs of 3 cases: 2 ok, 1 failed)"
    assert "b beam hht: failed, Newton did not converge" in text
    assert isinstance(suite.plot(), Figure)
