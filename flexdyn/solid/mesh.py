"""Meshes of the solid path: beam meshes generated from a scene, or any mesh meshio reads.

The body frame has the rotation axis through the origin along ``z``; a beam
runs along ``x`` from its root at ``x = c R`` (``c = +1`` outward, ``-1``
inward) to ``x = c R + L``, with the plane of rotation ``x-y``.  Every mesh
carries boundaries named ``root`` and ``tip`` (from the coordinates for a
generated mesh, from gmsh physical groups for a file) on which the supports act.
"""

import warnings

import numpy as np
from skfem import (ElementHex1, ElementHex2, ElementHexS2, ElementTetP1, ElementTetP2, MeshHex,
                   MeshTet)

from ..errors import SceneError

__all__ = ["ELEMENTS", "element_for", "section", "beam_mesh", "load_mesh"]

#: name -> (element class, default quadrature order, mesh family)
ELEMENTS = {
    "hex2": (ElementHex2, 5, "hex"),
    "hexs2": (ElementHexS2, 5, "hex"),
    "tetp2": (ElementTetP2, 4, "tet"),
    "hex1": (ElementHex1, 3, "hex"),
    "tetp1": (ElementTetP1, 2, "tet"),
}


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


def beam_mesh(scene):
    """A structured mesh of the beam of ``[body]``, with boundaries ``root`` and ``tip``."""
    depth, width, _ = section(scene)
    L = scene.body.length
    x0 = (1.0 if scene.body.pointing == "outward" else -1.0) * scene.body.root_radius
    n, m = scene.solid.elements, scene.solid.section_elements
    family = ELEMENTS[scene.solid.element][2]
    cls = MeshHex if family == "hex" else MeshTet
    mesh = cls.init_tensor(np.linspace(x0, x0 + L, n + 1), np.linspace(-depth / 2, depth / 2, m + 1),
                           np.linspace(-width / 2, width / 2, m + 1))
    tol = 1e-9 * L
    return mesh.with_boundaries({
        "root": lambda x: np.abs(x[0] - x0) < tol,
        "tip": lambda x: np.abs(x[0] - (x0 + L)) < tol,
    })


def load_mesh(path):
    """Read a mesh with meshio; gmsh physical groups become named boundaries."""
    from skfem.io.meshio import from_file

    try:
        mesh = from_file(path)
    except Exception as exc:  # meshio raises many kinds
        raise SceneError(f"cannot read the mesh {path}: {exc}", key="solid.mesh") from exc
    if not isinstance(mesh, (MeshHex, MeshTet)):
        raise SceneError(f"{path}: expected a hexahedral or tetrahedral mesh, got {type(mesh).__name__}",
                         key="solid.mesh")
    return mesh
