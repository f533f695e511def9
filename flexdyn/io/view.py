"""Look at a run's VTK series: the body deformed by its displacement, coloured by a field.

``view(DIR)`` reads ``DIR/solution.pvd`` (written by ``flexdyn run --vtk``) with
pyvista, warps the chosen frame by its ``displacement`` and colours it by a point
or cell array; with ``screenshot=FILE.png`` it renders off screen and saves the
picture, otherwise it opens a window; with ``movie=FILE.mp4`` (or ``.gif``) it
renders every frame into a movie.  Without a ``scale`` the displacement is drawn
magnified, its largest value as about a tenth of the body (:func:`deformation_scale`),
and the picture says by how much.  pyvista is optional: ``pip install flexdyn[viz]``.

Fields are named as in the files (``displacement``, ``velocity``; on the solid
path the recovered nodal ``green_strain``, ``cauchy_stress`` and ``von_mises`` and
the cell data ``von_mises_max_qp``; on the beam path ``fibre_stress_top``,
``fibre_stress_bottom``, ``shear_stress_mean``, ``shear_stress_peak``,
``von_mises``, ``curvature`` and the ``*_centreline`` tensors).  Stresses are
shown in MPa, the unit on the colour bar.  A vector is shown by its magnitude and a 3x3 tensor (9 components) by
its von Mises form ``sqrt(3/2 dev:dev)``; a component is chosen with a suffix:
``displacement.y``, ``cauchy_stress.xy``.  A mode-shape series of ``flexdyn modes
--vtk`` (``DIR/shapes``: ``steady``, ``mode1``, ``mode1_imag``, ... one frame per
spin speed) is warped by the mode shown.

Off-screen rendering needs an OpenGL that works without a display: VTK's wheels
(9.4 and newer) find Mesa's EGL (Debian: ``libegl1 libegl-mesa0
libgl1-mesa-dri``) or OSMesa (``libosmesa6``) at run time.  Without either VTK
crashes the process, so :func:`offscreen_problem` tries a tiny render in a
child process first and :func:`view` raises a clear error instead.
"""

import functools
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

from ..errors import SceneError

__all__ = ["view", "load_frame", "offscreen_problem", "field_names"]

_AXES = "xyz"
_VTK_LINES = (3, 4)  # VTK_LINE, VTK_POLY_LINE


def _pyvista():
    try:
        import pyvista
    except ImportError as exc:
        raise ImportError("flexdyn view needs pyvista: pip install flexdyn[viz]") from exc
    return pyvista


def _headless():
    """True when no display server is known (Linux and the BSDs; macOS and Windows always have one)."""
    return sys.platform.startswith(("linux", "freebsd")) and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


_PROBE = """
import vtkmodules.vtkRenderingOpenGL2
from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderer
w = vtkRenderWindow(); w.SetOffScreenRendering(1); w.AddRenderer(vtkRenderer()); w.SetSize(8, 8); w.Render()
print(w.GetClassName())
"""


def _offscreen_env():
    env = dict(os.environ)
    if _headless():  # skip VTK's attempt at an X window (a warning) and go straight to EGL, then OSMesa
        env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    return env


@functools.lru_cache(maxsize=None)
def offscreen_problem(timeout=120.0):
    """Why off-screen rendering does not work here, or None when it does.

    Renders an 8x8 window in a child process (about a second): where VTK finds
    no OpenGL (no display, no EGL, no OSMesa) it crashes the process rather than
    raising, so the first try must not be made in this one.  The answer is cached.
    """
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], env=_offscreen_env(), capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"a test render did not finish in {timeout:g} s"
    if done.returncode == 0:
        return None
    if "No module named" in done.stderr:
        return "pyvista (VTK) is not installed: pip install flexdyn[viz]"
    lines = [re.sub(r"\x1b\[[0-9;]*m", "", line).split("| ", 1)[-1].strip() for line in done.stderr.splitlines()]
    tail = [line for line in lines if line][-3:]
    how = f"crashed (signal {-done.returncode})" if done.returncode < 0 else f"failed (exit code {done.returncode})"
    return (f"a test render {how}; VTK needs an OpenGL without a display: "
            "Mesa's EGL (Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri) or OSMesa "
            "(libosmesa6), or an X server (xvfb-run)" + ("".join(f"\n  {line}" for line in tail)))


def _series(directory):
    path = Path(directory)
    if path.suffix == ".pvd" and path.is_file():
        return path
    if not path.exists():
        raise SceneError("no such output folder", source=str(path))
    pvd = path / "solution.pvd"
    if not pvd.is_file():
        raise SceneError("no solution.pvd here: write one with flexdyn run --vtk", source=str(path))
    return pvd


