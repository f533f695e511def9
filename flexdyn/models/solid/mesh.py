"""Meshes of the solid path: beam meshes generated from a scene, or any mesh meshio reads.

A generated beam sweeps its section along the span: the square or rectangle of ``body.area`` and
``body.inertia`` (``solid.section``), or a section by its shape and dimensions (``section.shape``: a
rectangle, a tube, an I, with the keys the beam3d path reads; :func:`beam_mesh`).

The body frame has the rotation axis through the origin along ``z``; a beam
runs along ``x`` from its root at ``x = c R`` (``c = +1`` outward, ``-1``
inward) to ``x = c R + L``, with the plane of rotation ``x-y``.  A generated
beam mesh carries boundaries named ``root`` and ``tip`` (from the
coordinates), on which the supports of a scene act; a mesh file carries the
boundaries its groups name (gmsh physical groups, see :func:`load_mesh`), and
needs ``root`` (and ``tip``) for a scene's supports.

:func:`hex_grid`, :func:`disk_mesh` and :func:`save_gmsh` build structured
hexahedral meshes and write them as gmsh files with named boundaries (the files
of ``meshes/``, written by ``meshes/make_meshes.py``).
"""

import contextlib
import io
import warnings

import numpy as np
from skfem import (ElementHex1, ElementHex2, ElementHexS2, ElementTetP1, ElementTetP2, FacetBasis, MeshHex,
                   MeshTet)

from ...errors import SceneError

__all__ = ["ELEMENTS", "REDUCED_ORDER", "TUBE_SECTORS", "boundary_area", "element_for", "section",
           "generated_section", "section_description", "out_of_plane", "square_warning", "beam_mesh",
           "section_blocks", "block_mesh", "tube_mesh", "section_points", "load_mesh", "hex_grid", "disk_mesh",
           "save_gmsh"]

#: name -> (element class, default quadrature order, mesh family)
ELEMENTS = {
    "hex2": (ElementHex2, 5, "hex"),
    "hexs2": (ElementHexS2, 5, "hex"),
    "tetp2": (ElementTetP2, 4, "tet"),
    "hex1": (ElementHex1, 3, "hex"),
    "tetp1": (ElementTetP1, 2, "tet"),
}

#: name -> exactness order of the reduced rule for the volumetric term (solid.volumetric = "reduced"):
#: 2x2x2 Gauss points on hexahedra of order 2, one point on hex1 and on tetrahedra of order 1, 4 on tetp2.
REDUCED_ORDER = {"hex2": 3, "hexs2": 3, "tetp2": 2, "hex1": 1, "tetp1": 1}


def boundary_area(mesh, name, key):
    """Area (m^2) of the boundary ``name`` of ``mesh``, on the mesh's own (possibly curved) geometry.

    ``key``: the scene key to name when the boundary does not exist.
    """
    facets = (mesh.boundaries or {}).get(name)
    if facets is None:
        raise SceneError(f"the mesh has no boundary named {name!r} (it has: "
                         f"{', '.join(mesh.boundaries or {}) or 'none'})", key=key)
    return float(FacetBasis(mesh, mesh.elem(), facets=facets).dx.sum())


def element_for(name, mesh):
    """The scikit-fem element of ``name``, checked against the mesh family; warns for linear ones."""
    cls, order, family = ELEMENTS[name]
    kind = "hex" if isinstance(mesh, MeshHex) else "tet" if isinstance(mesh, MeshTet) else None
    if kind != family:
        raise SceneError(f"element {name!r} needs a {family} mesh, got {type(mesh).__name__}",
                         key="solid.element")
    if name in ("hex1", "tetp1"):
        warnings.warn(f"solid.element = {name!r}: linear elements lock in bending; on the slender "
                      "Example 1 beam the tip deflection is 30 % to 99 % too small. Use hex2, hexs2 "
                      "or tetp2.", stacklevel=3)
    return cls(), order


