"""A step the run cannot honour is refused before any work (exit 2 naming time.step); a spin-up of few
steps is a warning that summary.json records, quoting the steps taken and the impulse they carry."""

import json

import pytest
from test_examples import ROOT

import flexdyn
from flexdyn.analysis.simulate import sampled_impulse
from flexdyn.cli import main
from flexdyn.errors import SceneError

EX1 = str(ROOT / "examples" / "weng1992_ex1.toml")  # a spin-up of motion.spinup_time = 15 s


def test_a_step_longer_than_the_span_is_exit_2_naming_time_step(tmp_path, capsys):
    """time.step = 100 with time.end = 5 used to run one step of 5 s and report ok."""
    code = main(["run", EX1, "--quiet", "--out", str(tmp_path), "--set", "time.end=5", "--set", "time.step=100"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert "time.step" in err and "100 s" in err and "time.end = 5 s" in err and "one step of 5 s" in err
    assert not (tmp_path / "summary.json").exists()  # refused before any work


def test_a_spin_up_of_fewer_than_two_steps_is_refused():
    scene = flexdyn.load_scene(EX1, overrides=["time.end=20", "time.step=8"])
    with pytest.raises(SceneError) as info:
        flexdyn.run(scene, progress=False)
    assert info.value.key == "time.step" and "1.88 steps over the spin-up" in str(info.value)


def test_a_spin_up_of_few_steps_is_a_warning_in_the_summary(tmp_path):
    """3.75 steps over the 15 s spin-up: run, and summary.json's warnings (and message) say so."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=4", "time.step=4", "beam.modes=4"])
    result = flexdyn.run(scene, out=tmp_path, progress=False)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert result.status == "ok" and summary["steps"] == 1
    (warning,) = summary["warnings"]
    assert "time.step = 4 s takes 3.75 steps" in warning and warning in summary["message"]


def test_the_sampled_impulse_is_exact_when_two_or_more_steps_divide_the_spin_up():
    """The trapezoidal rule on N >= 2 equal steps integrates ``1 - cos(2 pi t / T)`` over its period
    exactly (the integral is T): the sampled impulse is 1; one step samples the zeros at both ends: 0."""
    for n in (2, 3, 4, 10, 37):
        assert sampled_impulse(15.0, 15.0 / n) == pytest.approx(1.0, abs=1e-12)
    assert sampled_impulse(15.0, 15.0) == pytest.approx(0.0, abs=1e-15)
    worst = min(sampled_impulse(1.0, h) for h in [k / 1000 for k in range(10, 501)])
    assert worst == pytest.approx(0.9624, abs=1e-4)  # the 3.8 % that _step_check's docstring quotes (h = 0.459 T)


def test_quiet_hides_the_report_never_the_warning(tmp_path, capsys):
    """--quiet drops the report and the progress line; the step warning still reaches stderr."""
    code = main(["run", EX1, "--quiet", "--out", str(tmp_path), "--set", "time.end=4", "--set", "time.step=4",
                 "--set", "beam.modes=4"])
    captured = capsys.readouterr()
    assert code == 0 and captured.out == ""
    assert captured.err.startswith("flexdyn: warning: time.step = 4 s takes 3.75 steps")