def load_frame(directory, frame=-1):
    """One frame of a series: ``(mesh, time, index, times)``.

    Parameters
    ----------
    directory : path
        An output folder holding ``solution.pvd``, or the ``.pvd`` file itself.
    frame : int
        Frame index; negative counts from the end (-1: the last frame).

    Returns
    -------
    mesh : pyvista.UnstructuredGrid
        The undeformed mesh with the frame's point and cell data.
    time : float
        The frame's time (s).
    index : int
        The frame index, counted from 0.
    times : list of float
        Every frame's time (s).

    Raises
    ------
    SceneError
        Missing folder or ``solution.pvd``, an empty or unreadable series, or a
        frame out of range.
    """
    pvd = _series(directory)
    pv = _pyvista()
    try:
        reader = pv.PVDReader(str(pvd))
        times = list(reader.time_values)
    except Exception as exc:
        raise SceneError(f"cannot read the series: {exc}", source=str(pvd)) from exc
    if not times:
        raise SceneError("the series has no frames", source=str(pvd))
    if not -len(times) <= frame < len(times):
        raise SceneError(f"frame {frame} out of range: the series has {len(times)} frames "
                         f"(0 to {len(times) - 1}, or -1 for the last)", source=str(pvd))
    index = frame % len(times)
    try:
        reader.set_active_time_value(times[index])
        blocks = reader.read()
        mesh = blocks[0] if blocks.n_blocks == 1 else blocks.combine()
    except Exception as exc:
        raise SceneError(f"cannot read frame {index}: {exc}", source=str(pvd)) from exc
    if mesh is None or mesh.n_points == 0:
        raise SceneError(f"frame {index} holds no points", source=str(pvd))
    return mesh, float(times[index]), index, times


def field_names(mesh):
    """The arrays a mesh can be coloured by, point data first."""
    return list(mesh.point_data.keys()) + [k for k in mesh.cell_data.keys() if k not in mesh.point_data]


def _von_mises(T):
    dev = T - np.trace(T, axis1=1, axis2=2)[:, None, None] * np.eye(3) / 3
    return np.sqrt(1.5 * np.einsum("nij,nij->n", dev, dev))


#: Colour-bar units by field name: ``(factor on the values, unit)``; stresses in MPa.
_UNITS = {"displacement": (1.0, "m"), "velocity": (1.0, "m/s"), "curvature": (1.0, "1/m")}
_STRESSES = ("stress", "von_mises")


def _unit(name):
    """``(factor, unit)`` of the field ``name`` on the colour bar ("" for strains and mode shapes)."""
    if any(word in name for word in _STRESSES):
        return 1e-6, "MPa"
    return _UNITS.get(name, (1.0, ""))


def _scalars(mesh, field, source):
    """``(values, association, label)`` of ``field`` (``NAME`` or ``NAME.COMPONENT``), in the
    colour bar's unit (:func:`_unit`), which the label names."""
    names = field_names(mesh)
    name, _, comp = field.partition(".")
    if name not in names:
        raise SceneError(f"unknown field {field!r}; available: {', '.join(names)}", source=source)
    where = "point" if name in mesh.point_data else "cell"
    a = np.asarray((mesh.point_data if where == "point" else mesh.cell_data)[name], dtype=float)
    a = a.reshape(a.shape[0], -1)
    width = a.shape[1]
    factor, unit = _unit(name)
    if comp:
        index = None
        if width == 3 and len(comp) == 1 and comp in _AXES:
            index = _AXES.index(comp)
        elif width == 9 and len(comp) == 2 and set(comp) <= set(_AXES):
            index = 3 * _AXES.index(comp[0]) + _AXES.index(comp[1])
        elif comp.isdigit() and int(comp) < width:
            index = int(comp)
        if index is None:
            hint = ("x, y or z" if width == 3 else "xx, xy, ..., zz" if width == 9 else
                    f"0 to {width - 1}" if width > 1 else "none: it is a scalar")
            raise SceneError(f"field {field!r}: no component {comp!r} (components of {name}: {hint})",
                             source=source)
        values, label = a[:, index], field
    elif width == 1:
        values, label = a[:, 0], name
    elif width == 9:
        values, label = _von_mises(a.reshape(-1, 3, 3)), f"von Mises of {name}"
    else:
        values, label = np.linalg.norm(a, axis=1), f"{name} magnitude"
    return factor * values, where, f"{label} ({unit})" if unit else label