def section(scene):
    """``(depth_y, width_z, density)`` of a generated beam section of ``body.area`` and ``body.inertia``.

    ``square``: side ``(12 I)^(1/4)`` (the same ``EI``), density ``rho A / side^2``
    (the same ``rho A``); ``rectangle``: the literal section of ``A`` and ``I``,
    ``depth = sqrt(12 I / A)`` in the plane of rotation, ``width = A / depth``.
    """
    A, I, rho = scene.body.area, scene.body.inertia, scene.material.density
    missing = [f"body.{name}" for name, value in (("area", A), ("inertia", I)) if value is None]
    if missing:
        raise SceneError(f"a generated beam mesh needs body.area and body.inertia, or a section.shape; missing "
                         f"{', '.join(missing)}", source=scene.source, key=missing[0])
    if scene.solid.section == "square":
        side = (12.0 * I) ** 0.25
        return side, side, rho * A / side**2
    depth = (12.0 * I / A) ** 0.5
    return depth, A / depth, rho


def generated_section(scene):
    """``(shape, dimensions, density)`` of the section a generated beam mesh sweeps along the span.

    ``section.shape`` by its dimensions (:func:`flexdyn.models.section_shape.shape_dimensions`, read as the
    beam3d path reads them) with rho of ``[material]``; else the rectangle of :func:`section`
    (``solid.section``), its ``width`` the depth in the plane of rotation (y), its ``height`` out of it (z).
    """
    if scene.section.shape is not None:
        from ..section_shape import body_section_unread, shape_dimensions

        body_section_unread(scene, "section.shape")
        shape, dimensions = shape_dimensions(scene)
        return shape, dimensions, scene.material.density
    depth, width, density = section(scene)
    return "rectangle", {"width": depth, "height": width}, density


def section_description(scene, generated=None):
    """What section the solid of ``scene`` meshes, a sentence for ``summary.json``'s ``section``: the mesh
    file's own, or ``generated`` (:func:`generated_section`'s ``(shape, dimensions, density)``) by its shape,
    dimensions (m) and density (kg/m^3), and the keys they come from."""
    if generated is None:
        return f"the mesh file's own (solid.mesh = {scene.solid.mesh})"
    shape, dimensions, density = generated
    sizes = ", ".join(f"{name} {value:.6g}" for name, value in dimensions.items())
    source = ("section.shape" if scene.section.shape is not None else
              f"solid.section = {scene.solid.section!r} of body.area and body.inertia")
    return f"{shape}: {sizes} m, density {density:.6g} kg/m^3 (from {source})"


def out_of_plane(scene):
    """What in the scene loads the beam out of the plane of rotation of a body-z spin (a sentence), or None:
    a z component of the tip force, line load, gravity or tractions, or a motion that turns about another axis."""
    loads, motion = scene.loads, scene.motion
    for name in ("tip_force", "line_load", "gravity"):
        value = getattr(loads, name)
        if value is not None and len(value) == 3 and value[2] != 0.0:
            return f"loads.{name} has a z component"
    if any(len(v) == 3 and v[2] != 0.0 for v in (loads.traction or {}).values()):
        return "loads.traction has a z component"
    if motion.kind in ("precession", "slew", "table3"):
        return f"motion.kind = {motion.kind!r} turns the body about another axis than z"
    if motion.axis is not None and (motion.axis[0] != 0.0 or motion.axis[1] != 0.0):
        return "motion.axis is not the body z axis"
    return None


def square_warning(scene, stacklevel=3):
    """Warn when the default square (``solid.section``) stands in for a section of ``body.area`` and
    ``body.inertia`` that is not square, under loads out of the plane of rotation (:func:`out_of_plane`): the
    square has the body's EI in the plane of rotation, not out of it.  The solid's generated mesh and the
    beam3d path's ``section.from = "solid"`` take that square."""
    if scene.section.shape is not None or scene.solid.section != "square" or None in (scene.body.area,
                                                                                        scene.body.inertia):
        return
    literal = (12.0 * scene.body.inertia / scene.body.area) ** 0.5
    why = out_of_plane(scene)
    if why and abs(literal - scene.body.area / literal) > 1e-6 * literal:
        warnings.warn(f"solid.section = 'square' (the default) stands in for the {literal:.4g} x "
                      f"{scene.body.area / literal:.4g} m section of body.area and body.inertia, of the same EI in the "
                      f"plane of rotation but not out of it, and {why}: set solid.section = 'rectangle', or give the "
                      f"section by its dimensions (section.shape)", stacklevel=stacklevel + 1)


#: Sectors of a generated tube's ring for each cell through its wall: 16 m for m = solid.section_elements.
TUBE_SECTORS = 16


