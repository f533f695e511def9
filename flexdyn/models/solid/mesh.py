"""Meshes of the solid path: beam meshes generated from a scene, or any mesh meshio reads.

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

__all__ = ["ELEMENTS", "REDUCED_ORDER", "boundary_area", "element_for", "section", "beam_mesh", "load_mesh",
           "hex_grid", "disk_mesh",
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
    """``(depth_y, width_z, density)`` of a generated beam section.

    ``square``: side ``(12 I)^(1/4)`` (the same ``EI``), density ``rho A / side^2``
    (the same ``rho A``); ``rectangle``: the literal section of ``A`` and ``I``,
    ``depth = sqrt(12 I / A)`` in the plane of rotation, ``width = A / depth``.
    """
    A, I, rho = scene.body.area, scene.body.inertia, scene.material.density
    if scene.solid.section == "square":
        side = (12.0 * I) ** 0.25
        return side, side, rho * A / side**2
    depth = (12.0 * I / A) ** 0.5
    return depth, A / depth, rho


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


def beam_mesh(scene):
    """A structured mesh of the beam of ``[body]``, with boundaries ``root`` and ``tip``; a warning when the
    default square (solid.section) stands in for a section that is not square under out-of-plane loads."""
    depth, width, _ = section(scene)
    literal = (12.0 * scene.body.inertia / scene.body.area) ** 0.5
    why = out_of_plane(scene) if scene.solid.section == "square" else None
    if why and abs(literal - scene.body.area / literal) > 1e-6 * literal:
        warnings.warn(f"solid.section = 'square' (the default) stands in for the {literal:.4g} x "
                      f"{scene.body.area / literal:.4g} m section of body.area and body.inertia, of the same EI in the "
                      f"plane of rotation but not out of it, and {why}: set solid.section = 'rectangle'",
                      stacklevel=3)
    L = scene.body.length
    x0 = scene.root_x
    n, m = scene.solid.elements, scene.solid.section_elements
    family = ELEMENTS[scene.solid.element][2]
    cls = MeshHex if family == "hex" else MeshTet
    ratio = scene.solid.grading ** (1.0 / max(n - 1, 1))  # geometric growth from root to tip
    lengths = np.cumsum(np.r_[0.0, ratio ** np.arange(n)])
    mesh = cls.init_tensor(x0 + L * lengths / lengths[-1], np.linspace(-depth / 2, depth / 2, m + 1),
                           np.linspace(-width / 2, width / 2, m + 1))
    tol = 1e-9 * L
    return mesh.with_boundaries({
        "root": lambda x: np.abs(x[0] - x0) < tol,
        "tip": lambda x: np.abs(x[0] - (x0 + L)) < tol,
    })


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
        from skfem import MeshHex2

        mesh = MeshHex2.from_mesh(mesh)
        x = mesh.doflocs.copy()
        angle = np.arctan2(x[1], x[0])
        # nodes half-way round an element are chords' midpoints: put them on the circle
        half = np.rint(angle / (step / 2)).astype(int) % 2 == 1
        scale = np.where(half, 1.0 / np.cos(step / 2), 1.0)
        x[0] *= scale
        x[1] *= scale
        mesh = MeshHex2(x, mesh.t)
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
