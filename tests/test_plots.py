"""flexdyn.io.plots: the only module that draws, and it leaves the user's matplotlib backend alone."""

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_writing_plots_keeps_the_backend_and_never_imports_pyplot(tmp_path):
    """Issue 11 item 6: a run, a modes sweep and a comparison write their PNGs with a sentinel backend
    set (a notebook user's choice); afterwards the backend is still the sentinel and flexdyn never
    imported pyplot (a fresh interpreter, so nothing else imported it either)."""
    script = textwrap.dedent(f"""
        import sys
        import matplotlib
        matplotlib.rcParams["backend"] = "template"
        import flexdyn
        scene = flexdyn.load_scene({str(ROOT / 'examples/weng1992_ex1.toml')!r},
                                   overrides=["time.end=0.5", "time.step=0.05", "solid.elements=2"])
        out = {str(tmp_path)!r}
        flexdyn.run(scene, out=out + "/run", progress=False)
        flexdyn.modes(scene, omegas="0:4:3", count=2, out=out + "/modes")
        flexdyn.compare(scene, out=out + "/compare", progress=False)
        assert "matplotlib.pyplot" not in sys.modules, "pyplot imported"
        print(matplotlib.get_backend())
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "template"
    for name in ("run/history.png", "modes/campbell.png", "compare/compare.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name


def test_campbell_shows_the_lowest_branch_crossing_zero_and_marks_the_critical_speed():
    """Issue 15 item 4: a branch w1 = sqrt(a - b omega^2) (negative past the root: the divergence rate,
    flexdyn's signed frequency) has a vertical tangent at the critical speed sqrt(a/b); the lower panel
    draws w1 |w1| = a - b omega^2, which crosses zero with the finite slope -2 sqrt(a b), and both
    panels carry a vertical line at the critical speed, its value written on the plot."""
    import numpy as np

    from flexdyn.analysis.modes import ModesResult
    from flexdyn.io.plots import campbell_figure

    a, b = 7.0, 1.5
    wc = np.sqrt(a / b)
    omegas = np.linspace(0.0, 3.0, 16)
    square = a - b * omegas**2
    lowest = np.sign(square) * np.sqrt(np.abs(square))
    freqs = np.column_stack([lowest, 10.0 + 0.0 * omegas])
    result = ModesResult(omegas, freqs, {"critical_omega": wc}, indicator=square, growth=np.zeros_like(freqs))
    top, bottom = campbell_figure(result).axes
    branch = next(line for line in bottom.lines if line.get_label() == "w1 |w1|")
    np.testing.assert_allclose(branch.get_ydata(), square, rtol=1e-12, atol=1e-12)
    for ax in (top, bottom):
        assert any(np.allclose(line.get_xdata(), wc) and len(set(line.get_xdata())) == 1 for line in ax.lines)
    assert any(f"{wc:.6g} rad/s" in text.get_text() for text in bottom.texts)
    assert bottom.get_ylim()[0] < 0 < bottom.get_ylim()[1]


def test_history_draws_a_component_at_round_off_as_zero_with_its_scale():
    """Issue 15 item 7: a solid's out-of-plane w of 1e-12 m beside a 0.1 m in-plane motion (what
    Example 1's solid writes: its planar load cannot move w, so w is round-off) is drawn as zero with
    a note giving its peak; a component of 1e-6 of the largest (a small but real signal) is drawn as is."""
    import numpy as np

    from flexdyn.io.plots import history_figure, roundoff_components

    t = np.linspace(0.0, 1.0, 101)
    tip = np.column_stack([1e-7 * np.sin(3 * t), 0.1 * np.sin(t), 1e-12 * np.cos(40 * t)])
    assert roundoff_components({"tip": tip}) == {2: 1e-12}
    u, v, w = history_figure(t, {"tip": tip}).axes
    assert np.all(w.lines[0].get_ydata() == 0.0)
    assert any("round-off" in text.get_text() and "1e-12 m" in text.get_text() for text in w.texts)
    np.testing.assert_array_equal(u.lines[0].get_ydata(), tip[:, 0])
    assert not u.texts and not v.texts