def deformation_scale(largest, size, share=0.1):
    """The factor that draws the largest displacement ``largest`` (m) as about ``share`` of the body's
    largest dimension ``size`` (m), rounded down to 1, 2 or 5 times a power of ten; 1 when nothing moved."""
    if not largest > 0.0:
        return 1.0
    exact = share * size / largest
    power = 10.0 ** np.floor(np.log10(exact))
    return float(max(m for m in (1.0, 2.0, 5.0, 10.0) if m * power <= exact * (1 + 1e-9)) * power)


def _is_line(mesh):
    return mesh.n_cells > 0 and bool(np.isin(np.asarray(mesh.celltypes), _VTK_LINES).all())


def _lines(pv, grid):
    """A grid of line cells as PolyData (which pyvista can draw as a tube), with its data."""
    poly = pv.PolyData(np.asarray(grid.points), lines=np.asarray(grid.cells))
    for name in grid.point_data.keys():
        poly.point_data[name] = grid.point_data[name]
    for name in grid.cell_data.keys():
        poly.cell_data[name] = grid.cell_data[name]
    return poly


def view(directory, field="displacement", frame=-1, screenshot=None, scale=None, warp=True,
         window_size=(1600, 900), movie=None):
    """Show one frame of a run's VTK series, deformed and coloured; or make a movie of the series.

    Parameters
    ----------
    directory : path
        Output folder of ``flexdyn run --vtk`` (or its ``solution.pvd``).
    field : str
        Array to colour by: a point or cell array of the files, a vector shown
        by its magnitude, a 3x3 tensor by its von Mises form; ``NAME.x`` or
        ``NAME.xy`` picks a component.  Stresses are shown in MPa.
    frame : int
        Frame index (negative from the end).
    screenshot : path, optional
        Render off screen and save a PNG here instead of opening a window.
    scale : float, optional
        Factor on the displacement when warping; default: :func:`deformation_scale`, the largest
        displacement (of the frame, or of the whole series for a movie) drawn as about a tenth of
        the body's largest dimension.  The factor is written on the picture.
    warp : bool
        Draw the deformed body (the undeformed one is drawn faintly beside it);
        False draws the undeformed body only.
    window_size : (int, int)
        Pixels (width, height).
    movie : path, optional
        Render every frame off screen into a movie: ``.mp4`` (needs imageio-ffmpeg) or ``.gif``
        (Pillow); the scale, the colour range and the camera are those of the whole series.

    Returns
    -------
    Path or None
        The screenshot or movie written, if any.

    Raises
    ------
    SceneError
        Missing folder or ``solution.pvd``, unknown field, frame out of range, or a movie
        file of another kind.
    ImportError
        pyvista is not installed (or imageio-ffmpeg, for an mp4).
    RuntimeError
        No way to render here: no display for a window, or no off-screen OpenGL.
    """
    source = str(_series(directory))  # input errors first, with or without pyvista
    if movie is not None and Path(movie).suffix.lower() not in (".mp4", ".gif"):
        raise SceneError(f"a movie is an .mp4 or a .gif file, got {Path(movie).name!r}", source=str(movie))
    pv = _pyvista()
    mesh, t, index, times = load_frame(directory, frame)
    _scalars(mesh, field, source)  # an unknown field fails before any rendering
    offscreen = screenshot is not None or movie is not None
    if not offscreen and _headless():
        raise RuntimeError("no display to open a window on (DISPLAY is not set): save a picture with "
                           "--screenshot FILE.png, or run under xvfb-run")
    if offscreen:
        problem = offscreen_problem()
        if problem:
            raise RuntimeError(f"cannot render off screen: {problem}")
        for key, value in _offscreen_env().items():
            os.environ.setdefault(key, value)
    frames = [load_frame(directory, k)[0] for k in range(len(times))] if movie is not None else [mesh]
    warp_by = _warp_field(mesh, field)
    warped = warp and warp_by in mesh.point_data
    size = float(np.ptp(np.asarray(mesh.points), axis=0).max()) or 1.0
    if scale is None:
        largest = max(float(np.linalg.norm(np.asarray(m.point_data[warp_by]), axis=1).max()) for m in frames) \
            if warped else 0.0
        scale = deformation_scale(largest, size)
    plotter = pv.Plotter(off_screen=offscreen, window_size=list(window_size))
    try:
        if movie is None:
            _draw(pv, plotter, mesh, field, source, warp_by if warped else None, scale, t, index, len(times))
            return _show(plotter, screenshot, source)
        values = [_scalars(m, field, source)[0] for m in frames]
        clim = (min(float(v.min()) for v in values), max(float(v.max()) for v in values))
        images = []
        for k, m in enumerate(frames):
            plotter.clear()
            _draw(pv, plotter, m, field, source, warp_by if warped else None, scale, times[k], k, len(times),
                  clim, fit=k == 0)
            plotter.render()
            images.append(plotter.screenshot(return_img=True))
        return _write_movie(movie, images)
    finally:
        plotter.close()


