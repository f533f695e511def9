"""The VTK series of both paths read back (meshio, and pyvista where installed), and ``flexdyn view``."""

import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np
import pytest

from flexdyn.cli import main
from flexdyn.errors import SceneError
from flexdyn.scene import load_scene
from flexdyn.analysis.simulate import run
from flexdyn.io.vtk import VTKSeries

EX1 = Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml"
L = 10.0  # the Example 1 span (m)
SHORT = ["time.end=0.3", "time.step=0.05", "solid.clamp=\"full\""]  # 6 steps; the root face fixed


def _run(folder, model, *overrides):
    scene = load_scene(EX1, overrides=[*SHORT, *overrides])
    return run(scene, model=model, out=folder, vtk=True, progress=False)


@pytest.fixture(scope="module")
def beam(tmp_path_factory):
    folder = tmp_path_factory.mktemp("beam")
    return _run(folder, "beam")


@pytest.fixture(scope="module")
def solid(tmp_path_factory):
    folder = tmp_path_factory.mktemp("solid")
    return _run(folder, "solid", "solid.elements=6")


@pytest.fixture(scope="module")
def solid_hex1(tmp_path_factory):
    folder = tmp_path_factory.mktemp("solid_hex1")
    with pytest.warns(UserWarning, match="lock in bending"):
        return _run(folder, "solid", "solid.elements=6", 'solid.element="hex1"')


def frames(folder):
    """``[(time, mesh)]`` of a series, in the order of ``solution.pvd``."""
    rows = ET.parse(folder / "solution.pvd").getroot().findall("./Collection/DataSet")
    return [(float(r.get("timestep")), meshio.read(folder / r.get("file"))) for r in rows]


def _von_mises(S):
    dev = S - np.trace(S, axis1=1, axis2=2)[:, None, None] * np.eye(3) / 3
    return np.sqrt(1.5 * np.einsum("nij,nij->n", dev, dev))


@pytest.mark.parametrize("path", ["beam", "solid"])
def test_times_are_the_run_output_times(path, request):
    result = request.getfixturevalue(path)
    times = [t for t, _ in frames(result.out)]
    assert len(times) == 7 and np.all(np.diff(times) > 0)
    # written exactly (shortest round-trip decimal): the same floats as the history
    np.testing.assert_array_equal(times, result.t)
    assert not list(result.out.glob("*.tmp"))


