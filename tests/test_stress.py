"""``flexdyn stress`` and the failure paths of the stress cases (exit codes and messages).

* the quick suite writes stress.csv with the contract's columns, no NaN or inf anywhere,
  a status for every row, and classifies the supercritical divergence as physical by the
  linearized growth rate (flexdyn.modes);
* the trapezoidal rule's numerical failure on the stiff nonlinear case exits 3 through
  ``flexdyn run`` with time, step and residual history; the energy scheme passes it;
* an adaptive run that cannot meet its tolerance exits 3 and says so;
* degenerate input: a zero time span is the initial state alone, zero spin the cantilever's free
  vibration at its Euler-Bernoulli frequency (exit 0);
* an unknown case is an input error (exit 2).
"""

import csv
import json
import math
import re

import numpy as np
import pytest

from flexdyn.cli import main
from flexdyn.analysis.stress import CASES, COLUMNS, case_scene, critical_speed, example_path, table_line

EX3 = str(example_path("weng1992_ex3.toml"))


def _summary(folder):
    return json.loads((folder / "summary.json").read_text())


@pytest.mark.slow
def test_quick_suite_writes_an_honest_table(tmp_path, capsys):
    assert main(["stress", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    with open(tmp_path / "stress.csv") as f:
        reader = csv.DictReader(f)
        assert tuple(reader.fieldnames) == COLUMNS
        rows = list(reader)
    assert len(rows) == sum(len(c.integrators) for c in CASES if c.quick is not None and "beam" in c.models)
    for row in rows:
        assert row["status"] in ("ok", "diverged", "failed")
        for key in ("energy_drift", "max_disp", "wall_s"):
            assert row[key] == "n/a" or math.isfinite(float(row[key])), row
        assert "nan" not in ",".join(row.values()).lower() and "inf" not in ",".join(row.values()).lower()
    by = {(r["case"], r["integrator"]): r for r in rows}
    assert float(by["long_run", "energy"]["energy_drift"]) < 1e-9
    assert float(by["long_run", "hht"]["energy_drift"]) > 1e-5  # HHT's numerical damping
    assert by["trapezoidal", "newmark"]["status"] == "failed"
    assert by["trapezoidal", "energy"]["status"] == "ok"
    assert by["supercritical", "hht"]["status"] == "diverged"
    details = json.loads((tmp_path / "stress.json").read_text())
    supercritical = next(d for d in details if d["case"] == "supercritical")
    assert re.search(r"physical: the linearization at 6 rad/s grows at 5\.9\d* 1/s", supercritical["message"])
    assert "stress.csv" in out


#: The trapezoidal rule's failure comes at 34.9 s (at 25.8 s before Newton's stop was sound: another
#: stop rule halves other steps, so the root of the step that blows up is met at another time).
STIFF = ["--set", "motion.omega=3.0", "--set", "body.root_radius=0", "--set", "body.pointing=outward",
         "--set", "initial.amplitude=1.0", "--set", "time.step=0.02", "--set", "time.end=40",
         "--set", "integrator.line_search=true", "--quiet"]


def test_trapezoidal_failure_exits_3_and_the_energy_scheme_passes(tmp_path, capsys):
    code = main(["run", EX3, "--out", str(tmp_path / "trap"), "--set", "integrator.kind=newmark", *STIFF])
    err = capsys.readouterr().err
    assert code == 3
    assert re.search(r"Newton did not converge in 10 iterations at t = 3\d\.\d+ s \(step [0-9.e-]+ s\); "
                     r"residual norms: [0-9]", err), err
    assert "gave up after 6 step halvings" in err
    assert _summary(tmp_path / "trap")["status"] == "failed"
    assert main(["run", EX3, "--out", str(tmp_path / "avf"), "--set", "integrator.kind=energy", *STIFF]) == 0
    assert _summary(tmp_path / "avf")["status"] == "ok"


def test_unreachable_adaptive_tolerance_exits_3(tmp_path, capsys):
    code = main(["run", EX3, "--out", str(tmp_path), "--set", "time.adaptive=true", "--set", "time.tolerance=1e-25",
                 "--set", "time.end=1", "--quiet"])
    assert code == 3
    assert "stays above time.tolerance 1e-25 m at t = 0 s" in capsys.readouterr().err


def _history(folder):
    with open(folder / "history.csv") as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["t"]) for r in rows]), np.array([float(r["tip.v"]) for r in rows])


def test_zero_span_is_the_initial_state_alone(tmp_path):
    """time.end = 0: no step, one history row at t = 0 holding the scene's initial tip deflection
    (initial.amplitude = 0.01 m)."""
    assert main(["run", EX3, "--out", str(tmp_path), "--set", "time.end=0", "--quiet"]) == 0
    s = _summary(tmp_path)
    assert s["status"] == "ok" and s["steps"] == 0 and s["t"] == 0.0
    t, v = _history(tmp_path)
    assert t.tolist() == [0.0] and v[0] == pytest.approx(0.01, rel=1e-12)