def beam_mesh(scene):
    """A structured mesh of the beam of ``[body]`` and its section (:func:`generated_section`), with
    boundaries ``root`` and ``tip``; :func:`square_warning` when the default square stands in for the section.

    Across the section, ``m = solid.section_elements``: a rectangle has ``m x m`` cells; an I three blocks
    (two flanges and the web between them) that share their nodes, ``m x m`` cells on each of the seven
    rectangles the flanges' and web's edges cut it into; a tube a mapped ring of ``16 m`` sectors and ``m``
    cells across the wall, its nodes on the circles (27-node geometry) for hex2 and hexs2, a polygon of 16 m
    sides for hex1 and the tetrahedra (the hexahedra cut in six; its area 2.6 % small at m = 1, 0.16 % at m = 4).
    """
    square_warning(scene)
    shape, d, _ = generated_section(scene)
    L = scene.body.length
    x0 = scene.root_x
    n, m = scene.solid.elements, scene.solid.section_elements
    family = ELEMENTS[scene.solid.element][2]
    cls = MeshHex if family == "hex" else MeshTet
    ratio = scene.solid.grading ** (1.0 / max(n - 1, 1))  # geometric growth from root to tip
    lengths = np.cumsum(np.r_[0.0, ratio ** np.arange(n)])
    xs = x0 + L * lengths / lengths[-1]
    if shape == "tube":
        mesh = tube_mesh(xs, d["outer_diameter"] / 2, d["outer_diameter"] / 2 - d["wall"], TUBE_SECTORS * m, m,
                         family, quadratic=scene.solid.element in ("hex2", "hexs2"))
    else:
        ys, zs, material = section_blocks(shape, d)
        mesh = block_mesh(cls, xs, ys, zs, material, m)
    tol = 1e-9 * L
    return mesh.with_boundaries({
        "root": lambda x: np.abs(x[0] - x0) < tol,
        "tip": lambda x: np.abs(x[0] - (x0 + L)) < tol,
    })


def section_blocks(shape, d):
    """``(ys, zs, material)`` of a rectangle or an I (dimensions ``d``, m), centred on the beam's axis: the
    breakpoints in y (the plane of rotation) and in z, and which rectangles ``[ys[j], ys[j+1]] x [zs[k],
    zs[k+1]]`` are material (a bool array): all of a rectangle's; an I's but the two beside its web."""
    if shape == "rectangle":
        w, h = d["width"] / 2, d["height"] / 2
        return np.array([-w, w]), np.array([-h, h]), np.ones((1, 1), bool)
    b, h, tf, tw = d["width"] / 2, d["height"] / 2, d["flange"], d["web"] / 2
    material = np.ones((3, 3), bool)
    material[[0, 2], 1] = False
    return np.array([-b, -tw, tw, b]), np.array([-h, -h + tf, h - tf, h]), material


def block_mesh(cls, xs, ys, zs, material, m):
    """The ``cls`` (MeshHex or MeshTet) tensor mesh of nodes ``xs`` along the span and ``m`` equal cells on each
    interval of the breakpoints ``ys``, ``zs`` across it, keeping the cells of the ``material`` rectangles
    (:func:`section_blocks`): blocks that share the nodes of their common faces."""
    def subdivided(breaks):
        return np.concatenate([np.linspace(a, b, m + 1)[:-1] for a, b in zip(breaks[:-1], breaks[1:])] + [breaks[-1:]])

    mesh = cls.init_tensor(xs, subdivided(ys), subdivided(zs))
    if material.all():
        return mesh
    centre = mesh.p[:, mesh.t].mean(axis=1)
    keep = material[np.searchsorted(ys, centre[1]) - 1, np.searchsorted(zs, centre[2]) - 1]
    return cls(mesh.p, mesh.t[:, keep]).remove_unused_nodes()


