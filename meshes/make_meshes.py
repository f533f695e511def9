"""Write the mesh files of ``meshes/`` (run from the repository root: ``python meshes/make_meshes.py``).

Every mesh is in body-frame coordinates (m), the rotation axis being ``z``
through the origin; every boundary is a named group, read back by
:func:`flexdyn.models.solid.load_mesh` (``solid.mesh`` in a scene):

``ex1_beam_hex.msh``
    The beam of Weng & Greenwood's Example 1 as the solid path models it: L = 10 m
    along ``x`` from the root at ``x = 0``, a square section of side
    ``(12 I)^(1/4)`` with ``I = 2e-7 m^4`` (the beam's ``EI``), centred on the
    ``x`` axis; 10 x 1 x 1 trilinear hexahedra (use ``solid.element = "hex2"``,
    which adds the quadratic nodes).  gmsh 2.2 ASCII, physical surfaces ``root``
    (``x = 0``) and ``tip`` (``x = L``), physical volume ``beam``.  It is, node
    for node, the mesh ``beam_mesh`` generates with ``solid.elements = 10`` and
    ``solid.section_elements = 1``; ``tests/test_solid_meshes.py`` checks that the
    two give the same solution, and that a renumbered copy agrees to round-off.
``ex1_beam_hex.vtu``
    The same mesh as VTK XML; the boundaries travel as scikit-fem's
    ``skfem:b:NAME`` cell data (one bit per cell face), which scikit-fem and
    so ``load_mesh`` decode, but other readers show only as integer fields.
``disk_hex.msh``
    A thin annular disk in the plane of rotation ``x-y``, centred on the axis:
    hole radius 0.2 m, rim radius 1 m, thickness 0.02 m (mid-plane ``z = 0``);
    8 radial elements graded 10:1 towards the hole, 32 around, 1 through the
    thickness; 27-node hexahedra with every node on its circle (curved
    geometry).  Physical surfaces ``inner`` (the hole), ``outer`` (the rim),
    ``top``, ``bottom``; volume ``disk``.  ``tests/test_solid_disk.py`` spins
    it against the plane-stress solution of a rotating disk.
``twisted_plate_hex.msh``
    A pre-twisted plate (a blade): span 1 m along ``x`` from the root at
    ``x = 0``, chord 0.1 m along ``y``, thickness 0.01 m, its section turned
    about the ``x`` axis linearly from 0 at the root to 30 degrees at the tip;
    20 x 4 x 1 trilinear hexahedra, physical surfaces ``root`` and ``tip``,
    volume ``plate``.

The gmsh files are the 2.2 ASCII format, which gmsh, meshio and scikit-fem all
read; scikit-fem names only physical groups of facets on the mesh boundary in
it.  An Abaqus ``.inp`` variant is not written: meshio can carry named facet
sets only as facet *elements* (which it types as ``CAX4P``, not a meaningful
Abaqus model), and it does not read Abaqus ``*SURFACE`` definitions.
"""

import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from skfem import MeshHex  # noqa: E402

from flexdyn.models.solid.mesh import disk_mesh, hex_grid, save_gmsh  # noqa: E402

#: Example 1 (Table 1): span (m) and second moment of area (m^4).
EX1_LENGTH, EX1_INERTIA = 10.0, 2.0e-7


def ex1_beam(elements=10, section_elements=1):
    """The Example 1 beam: hexahedra along ``x``, boundaries ``root`` and ``tip``.

    Built as ``beam_mesh`` builds it (``MeshHex.init_tensor``), so that the file
    numbers nodes and cells exactly as the generated mesh does.
    """
    side = (12.0 * EX1_INERTIA) ** 0.25
    s = np.linspace(-side / 2, side / 2, section_elements + 1)
    mesh = MeshHex.init_tensor(np.linspace(0.0, EX1_LENGTH, elements + 1), s, s)
    tol = 1e-9 * EX1_LENGTH
    return mesh.with_boundaries({
        "root": lambda p: np.abs(p[0]) < tol,
        "tip": lambda p: np.abs(p[0] - EX1_LENGTH) < tol,
    })


def disk():
    """The annular disk of ``disk_hex.msh``, boundaries ``inner``, ``outer``, ``top``, ``bottom``."""
    return disk_mesh(0.2, 1.0, 0.02, radial=8, circumferential=32, through=1, grading=10.0)


def twisted_plate(length=1.0, chord=0.1, thickness=0.01, twist_deg=30.0, elements=(20, 4, 1)):
    """A plate along ``x`` whose section turns linearly about ``x`` to ``twist_deg`` at the tip."""
    x = np.linspace(0.0, length, elements[0] + 1)
    y = np.linspace(-chord / 2, chord / 2, elements[1] + 1)
    z = np.linspace(-thickness / 2, thickness / 2, elements[2] + 1)
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    phi = np.radians(twist_deg) * X / length
    points = np.stack([X, Y * np.cos(phi) - Z * np.sin(phi), Y * np.sin(phi) + Z * np.cos(phi)], axis=-1)
    mesh = hex_grid(points)
    tol = 1e-9 * length
    return mesh.with_boundaries({
        "root": lambda p: np.abs(p[0]) < tol,
        "tip": lambda p: np.abs(p[0] - length) < tol,
    })


#: file name -> (builder, name of the physical volume)
MESHES = {
    "ex1_beam_hex.msh": (ex1_beam, "beam"),
    "disk_hex.msh": (disk, "disk"),
    "twisted_plate_hex.msh": (twisted_plate, "plate"),
}


def main(directory=HERE):
    """Write every mesh file into ``directory``; returns the paths written."""
    written = []
    for name, (build, volume) in MESHES.items():
        path = os.path.join(directory, name)
        save_gmsh(build(), path, volume=volume)
        written.append(path)
    path = os.path.join(directory, "ex1_beam_hex.vtu")
    ex1_beam().save(path)
    written.append(path)
    return written


if __name__ == "__main__":
    for path in main(sys.argv[1] if len(sys.argv) > 1 else HERE):
        print(f"{path}: {os.path.getsize(path) / 1024:.0f} KiB")
