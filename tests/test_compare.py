"""flexdyn.compare: both paths on one time base, the files, and the numbers they report."""

import json

import numpy as np
import pytest

import flexdyn
from flexdyn.analysis.compare import compare

EX1 = "examples/weng1992_ex1.toml"


def test_compare_example1_short(tmp_path):
    """Example 1 for 3 s on 8 hex2 elements: the solid trails the beam (the sliding clamp's -1.6 % at
    10 elements over the whole run, benchmarks/RESULTS.md); at 3 s, still in the spin-up, both tips
    peak at the end and the largest difference is the peaks' gap, measured 1.105 % (0.2173 and 0.2149 m,
    2026-12-23; the bounds are 1.105 % -+ 0.2 points); compare.json's figures are the largest
    differences of the two histories."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=3.0", "time.step=0.02", "solid.elements=8"])
    result = compare(scene, out=tmp_path)
    diff = np.abs(result.beam["tip"][:, 1] - result.solid["tip"][:, 1]).max()
    facts = json.loads((tmp_path / "compare.json").read_text())
    assert facts["components"]["tip.v"]["max_abs"] == pytest.approx(diff, rel=1e-12)
    entry = facts["components"]["tip.v"]
    assert 0.009 < entry["rel_peak"] < 0.013
    assert entry["peak_gap"] == pytest.approx(-entry["rel_peak"], rel=1e-9) and entry["peak_time_gap"] == 0.0
    w = facts["components"]["tip.w"]  # the planar beam's w is 0, the solid's round-off: no peak times
    assert w["beam_peak"] == 0.0 and w["solid_peak"] < 1e-8 * facts["components"]["tip.v"]["beam_peak"]
    assert w["rel_peak"] is w["beam_peak_t"] is w["solid_peak_t"] is w["peak_time_gap"] is None
    assert facts["beam"]["status"] == facts["solid"]["status"] == "ok"
    assert facts["beam"]["dofs"] == 24 and facts["solid"]["dofs"] > 100
    header = (tmp_path / "compare.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["t", "beam.tip.u", "beam.tip.v", "beam.tip.w"] and "solid.tip.v" in header
    assert (tmp_path / "compare.png").stat().st_size > 10_000
    assert (tmp_path / "beam" / "history.csv").exists() and (tmp_path / "solid" / "history.csv").exists()


def test_agreement_of_a_pair_with_one_amplitude_and_slightly_different_frequencies():
    """Issue 15 item 2, a pair whose answer is known: x = A sin(w t) and A sin(1.01 w t) over 40 periods
    have equal peaks (gap ~0, up to the sampling) but drift 0.4 periods apart, so the largest difference
    (nearly 2 A) is a phase drift; the zero crossings give both frequencies to 1e-4."""
    from flexdyn.analysis.compare import agreement

    w, A = 2.0, 0.3
    t = np.linspace(0.0, 40 * 2 * np.pi / w, 20001)
    entry = agreement(t, A * np.sin(w * t), A * np.sin(1.01 * w * t), t_free=0.0)
    assert entry["beam_frequency"] == pytest.approx(w, rel=1e-4)
    assert entry["solid_frequency"] == pytest.approx(1.01 * w, rel=1e-4)
    assert entry["frequency_gap"] == pytest.approx(0.01, rel=1e-3)
    assert entry["phase_drift"] == pytest.approx(0.01 * w * t[-1], rel=1e-3)
    assert abs(entry["peak_gap"]) < 1e-6 and entry["rel_peak"] > 1.5
    assert entry["dominant"] == "phase drift of the free vibration"
    # the same signal 5 % larger: the peaks differ by 5 %, the frequencies not at all
    entry = agreement(t, A * np.sin(w * t), 1.05 * A * np.sin(w * t), t_free=0.0)
    assert entry["peak_gap"] == pytest.approx(0.05, rel=1e-9) and entry["peak_time_gap"] == 0.0
    assert entry["frequency_gap"] == pytest.approx(0.0, abs=1e-9) and entry["dominant"] == "peak amplitude"


def test_free_frequency_about_an_offset_after_a_start():
    """A decaying start-up transient before t = 5 s, then 0.7 + 0.1 cos(3 t + 1): 3 rad/s, the offset
    removed over whole half-periods."""
    from flexdyn.analysis.compare import free_frequency

    t = np.linspace(0.0, 30.0, 6001)
    x = np.where(t < 5.0, np.exp(t), 0.7 + 0.1 * np.cos(3 * t + 1))
    assert free_frequency(t, x, 5.0) == pytest.approx(3.0, rel=1e-4)
    assert free_frequency(t, 0.7 + 0.0 * t, 5.0) is None


def test_compare_reports_the_free_vibration_each_path_linearizes_to(tmp_path):
    """Example 1 spun up gently (0.1 rad/s in 2 s, 4 hex2 elements), then free: the frequency each path's
    history shows after the spin-up (zero crossings) is the first frequency of that path's own
    linearization at 0.1 rad/s (flexdyn.modes, an eigen solve: 3.798 beam, 3.884 solid) to 0.5 %
    (the 0.13 m amplitude's nonlinearity), and so is the gap between the paths; compare.json holds
    each path's peak and its time."""
    scene = flexdyn.load_scene(EX1, overrides=["motion.omega=0.1", "motion.spinup_time=2", "time.end=7",
                                               "time.step=0.02", "solid.elements=4"])
    result = compare(scene, out=tmp_path)
    entry = json.loads((tmp_path / "compare.json").read_text())["components"]["tip.v"]
    from flexdyn.analysis.compare import beam_scene_for

    beam = flexdyn.modes(beam_scene_for(scene), omegas=[0.1], count=1).frequencies[0, 0]
    solid = flexdyn.modes(scene, model="solid", omegas=[0.1], count=1).frequencies[0, 0]
    assert entry["beam_frequency"] == pytest.approx(beam, rel=5e-3)
    assert entry["solid_frequency"] == pytest.approx(solid, rel=5e-3)
    assert entry["frequency_gap"] == pytest.approx(solid / beam - 1, abs=3e-3)
    b, s = result.beam["tip"][:, 1], result.solid["tip"][:, 1]
    assert entry["beam_peak"] == np.abs(b).max() and entry["solid_peak"] == np.abs(s).max()
    assert entry["peak_gap"] == pytest.approx(np.abs(s).max() / np.abs(b).max() - 1, rel=1e-12)
    assert entry["peak_time_gap"] == pytest.approx(result.t[np.abs(s).argmax()] - result.t[np.abs(b).argmax()])
    # the linearizations drift 0.086 rad/s x 5 s = 0.43 rad apart: 2 A sin(0.21) ~ 0.4 A of the free
    # vibration's amplitude A, against a peak gap of 4 % of the peak: the phase drift dominates
    assert entry["phase_drift"] == pytest.approx(abs(solid - beam) * 5.0, rel=0.1)
    assert entry["dominant"] == "phase drift of the free vibration"