def tube_mesh(xs, outer, inner, sectors, across, family="hex", quadratic=True):
    """A tube along x, centred on the x axis: nodes ``xs`` along it, a ring of ``sectors`` equal sectors (the first
    starting on +y) and ``across`` equal cells through the wall from radius ``inner`` to ``outer`` (m).

    ``family`` ``"hex"``: the mapped ring of hexahedra; ``"tet"``: each cut in six.  With ``quadratic`` (hexahedra
    only: scikit-fem's point finder, which the probes use, fails on curved tetrahedra), the 27-node geometry with
    every node on its circle (:func:`_on_circles`), else the polygon of the sectors' chords.
    """
    step = 2 * np.pi / sectors
    R, T, X = np.meshgrid(np.linspace(inner, outer, across + 1), step * np.arange(sectors), xs, indexing="ij")
    mesh = hex_grid(np.stack([X, R * np.cos(T), R * np.sin(T)], axis=-1), periodic=True)
    mesh = mesh if family == "hex" else mesh.to_meshtet()
    return _on_circles(mesh, step, (1, 2)) if quadratic else mesh


def _on_circles(mesh, step, axes):
    """The 27-node form (``MeshHex2``) of a trilinear ring of sectors ``step`` (rad) wide about the axis normal to
    the coordinates ``axes``: the nodes half-way round a sector, at the chords' midpoints, moved out onto their
    circles (by ``1 / cos(step / 2)``)."""
    from skfem import MeshHex2

    mesh = MeshHex2.from_mesh(mesh)
    x = mesh.doflocs.copy()
    a, b = axes
    half = np.rint(np.arctan2(x[b], x[a]) / (step / 2)).astype(int) % 2 == 1
    scale = np.where(half, 1.0 / np.cos(step / 2), 1.0)
    x[a] *= scale
    x[b] *= scale
    return MeshHex2(x, mesh.t)


def section_points(x, shape, d, points=4, sectors=TUBE_SECTORS):
    """``(points, weights)`` whose weighted mean is a probe's displacement at the span station ``x`` (m) of a
    generated section (:func:`generated_section`): the section mean.

    On a rectangle or an I, Gauss points (``points x points`` on each material rectangle of
    :func:`section_blocks`, weighted by its area): the mean over the section's area.  A tube's centre is no
    material point: its probe is the mean over the circle of the mid-wall radius, one point in each of the
    ``sectors`` sectors of its mesh (:func:`tube_mesh`) a hundredth of the sector past its first edge, where
    the circle's and the polygon's walls coincide but for 1e-3 of the radius.  Equally spaced, as the area mean
    they give the centre's displacement for any displacement linear over the section (its rigid motion).
    """
    if shape == "tube":
        radius = (d["outer_diameter"] - d["wall"]) / 2
        angle = 2 * np.pi * (np.arange(sectors) + 0.01) / sectors
        return (np.column_stack([np.full(sectors, x), radius * np.cos(angle), radius * np.sin(angle)]),
                np.ones(sectors))
    xi, wi = np.polynomial.legendre.leggauss(points)
    ys, zs, material = section_blocks(shape, d)
    pts, weights = [], []
    for j, k in zip(*np.nonzero(material)):
        (y0, y1), (z0, z1) = ys[j:j + 2], zs[k:k + 2]
        y, z = np.meshgrid((y0 + y1) / 2 + xi * (y1 - y0) / 2 * (1 - 1e-12),
                           (z0 + z1) / 2 + xi * (z1 - z0) / 2 * (1 - 1e-12), indexing="ij")
        pts.append(np.column_stack([np.full(y.size, x), y.ravel(), z.ravel()]))
        weights.append(np.outer(wi, wi).ravel() * (y1 - y0) * (z1 - z0) / 4)
    return np.concatenate(pts), np.concatenate(weights)


