"""The shipped example scripts run and reproduce the paper's qualitative results."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_paper_figures_script(tmp_path):
    """Figs. 6-12 at half their spans: files written, and the paper's findings hold.

    Example 1's peak is the converged -0.5753 m (benchmarks/ex1_convergence.py);
    Example 2 at 6 rad/s, far above its critical speed, keeps a residual lateral
    displacement (the paper's Fig. 10); Example 3 diverges above the model's
    critical speed (3.2336 rad/s) and stays bounded below it.
    """
    figures = load("paper_figures")
    summary = figures.main(["--out", str(tmp_path), "--scale", "0.5"])
    for n in ("06", "07", "09", "10", "11", "12", "11_bracket", "12_bracket"):
        assert (tmp_path / f"fig{n}.png").stat().st_size > 10_000
    ex1 = summary["example1"]["6.0"]
    assert ex1["status"] == "ok" and ex1["peak_v"] == pytest.approx(-0.5753, abs=2e-4)
    ex2 = summary["example2"]
    assert abs(ex2["6.0"]["final_v"]) > 0.05
    below = summary["example3_bracket"]["3.23"]
    assert below["status"] == "ok" and abs(below["peak_v"]) < 0.02
    assert summary["example3"]["3.239"]["status"] == "diverged"