def test_beam_arrays_and_tip(beam):
    series = frames(beam.out)
    points = series[0][1].points
    n = len(points)
    np.testing.assert_allclose(points[[0, -1]], [[0.0, 0.0, 0.0], [L, 0.0, 0.0]])  # root to tip, on the x axis
    for k, (t, mesh) in enumerate(series):
        np.testing.assert_array_equal(mesh.points, points)
        assert [(c.type, c.data.shape) for c in mesh.cells] == [("line", (n - 1, 2))]
        shapes = {name: a.shape for name, a in mesh.point_data.items()}
        assert shapes == {"displacement": (n, 3), "velocity": (n, 3), "green_strain_centreline": (n, 9),
                          "pk2_stress_centreline": (n, 9), "curvature": (n,), "fibre_stress_top": (n,),
                          "fibre_stress_bottom": (n,), "shear_stress_mean": (n,), "shear_stress_peak": (n,),
                          "von_mises": (n,)}
        assert not mesh.cell_data
        d = mesh.point_data["displacement"]
        # the last point is the tip probe (s = L): the same field, evaluated by another matrix
        np.testing.assert_allclose(d[-1], beam.probes["tip"][k], rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(d[0], 0.0, atol=1e-15)  # clamped root
        S = mesh.point_data["pk2_stress_centreline"].reshape(-1, 3, 3)
        np.testing.assert_array_equal(S, S.transpose(0, 2, 1))
        # the extreme fibres: the centre line's stress -+ E c v_b'' (the rectangle of A and I: c = sqrt(3 I/A))
        c, young = (3 * 2.0e-7 / 4.0e-4) ** 0.5, 7.0e10
        bending = young * c * mesh.point_data["curvature"]
        np.testing.assert_allclose(mesh.point_data["fibre_stress_top"], S[:, 0, 0] - bending, rtol=1e-12, atol=1e-6)
        np.testing.assert_allclose(mesh.point_data["fibre_stress_bottom"], S[:, 0, 0] + bending, rtol=1e-12, atol=1e-6)
        extreme = np.maximum(np.abs(mesh.point_data["fibre_stress_top"]), np.abs(mesh.point_data["fibre_stress_bottom"]))
        assert np.all(mesh.point_data["von_mises"] >= extreme * (1 - 1e-12))
    assert abs(series[-1][1].point_data["displacement"][-1, 1]) > 1e-4  # it did bend
    np.testing.assert_array_equal(series[0][1].point_data["velocity"], 0.0)  # starts at rest


def _tip_face_mean(mesh):
    tip = np.abs(mesh.points[:, 0] - L) < 1e-9 * L
    return tip, mesh.point_data["displacement"][tip].mean(axis=0)


# The files hold the vertices only (linear cells); the probe is the section mean of the element's
# own field (4 x 4 Gauss points).  With one element across the section, the mean of the 4 tip
# corners is that mean exactly for hex1 (bilinear on the face: round-off, 2e-16 of the tip
# displacement seen).  For hex2 it misses the quadratic part of the field across the tip face,
# which is small because that face is free: no bending moment, so no curvature and no Poisson
# contraction of bending there (6e-11 seen).  1e-6 of the largest tip displacement leaves a
# margin of 10^4 and still catches a wrong node or vertex order: the next node plane is 1/6 of
# the span away, where the deflection is some 20 % smaller.
@pytest.mark.parametrize("path, rel", [("solid", 1e-6), ("solid_hex1", 1e-10)])
def test_solid_arrays_and_tip(path, rel, request):
    result = request.getfixturevalue(path)
    series = frames(result.out)
    probe = result.probes["tip"]
    scale = np.abs(probe).max()
    assert scale > 1e-6  # it bent (hex1 locks: 4e-6 m against 2.6e-4 m for hex2)
    points = series[0][1].points
    assert points.shape == (7 * 4, 3)  # 6 elements along the span, 1 across: the vertices
    for k, (t, mesh) in enumerate(series):
        np.testing.assert_array_equal(mesh.points, points)
        assert [(c.type, c.data.shape) for c in mesh.cells] == [("hexahedron", (6, 8))]
        assert {n: a.shape for n, a in mesh.point_data.items()} == {
            "displacement": (28, 3), "velocity": (28, 3), "green_strain": (28, 9), "cauchy_stress": (28, 9),
            "von_mises": (28,)}
        assert {n: [b.shape for b in a] for n, a in mesh.cell_data.items()} == {"von_mises_max_qp": [(6,)]}
        tip, mean = _tip_face_mean(mesh)
        assert tip.sum() == 4
        np.testing.assert_allclose(mean, probe[k], rtol=0, atol=rel * scale)
        root = np.abs(mesh.points[:, 0]) < 1e-9 * L
        np.testing.assert_array_equal(mesh.point_data["displacement"][root], 0.0)  # clamped
        S = mesh.point_data["cauchy_stress"].reshape(-1, 3, 3)
        np.testing.assert_allclose(S, S.transpose(0, 2, 1), atol=1e-9 * max(np.abs(S).max(), 1.0))
        np.testing.assert_allclose(mesh.point_data["von_mises"], _von_mises(S), rtol=1e-9, atol=1e-6)
    # positively oriented hexahedra: the triple product at node 0
    x = points[series[0][1].cells[0].data]
    volume = np.einsum("ij,ij->i", np.cross(x[:, 1] - x[:, 0], x[:, 3] - x[:, 0]), x[:, 4] - x[:, 0])
    assert np.all(volume > 0)


def test_partial_series_is_valid_after_every_frame(tmp_path):
    points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]])
    # the second tetrahedron is numbered the wrong way round (negative volume), as scikit-fem may give it
    cells = [("tetra", np.array([[0, 1, 2, 3], [1, 2, 3, 4]]))]
    series = VTKSeries(tmp_path, points, cells)
    times = [0.0, 0.1, 0.30000000000000004, 1e-7 + 0.5]
    for k, t in enumerate(times):
        series.write(t, {"displacement": np.full((5, 3), float(k))}, {"von_mises": np.array([k, -k], float)})
        got = frames(tmp_path)  # ET.parse raises on a truncated index
        assert [s for s, _ in got] == times[:k + 1]  # exact times
        assert not list(tmp_path.glob("*.tmp"))
        for j, (_, mesh) in enumerate(got):
            np.testing.assert_array_equal(mesh.point_data["displacement"], j)
            np.testing.assert_array_equal(mesh.cell_data["von_mises"][0], [j, -j])  # cell order kept
    data = got[0][1].cells[0].data
    x = points[data]
    volume = np.einsum("ij,ij->i", np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), x[:, 3] - x[:, 0])
    assert np.all(volume > 0)
    assert sorted(data[1]) == [1, 2, 3, 4]