def _warp_field(mesh, field):
    """The vector a frame is warped by: a run's ``displacement``; a mode-shape series (``flexdyn modes
    --vtk``, no displacement, one frame per spin speed) the mode shown."""
    shape = field.split(".")[0]
    modal = "displacement" not in mesh.point_data
    return shape if modal and np.shape(mesh.point_data.get(shape, ()))[1:] == (3,) else "displacement"


def _draw(pv, plotter, mesh, field, source, warp_by, scale, t, index, count, clim=None, fit=True):
    """Add one frame to ``plotter``: the body warped by ``warp_by`` x ``scale`` (None: undeformed),
    coloured by ``field``, the undeformed body faintly behind, a title and a colour bar."""
    values, where, label = _scalars(mesh, field, source)
    (mesh.point_data if where == "point" else mesh.cell_data)[label] = values  # named for the bar
    body = mesh.warp_by_vector(warp_by, factor=scale) if warp_by else mesh
    lines = _is_line(mesh)
    extent = np.ptp(np.asarray(mesh.points), axis=0)
    size = float(extent.max()) or 1.0
    if lines:  # a centre line: drawn as a tube of a hundredth of the span
        body = _lines(pv, body).tube(radius=0.01 * size, n_sides=24)
    # edges only where they leave room for the colours: not on a slender body seen from above
    edges = bool(not lines and min(extent[:2]) > 0.05 * size)
    plotter.set_background("white")
    if warp_by:
        plotter.add_mesh(_lines(pv, mesh) if lines else mesh, color="gray", opacity=0.35,
                         style="surface" if lines else "wireframe", line_width=3 if lines else 1)
    plotter.add_mesh(body, scalars=label, preference=where, cmap="viridis", show_edges=edges,
                     edge_color="#303030", smooth_shading=lines, clim=clim,
                     scalar_bar_args={"title": label, "color": "black", "vertical": True,
                                      "position_x": 0.86, "position_y": 0.2, "height": 0.6, "width": 0.06,
                                      "title_font_size": 16, "label_font_size": 14})
    if not lines and not edges:  # a slender solid seen from above: its outline, thick, in the same colours
        outline = body.extract_feature_edges(boundary_edges=False, non_manifold_edges=False, manifold_edges=False)
        if outline.n_points and label in outline.point_data:
            plotter.add_mesh(outline, scalars=label, cmap="viridis", clim=clim or (values.min(), values.max()),
                             line_width=6, render_lines_as_tubes=True, show_scalar_bar=False)
    modal = "displacement" not in mesh.point_data
    at = f"omega = {t:.6g} rad/s" if modal else f"t = {t:.6g} s"
    title = f"{label} at {at} (frame {index + 1} of {count})"
    title += f"\n{warp_by} drawn x{scale:g}" if warp_by else "\nundeformed"
    plotter.add_text(title, position="upper_edge", font_size=12, color="black")
    if fit:
        plotter.view_xy()  # the plane of rotation, looking down the axis
        plotter.reset_camera(bounds=body.bounds)  # fitted to the deformed body
    plotter.add_axes(color="black")


def _show(plotter, screenshot, source):
    """Open the window, or save the screenshot; the path written, or None."""
    if screenshot is None:
        plotter.show(title=f"flexdyn: {Path(source).parent.name}")
        return None
    path = Path(screenshot)
    path.parent.mkdir(parents=True, exist_ok=True)
    plotter.render()  # not show(): in a notebook that would display a picture of its own
    plotter.screenshot(str(path))
    return path


def _write_movie(movie, images, fps=20):
    """Write the rendered frames (RGB arrays) as an mp4 (imageio-ffmpeg) or an animated GIF (Pillow)."""
    path = Path(movie)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".gif":
        from PIL import Image

        first, *rest = [Image.fromarray(np.asarray(image)[..., :3]) for image in images]
        first.save(path, save_all=True, append_images=rest, duration=round(1000 / fps), loop=0)
        return path
    try:
        import imageio.v2 as imageio
        import imageio_ffmpeg  # noqa: F401  (the mp4 writer's backend)
    except ImportError as exc:
        raise ImportError("an mp4 movie needs imageio-ffmpeg: pip install flexdyn[viz]; or write a .gif") from exc
    with imageio.get_writer(path, fps=fps, codec="libx264", macro_block_size=8) as writer:
        for image in images:
            writer.append_data(np.asarray(image)[..., :3])
    return path
