"""A run in a notebook: its HTML summary, and its 3D view drawn inline or a reason why not."""

import numpy as np
import pytest

import flexdyn
import flexdyn.io.view


@pytest.fixture(scope="module")
def beam():
    scene = flexdyn.load_scene("weng1992_ex1.toml", overrides=["time.end=8", "output.plot=false"])
    return flexdyn.run(scene, model="beam", progress=False)


def test_html_summary_gives_the_status_the_peak_and_where_the_stress_acts(beam):
    html = beam._repr_html_()
    assert html.startswith("<table>") and "ok: reached t = 8 s" in html
    tip = beam.probes["tip"]
    i = int(np.abs(tip[:, 1]).argmax())  # Example 1's tip lags: v is its largest component
    assert np.abs(tip[i, 1]) == np.abs(tip).max()
    assert f"peak v = {tip[i, 1]:.6g} m at t = {beam.t[i]:.6g} s" in html
    at = beam.summary["max_von_mises_at"]
    assert f"{beam.summary['max_von_mises'] / 1e6:.4g} MPa at t = {at['t']:.4g} s" in html
    assert f"({at['position'][0]:.4g}, {at['position'][1]:.4g}, {at['position'][2]:.4g}) m" in html


def test_html_summary_escapes_its_text(beam):
    from flexdyn.io.notebook import summary_html

    html = summary_html("<b>scene</b>", beam.t, beam.probes, beam.summary)
    assert "&lt;b&gt;scene&lt;/b&gt;" in html and "<b>scene</b>" not in html.replace("<b>&lt;", "")


def test_view_without_a_vtk_series_says_so_and_draws_nothing(beam, capsys):
    assert beam.view() is None
    assert "no 3D view: this run wrote no VTK series" in capsys.readouterr().out


@pytest.fixture(scope="module")
def solid(tmp_path_factory):
    scene = flexdyn.load_scene("weng1992_ex1.toml", overrides=["solid.elements=2", "time.end=0.2",
                                                              "time.step=0.05", "output.plot=false"])
    return flexdyn.run(scene, model="solid", out=tmp_path_factory.mktemp("solid"), vtk=True, progress=False)


def test_view_without_off_screen_rendering_says_so_and_draws_nothing(solid, capsys, monkeypatch):
    monkeypatch.setattr(flexdyn.io.view, "offscreen_problem", lambda: "no EGL here")
    assert solid.view() is None
    assert "no 3D view: no off-screen rendering here (no EGL here)" in capsys.readouterr().out


@pytest.mark.slow
def test_view_draws_the_run_inline(solid):
    pytest.importorskip("pyvista")
    IPython = pytest.importorskip("IPython.display")
    problem = flexdyn.io.view.offscreen_problem()
    if problem:
        pytest.skip(problem)
    image = solid.view(field="von_mises")
    assert isinstance(image, IPython.Image)
    assert image.data[:8] == b"\x89PNG\r\n\x1a\n" and len(image.data) > 10_000