def test_tetra10_and_hexahedron_orientation(tmp_path):
    from flexdyn.io.vtk import _positive

    tet = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    edges = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]  # VTK's tetra10 mid-edge nodes 4..9
    points = np.vstack([tet, [(tet[a] + tet[b]) / 2 for a, b in edges]])
    wrong = np.array([[0, 2, 1, 3, 6, 5, 4, 7, 9, 8]])  # the same tetrahedron, reflected
    fixed = _positive("tetra10", points, wrong)[0]
    for k, (a, b) in enumerate(edges):  # every mid-edge node still between its two corners
        np.testing.assert_allclose(points[fixed[4 + k]], (points[fixed[a]] + points[fixed[b]]) / 2)
    cube = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]])
    upside_down = np.array([[4, 5, 6, 7, 0, 1, 2, 3]])
    np.testing.assert_array_equal(_positive("hexahedron", cube, upside_down), [np.arange(8)])
    np.testing.assert_array_equal(_positive("hexahedron", cube, np.arange(8)[None]), [np.arange(8)])


# -- pyvista ---------------------------------------------------------------------------


@pytest.mark.parametrize("path", ["beam", "solid"])
def test_pyvista_reads_the_time_series(path, request):
    pv = pytest.importorskip("pyvista")
    result = request.getfixturevalue(path)
    reader = pv.PVDReader(str(result.out / "solution.pvd"))
    np.testing.assert_array_equal(reader.time_values, result.t)
    reader.set_active_time_value(reader.time_values[-1])
    mesh = reader.read()[0]
    last = frames(result.out)[-1][1]
    for name, a in last.point_data.items():
        np.testing.assert_array_equal(mesh.point_data[name].reshape(a.shape), a)
    for name, a in last.cell_data.items():
        np.testing.assert_array_equal(mesh.cell_data[name].reshape(a[0].shape), a[0])
    assert np.all(mesh.compute_cell_sizes(length=True, area=False).cell_data["Length" if path == "beam" else
                                                                          "Volume"] > 0)


def test_view_input_errors(beam, tmp_path, capsys):
    from flexdyn.io.view import view

    with pytest.raises(SceneError, match="no such output folder"):
        view(tmp_path / "missing", screenshot=tmp_path / "x.png")
    with pytest.raises(SceneError, match="no solution.pvd"):
        view(tmp_path, screenshot=tmp_path / "x.png")
    assert main(["view", str(tmp_path / "missing"), "--screenshot", str(tmp_path / "x.png")]) == 2
    assert "missing: no such output folder" in capsys.readouterr().err
    pytest.importorskip("pyvista")
    with pytest.raises(SceneError, match=r"unknown field 'strain'; available: displacement, velocity, "
                                         r"green_strain_centreline, pk2_stress_centreline, curvature"):
        view(beam.out, field="strain", screenshot=tmp_path / "x.png")
    with pytest.raises(SceneError, match="frame 7 out of range: the series has 7 frames"):
        view(beam.out, frame=7, screenshot=tmp_path / "x.png")
    with pytest.raises(SceneError, match="no component 'w'"):
        view(beam.out, field="displacement.w", screenshot=tmp_path / "x.png")
    assert main(["view", str(beam.out), "--field", "nope", "--screenshot", str(tmp_path / "x.png")]) == 2
    assert not (tmp_path / "x.png").exists()


def _offscreen():
    pytest.importorskip("pyvista")
    from flexdyn.io.view import offscreen_problem

    problem = offscreen_problem()
    if problem:
        pytest.skip(f"no off-screen rendering here: {problem}")


def _picture(path):
    from PIL import Image  # pyvista needs pillow

    image = np.asarray(Image.open(path).convert("RGB"), dtype=float)
    assert image.shape == (900, 1600, 3)
    background = np.all(image > 250, axis=2)  # white
    return image, background


@pytest.mark.parametrize("path, field", [("beam", "displacement"), ("solid", "von_mises")])
def test_screenshot(path, field, request, tmp_path):
    _offscreen()
    result = request.getfixturevalue(path)
    png = tmp_path / "shot.png"
    # the tip deflects by -2.6e-4 m in y: x 3000, 0.8 m, 8 % of the span
    assert main(["view", str(result.out), "--screenshot", str(png), "--field", field, "--scale", "3000"]) == 0
    image, background = _picture(png)
    assert image.std() > 10  # not uniform
    assert 0.003 < (~background).mean() < 0.5  # a body, title and bar drawn: not empty, not filled
    # the body in colour (the undeformed ghost is grey): find it between the title and the axes
    coloured = (image.max(axis=2) - image.min(axis=2) > 60)[80:700, :1300]
    rows, columns = np.nonzero(coloured)
    assert np.ptp(columns) > 800  # the span across most of the picture (view_xy)
    left, right = columns < columns.min() + 50, columns > columns.max() - 50
    drop = rows[right].mean() - rows[left].mean()  # pixels: y is up, the tip moved to -y
    span = np.ptp(columns)
    assert 0.04 * span < drop < 0.15 * span, (drop, span)