def load_mesh(path):
    """Read a hexahedral or tetrahedral mesh with meshio (gmsh ``.msh``, ``.vtu``, ``.inp``, ...).

    Named boundaries come from gmsh physical groups of facets (in 2.2 files
    only facets on the boundary of the mesh count; 4.1 files go through meshio's
    cell sets, which may also name interior facets), from meshio cell sets of
    facet cells (``quad``, ``triangle``), or from the ``skfem:b:NAME`` cell data
    that scikit-fem writes (``Mesh.save``).  Quadratic cells (``hexahedron27``,
    ``tetra10``) keep their curved geometry.

    Raises
    ------
    SceneError
        Naming the file, if it cannot be read, holds no hexahedra or tetrahedra,
        or mixes kinds of volume cells (scikit-fem would silently keep one).
    """
    import meshio
    from skfem.io.meshio import from_meshio

    said = io.StringIO()
    try:  # meshio prints (blank lines, its own "Error: ..."): keep it for the message, off the terminal
        with contextlib.redirect_stdout(said), contextlib.redirect_stderr(said):
            data = meshio.read(path)
    except (Exception, SystemExit) as exc:  # meshio raises many kinds, and exits on unreadable files
        told = " ".join(said.getvalue().split()).removeprefix("Error: ")
        reason = f"{type(exc).__name__}: {exc}" if str(exc) and not isinstance(exc, SystemExit) else \
            f"not a mesh meshio can read ({told})" if told else "not a mesh meshio can read"
        raise SceneError(f"cannot read the mesh {path}: {reason}", key="solid.mesh") from exc
    volumes = [kind for kind in data.cells_dict if kind in _VOLUME_CELLS]
    if not volumes:
        raise SceneError(f"{path}: expected a hexahedral or tetrahedral mesh, found only cells of type "
                         f"{', '.join(data.cells_dict) or 'none'}", key="solid.mesh")
    if len(volumes) > 1:
        raise SceneError(f"{path}: mixes volume cells of types {', '.join(volumes)}; a solid mesh "
                         "holds one kind", key="solid.mesh")
    try:
        # quadrilateral facets cannot be oriented (scikit-fem logs a warning); no support needs it
        mesh = from_meshio(data, ignore_orientation=True)
    except Exception as exc:
        raise SceneError(f"cannot convert the mesh {path}: {exc}", key="solid.mesh") from exc
    if not isinstance(mesh, (MeshHex, MeshTet)):
        raise SceneError(f"{path}: expected a hexahedral or tetrahedral mesh, got {type(mesh).__name__}",
                         key="solid.mesh")
    return mesh


#: meshio volume cells that scikit-fem reads (wedges have no element here).
_VOLUME_CELLS = ("hexahedron", "hexahedron27", "tetra", "tetra10", "wedge")


# -- building and writing meshes (meshes/make_meshes.py, the tests) ------------------


def hex_grid(points, periodic=False):
    """A trilinear hexahedral mesh of a structured grid of nodes.

    Parameters
    ----------
    points : (ni + 1, nj + 1, nk + 1, 3) array
        Node ``(i, j, k)`` of the grid (m); the cell ``(i, j, k)`` has the nodes
        ``i..i+1``, ``j..j+1``, ``k..k+1``.  ``(i, j, k)`` should be right-handed
        (positive Jacobians).
    periodic : bool
        The grid closes on itself in ``j`` (a ring): ``points`` then has ``nj``
        node planes in ``j``, and the cells of the last plane join ``j = 0``.

    Returns
    -------
    skfem.MeshHex
    """
    from skfem.io.meshio import HEX_MAPPING

    points = np.asarray(points, dtype=float)
    ni, nj, nk = points.shape[0] - 1, points.shape[1] - (0 if periodic else 1), points.shape[2] - 1
    index = np.arange(points.shape[0] * points.shape[1] * points.shape[2]).reshape(points.shape[:3])
    if periodic:
        index = np.concatenate([index, index[:, :1]], axis=1)
    i, j, k = (a.ravel() for a in np.meshgrid(np.arange(ni), np.arange(nj), np.arange(nk), indexing="ij"))
    # VTK/gmsh order: the k face counter-clockwise about +k, then the k+1 face
    corners = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    vtk = np.array([index[i + di, j + dj, k + dk] for di, dj, dk in corners])
    inverse = [HEX_MAPPING.index(n) for n in range(8)]
    return MeshHex(np.ascontiguousarray(points.reshape(-1, 3).T), np.ascontiguousarray(vtk[inverse]))