def test_zero_spin_is_the_free_vibration_of_the_cantilever(tmp_path):
    """motion.omega = 0: Example 3's beam, released from its 0.01 m tip deflection, vibrates at the
    Euler-Bernoulli cantilever's first frequency ``1.87510^2 sqrt(EI / (rho A L^4))`` = 3.79773 rad/s
    as the trapezoidal rule's step sees it, ``(2 / h) atan(w1 h / 2)`` (h = 0.01 s: 1.2e-4 lower).
    Measured over 10 s from the zero crossings: 6.7e-5 below it (the higher modes in the tip-load
    shape and the beam's shear)."""
    from flexdyn.analysis.compare import free_frequency

    assert main(["run", EX3, "--out", str(tmp_path), "--set", "motion.omega=0", "--set", "time.end=10",
                 "--quiet"]) == 0
    s = _summary(tmp_path)
    assert s["status"] == "ok" and s["steps"] == 1000
    t, v = _history(tmp_path)
    w1 = 1.8751040687119611 ** 2 * math.sqrt(7.0e10 * 2.0e-7 / (3.0e3 * 4.0e-4 * 10.0 ** 4))
    assert free_frequency(t, v) == pytest.approx(2 / 0.01 * math.atan(w1 * 0.01 / 2), rel=1e-4)


def test_unknown_case_is_an_input_error(tmp_path, capsys):
    assert main(["stress", "--case", "nosuch", "--out", str(tmp_path)]) == 2
    assert "unknown stress case 'nosuch'" in capsys.readouterr().err


def test_cases_around_a_critical_speed_take_it_from_the_modes():
    """Issue 11 item 7: the cases that sit around a critical speed are built from the one flexdyn.modes
    finds for the shipped scene (its value is checked against the Euler-Bernoulli shooting in
    test_modes), computed once per process; the stable spin of the Example 3 cases is below it; the
    nearly incompressible cases state nu = 0.49 itself."""
    import flexdyn

    by = {c.name: c for c in CASES}
    found = {ex: flexdyn.modes(flexdyn.load_scene(example_path(ex)), count=1, plot=False).critical["critical_omega"]
             for ex in ("weng1992_ex2.toml", "weng1992_ex3.toml")}
    for name, offset in (("ex2_below", -0.022), ("ex2_above", 0.018), ("ex3_below", -0.004), ("ex3_above", 0.011)):
        case = by[name]
        wc = found[case.example]
        assert critical_speed(case.example) == wc
        assert case_scene(case, "beam", "hht").motion.omega == pytest.approx(wc + offset, abs=1e-12)
        assert f"{wc:.4f} rad/s" in case.describe() or "above it" in case.describe()
    assert critical_speed("weng1992_ex3.toml") is critical_speed("weng1992_ex3.toml")  # cached
    for name in ("stiff", "thin", "big_step", "long_run"):
        assert case_scene(by[name], "beam", "hht").motion.omega < found["weng1992_ex3.toml"]
    assert case_scene(by["supercritical"], "beam", "hht").motion.omega > 1.5 * found["weng1992_ex3.toml"]
    for name in ("incompressible", "incompressible_sri"):
        material = case_scene(by[name], "solid", "hht").material
        assert material.poisson == 0.49 and material.shear is None


def test_the_printed_table_is_column_aligned():
    """Issue 15 item 5: in the header and every row, each text column starts at one offset and each
    number column ends at one offset, whatever the values' lengths."""
    rows = [{c: c for c in COLUMNS},
            {"case": "zero_span", "model": "beam", "integrator": "hht", "status": "ok", "energy_drift": "0",
             "max_disp": "0", "newton_iterations": 0, "step_reductions": 0, "wall_s": "0.043"},
            {"case": "incompressible_sri", "model": "solid", "integrator": "generalized-alpha",
             "status": "diverged", "energy_drift": "2.99e-11", "max_disp": "1.234e-05", "newton_iterations": 40757,
             "step_reductions": 767, "wall_s": "53.875"}]
    spans = [[m.span() for m in re.finditer(r"\S+", table_line(row))] for row in rows]
    assert all(len(s) == len(COLUMNS) for s in spans)
    numeric = {"energy_drift", "max_disp", "newton_iterations", "step_reductions", "wall_s"}
    for k, column in enumerate(COLUMNS):
        edge = 1 if column in numeric else 0
        assert len({s[k][edge] for s in spans}) == 1, column