def test_screenshot_of_undeformed_frame_zero(beam, tmp_path):
    _offscreen()
    from flexdyn.io.view import view

    png = view(beam.out, field="curvature", frame=0, screenshot=tmp_path / "sub" / "zero.png", warp=False)
    assert png == tmp_path / "sub" / "zero.png"
    image, background = _picture(png)
    assert image.std() > 5


def test_screenshot_of_a_mode_shape(tmp_path):
    """``modes --vtk`` then ``view DIR/shapes``: the frame is warped by the mode shown.  The first
    cantilever mode scaled so that its tip moves 1 m, x 2, on a 10 m span: the tip 20 % of the span
    off the root's line (the sign of an eigenvector is arbitrary)."""
    _offscreen()
    ex3 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex3.toml")
    assert main(["modes", ex3, "--omega", "0:3:2", "--count", "2", "--vtk", "--out", str(tmp_path), "--quiet"]) == 0
    png = tmp_path / "mode1.png"
    assert main(["view", str(tmp_path / "shapes"), "--field", "mode1", "--frame", "0", "--scale", "2",
                 "--screenshot", str(png)]) == 0
    image, _ = _picture(png)
    coloured = (image.max(axis=2) - image.min(axis=2) > 60)[80:700, :1300]
    rows, columns = np.nonzero(coloured)
    left, right = columns < columns.min() + 50, columns > columns.max() - 50
    drop, span = abs(rows[right].mean() - rows[left].mean()), np.ptp(columns)
    assert 0.12 * span < drop < 0.3 * span, (drop, span)


def test_deformation_scale():
    """The largest displacement drawn as about a tenth of the body, rounded down to 1, 2 or 5 x 10^k."""
    from flexdyn.io.view import deformation_scale

    assert deformation_scale(2.6e-4, 10.0) == 2000.0  # 0.52 m on the 10 m span (exactly 3846)
    assert deformation_scale(0.05, 1.0) == 2.0
    assert deformation_scale(0.02, 1.0) == 5.0
    assert deformation_scale(0.1, 1.0) == 1.0
    assert deformation_scale(0.0, 1.0) == 1.0  # nothing moved: drawn as it is


def test_colour_bar_units(solid):
    pytest.importorskip("pyvista")
    from flexdyn.io.view import _scalars, load_frame

    mesh = load_frame(solid.out)[0]
    values, where, label = _scalars(mesh, "von_mises", "x")
    assert (where, label) == ("point", "von_mises (MPa)")
    np.testing.assert_allclose(values, 1e-6 * np.asarray(mesh.point_data["von_mises"]))
    assert _scalars(mesh, "displacement", "x")[2] == "displacement magnitude (m)"
    assert _scalars(mesh, "von_mises_max_qp", "x")[1:] == ("cell", "von_mises_max_qp (MPa)")
    assert _scalars(mesh, "green_strain.xx", "x")[2] == "green_strain.xx"  # no unit


def test_default_scale_shows_the_deflection(beam, tmp_path):
    """Without --scale the tip's 2.6e-4 m is drawn x2000: 5 % of the span, visible."""
    _offscreen()
    png = tmp_path / "shot.png"
    assert main(["view", str(beam.out), "--screenshot", str(png)]) == 0
    image, _ = _picture(png)
    coloured = (image.max(axis=2) - image.min(axis=2) > 60)[80:700, :1300]
    rows, columns = np.nonzero(coloured)
    left, right = columns < columns.min() + 50, columns > columns.max() - 50
    drop, span = rows[right].mean() - rows[left].mean(), np.ptp(columns)
    assert 0.03 * span < drop < 0.08 * span, (drop, span)


@pytest.mark.slow
def test_movie(solid, tmp_path):
    """--movie: every frame of the series, as an animated GIF (Pillow) or an mp4 (imageio-ffmpeg)."""
    _offscreen()
    from PIL import Image

    from flexdyn.io.view import view

    assert main(["view", str(solid.out), "--movie", str(tmp_path / "solid.avi")]) == 2
    gif = view(solid.out, field="von_mises", movie=tmp_path / "solid.gif", window_size=(400, 240))
    with Image.open(gif) as movie:
        assert movie.n_frames == 7 and movie.size == (400, 240)
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v2 as imageio

    mp4 = view(solid.out, movie=tmp_path / "solid.mp4", window_size=(400, 240))
    with imageio.get_reader(mp4) as reader:
        assert reader.count_frames() == 7