def disk_mesh(inner, outer, thickness, radial=8, circumferential=64, through=1, grading=1.0,
              quadratic=True):
    """A hexahedral annular disk in the ``x-y`` plane, centred on the ``z`` axis.

    Parameters
    ----------
    inner, outer : float
        Radii of the hole and of the rim (m), ``0 < inner < outer``.
    thickness : float
        Thickness (m); the mid-plane is ``z = 0``.
    radial, circumferential, through : int
        Elements along the radius, around, and through the thickness.
    grading : float
        Ratio of the outermost to the innermost radial element size (a geometric
        progression); above 1 refines towards the hole.
    quadratic : bool
        27-node geometry (``MeshHex2``) with every node on its circle; else
        trilinear cells, a polygonal disk.

    Returns
    -------
    skfem.MeshHex
        With boundaries ``inner`` (the hole), ``outer`` (the rim), ``top``
        (``z = +thickness/2``) and ``bottom``.
    """
    if not 0 < inner < outer:
        raise ValueError(f"need 0 < inner < outer, got {inner}, {outer}")
    if grading == 1.0:
        sizes = np.ones(radial)
    else:
        sizes = grading ** (np.arange(radial) / max(radial - 1, 1))
    r = inner + (outer - inner) * np.concatenate([[0.0], np.cumsum(sizes) / np.sum(sizes)])
    step = 2 * np.pi / circumferential
    theta = step * np.arange(circumferential)
    z = np.linspace(-thickness / 2, thickness / 2, through + 1)
    R, T, Z = np.meshgrid(r, theta, z, indexing="ij")
    mesh = hex_grid(np.stack([R * np.cos(T), R * np.sin(T), Z], axis=-1), periodic=True)
    if quadratic:
        mesh = _on_circles(mesh, step, (0, 1))
    tol = 1e-9 * outer
    middle = 0.5 * (inner + outer)

    def side(x):
        return np.abs(x[2]) < thickness / 2 - tol

    return mesh.with_boundaries({
        "inner": lambda x: side(x) & (np.hypot(x[0], x[1]) < middle),
        "outer": lambda x: side(x) & (np.hypot(x[0], x[1]) > middle),
        "top": lambda x: x[2] > thickness / 2 - tol,
        "bottom": lambda x: x[2] < -thickness / 2 + tol,
    })


def _cyclic(mesh, facets):
    """Facet vertices (nfacets, nverts) in cyclic order around each facet."""
    if facets.shape[1] == 3:
        return facets
    P = mesh.p[:, facets].transpose(1, 2, 0)  # (nf, 4, 3)
    c = P.mean(axis=1, keepdims=True)
    e1 = P[:, 0] - c[:, 0]
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    e2 = np.cross(n, e1)
    d = P - c
    angle = np.arctan2(np.einsum("fvi,fi->fv", d, e2), np.einsum("fvi,fi->fv", d, e1))
    return np.take_along_axis(facets, np.argsort(angle, axis=1), axis=1)


def save_gmsh(mesh, path, volume="body", binary=False):
    """Write a mesh as a gmsh 2.2 file with its boundaries as named physical surfaces.

    Every boundary of ``mesh.boundaries`` becomes a physical surface group of
    facet cells (``quad`` or ``triangle``, corner nodes only) with its name, and
    the cells a physical volume group named ``volume`` -- the form that gmsh
    writes and :func:`load_mesh` reads back (only facets on the boundary of the
    mesh; interior facets would be dropped on reading).  Quadratic meshes are
    written with their 27- or 10-node cells.
    """
    import meshio
    from skfem.io.meshio import to_meshio

    cells = to_meshio(mesh, encode_cell_data=False).cells
    kind = "quad" if isinstance(mesh, MeshHex) else "triangle"
    names = list(mesh.boundaries or {})
    blocks = [(c.type, c.data) for c in cells]
    physical = [np.full(len(c.data), len(names) + 1) for c in cells]
    geometrical = [np.full(len(c.data), 1) for c in cells]
    interior = set(np.flatnonzero(mesh.f2t[1] >= 0))
    for tag, name in enumerate(names, start=1):
        facets = np.asarray(mesh.boundaries[name])
        if interior & set(facets):
            raise ValueError(f"boundary {name!r} has interior facets, which gmsh files do not carry back")
        blocks.append((kind, _cyclic(mesh, mesh.facets[:, facets].T)))
        physical.append(np.full(facets.size, tag))
        geometrical.append(np.full(facets.size, tag))
    field_data = {name: np.array([tag, 2]) for tag, name in enumerate(names, start=1)}
    field_data[volume] = np.array([len(names) + 1, 3])
    out = meshio.Mesh(mesh.p.T, blocks, cell_data={"gmsh:physical": physical,
                                                   "gmsh:geometrical": geometrical},
                      field_data=field_data)
    meshio.write(path, out, file_format="gmsh22", binary=binary)
