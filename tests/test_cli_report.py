"""What the command line prints: each probe's largest components (not always ``v``), and no Python reprs
(dicts, lists, floats with all their digits) in the lines a user reads."""

import re
from pathlib import Path

import numpy as np
import pytest

from flexdyn.analysis.modes import ModesResult
from flexdyn.analysis.peaks import peaks_line
from flexdyn.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1, EX3 = str(EXAMPLES / "weng1992_ex1.toml"), str(EXAMPLES / "weng1992_ex3.toml")
#: a dict or a list repr, or a float printed with 12 or more decimals (0.1 + 0.2 -> 0.30000000000000004)
REPR = re.compile(r"[{}\[\]]|\d\.\d{12,}")


def test_the_largest_component_leads_and_round_off_is_left_out():
    """A blade whose motion is w: peak |w| 0.174 m first, then |v| 0.0169842 m; u is round-off (1e-15 m)."""
    t = np.linspace(0.0, 2.0, 201)
    d = np.column_stack([1e-15 * np.sin(7 * t), 0.0169842 * np.sin(np.pi * t), 0.174 * np.sin(np.pi * t / 4)])
    line = peaks_line(t, d)
    assert line == (f"peak |w| 0.174 m at t = 2 s; peak |v| 0.0169842 m at t = 0.5 s; "
                    f"final v = {d[-1, 1]:.6g} m, w = 0.174 m")
    assert peaks_line(t, np.zeros((t.size, 3))) == "at rest (every component 0)"


def test_example1_headline_names_v_and_u_not_w(tmp_path, capsys):
    """The planar beam: its tip moves in v (the large one) and u; w is exactly 0 and not printed."""
    assert main(["run", EX1, "--out", str(tmp_path), "--set", "time.end=2", "--set", "time.step=0.02"]) == 0
    out = capsys.readouterr().out
    tip = next(line for line in out.splitlines() if line.strip().startswith("tip:"))
    assert re.match(r"\s+tip: peak \|v\| \S+ m at t = \S+ s; peak \|u\| \S+ m at t = \S+ s; final u = \S+ m, "
                    r"v = \S+ m$", tip), tip
    assert not REPR.search(out), out


def test_modes_report_has_no_reprs(tmp_path, capsys):
    """Example 3's beam buckles in the sweep (a critical speed and its bracket are printed)."""
    assert main(["modes", EX3, "--omega", "0:12:4", "--count", "3", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "critical speed: " in out and not REPR.search(out), out


def test_modes_result_repr_formats_its_bracket():
    critical = {"critical_omega": 2.1, "bracket": [1.9971, 2.2190000000000003], "flutter": {}}
    text = repr(ModesResult(np.array([0.0, 3.0]), np.array([[1.0], [np.nan]]), critical, dofs=24))
    assert "bracket 1.9971 to 2.219)" in text and not REPR.search(text), text


def test_compare_round_off_component_has_no_peak_time():
    """Issue 20: the beam's w is exactly 0 and the solid's ~1e-13 m of noise next to a 0.017 m v: neither has
    a peak time, and there is no peak_time_gap (rel_peak and peak_gap are null too: no scale)."""
    from flexdyn.analysis.compare import agreement, headline

    t = np.linspace(0.0, 10.0, 1001)
    noise = 1e-13 * np.random.default_rng(1).standard_normal(t.size)
    entry = agreement(t, np.zeros_like(t), noise, t_free=0.0, scale=0.017)
    assert entry["solid_peak"] == pytest.approx(np.abs(noise).max())
    assert entry["beam_peak_t"] is entry["solid_peak_t"] is entry["peak_time_gap"] is None
    assert entry["rel_peak"] is entry["peak_gap"] is None
    # the beam moves, the solid's component is round-off: the solid has no peak time, the gap is the beam's peak
    beam = 0.017 * np.sin(t)
    entry = agreement(t, beam, noise, t_free=0.0, scale=0.017)
    assert entry["beam_peak_t"] == pytest.approx(np.pi / 2, abs=0.01) and entry["solid_peak_t"] is None
    assert entry["peak_time_gap"] is None and entry["rel_peak"] == pytest.approx(1.0, rel=1e-6)
    assert "m (solid, round-off): gap -100.000%" in headline("tip.w", entry)
    # a small response (1e-6 of the probe's largest peak) is a response: it keeps its peak time
    entry = agreement(t, 1e-6 * 0.017 * np.sin(t), 1.1e-6 * 0.017 * np.sin(t), t_free=0.0, scale=0.017)
    assert entry["solid_peak_t"] == pytest.approx(np.pi / 2, abs=0.01) and entry["peak_time_gap"] == 0.0


def test_reduce_report_names_the_kinds_without_a_dict(tmp_path, capsys):
    """``wrote FILE: N coordinates (mode 3, load ..., derivative ...)``, not ``({'mode': 3, ...})``."""
    out = tmp_path / "ex3.reduced.npz"
    assert main(["reduce", EX3, "--out", str(out), "--set", "solid.elements=4", "--set", "solid.clamp='sliding'",
                 "--set", "reduced.modes=3"]) == 0
    line = capsys.readouterr().out.strip()
    assert re.fullmatch(rf"wrote {re.escape(str(out))}: \d+ coordinates \(mode 3(, [a-z ]+ \d+)*\) from \d+ dofs, "
                        r"\S+ s", line), line
