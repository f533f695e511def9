"""Mesh files on the solid path: the committed meshes of ``meshes/`` read back with their named
boundaries, give the same answers as the generated meshes, and bad files fail as scene errors.

The Example 1 beam file (10 x 1 x 1 hexahedra, gmsh 2.2) numbers its nodes as
``beam_mesh`` does, and must give the static tip deflection of the generated
mesh to 1e-10 (it gives it exactly).  A renumbered copy is the same
discretization with other round-off: it agrees to 1e-10 where the problem is
well conditioned (an axial tip load), and to the conditioning of the slender
beam under a lateral one (see ``test_renumbered_beam``).
"""

import importlib.util
import os

import meshio
import numpy as np
import pytest
from skfem import Basis, ElementHex2

from flexdyn.errors import SceneError
from flexdyn.solvers.linalg import solve
from flexdyn.kinematics.motion import NoMotion
from flexdyn.scene import load_scene
from flexdyn.models.solid import SolidModel, beam_mesh, load_mesh
from flexdyn.models.solid.mesh import hex_grid, save_gmsh, section

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(ROOT, "meshes")
EX1 = os.path.join(ROOT, "examples", "weng1992_ex1.toml")
BEAM = os.path.join(MESHES, "ex1_beam_hex.msh")
E, NU = 7.0e10, 0.4  # Table 1 (nu from E and G)


def make_meshes():
    spec = importlib.util.spec_from_file_location("make_meshes", os.path.join(MESHES, "make_meshes.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def ex1_scene(*overrides):
    return load_scene(EX1, ["solid.elements=10", "solid.section_elements=1", *overrides])


def static_tip(mesh, scene, force=(0.0, 1.0, 0.0)):
    """Linear static solution under a tip force (N) on ``tip``, clamped ``root``: (model, q)."""
    depth, width, density = section(scene)
    L = scene.body.length
    model = SolidModel(mesh, "hex2", density, E, NU, NoMotion(), {"root": "clamped"}, strain="linear",
                       probes={"tip": SolidModel.section_probe(L, depth, width)},
                       tractions={"tip": tuple(np.asarray(force) / (depth * width))})
    zero = np.zeros(model.ndof)
    r, K = model.evaluate(0.0, zero, zero, zero, 1.0, 0.0, 0.0)
    return model, solve(K, -r)


def by_position(model, q):
    """Nodal displacements sorted by the undeformed node positions (a numbering-free order)."""
    X = np.round(model.X, 12)
    order = np.lexsort(X.T[::-1])
    return X[order], model._full(q)[order]


def facet_sets(mesh):
    """Boundary name -> set of facets as sorted vertex-coordinate tuples (numbering-free)."""
    out = {}
    for name, facets in mesh.boundaries.items():
        corners = np.round(mesh.p[:, mesh.facets[:, np.asarray(facets)]], 12)  # (3, nverts, nf)
        out[name] = {tuple(sorted(map(tuple, corners[:, :, f].T))) for f in range(corners.shape[2])}
    return out


def test_beam_file_has_named_boundaries():
    mesh = load_mesh(BEAM)
    assert {"root", "tip"} <= set(mesh.boundaries)
    assert mesh.t.shape[1] == 10
    for name, x in (("root", 0.0), ("tip", 10.0)):
        facets = np.asarray(mesh.boundaries[name])
        assert facets.size == 1
        np.testing.assert_allclose(mesh.p[0, mesh.facets[:, facets]], x, atol=1e-12)
    side = (12 * 2e-7) ** 0.25
    np.testing.assert_allclose(np.ptp(mesh.p, axis=1), [10.0, side, side], rtol=1e-14)
    np.testing.assert_allclose(mesh.p[1:].mean(axis=1), 0.0, atol=1e-15)
    assert mesh.subdomains is not None and "beam" in mesh.subdomains


def test_beam_file_matches_generated_beam():
    """Tip deflection under a tip traction, clamped root, linear strain: file mesh = beam_mesh to 1e-10."""
    scene = ex1_scene()
    generated, q_gen = static_tip(beam_mesh(scene), scene)
    from_file, q_file = static_tip(load_mesh(BEAM), scene)
    assert from_file.ndof == generated.ndof
    tip_gen, tip_file = generated.probe(q_gen)[0, 1], from_file.probe(q_file)[0, 1]
    assert abs(tip_file - tip_gen) <= 1e-10 * abs(tip_gen)
    # the whole field, node by node
    X_gen, U_gen = by_position(generated, q_gen)
    X_file, U_file = by_position(from_file, q_file)
    np.testing.assert_array_equal(X_gen, X_file)
    assert np.max(np.abs(U_file - U_gen)) <= 1e-10 * np.max(np.abs(U_gen))
    # and it is a cantilever: Euler-Bernoulli P L^3 / (3 E I), 3.6 % stiffer with the fully clamped
    # root face (its Poisson contraction held) and one quadratic element across the section
    assert tip_gen == pytest.approx(10.0**3 / (3 * E * 2e-7), rel=0.05)


def test_beam_file_through_a_scene():
    """``solid.mesh`` in a scene: the resolved path reads, the root clamp finds its boundary."""
    scene = ex1_scene("solid.mesh = '../meshes/ex1_beam_hex.msh'").replace(solid__clamp="full")
    assert scene.solid.mesh == BEAM
    model = SolidModel.from_scene(scene, NoMotion())
    assert model.ndof == 3 * (21 * 3 * 3 - 9)  # 27-node hexes: 21 x 3 x 3 nodes, the root face fixed
    assert model.probe(np.zeros(model.ndof)).shape == (1, 3)


def renumbered_beam(scene, seed=1):
    """The Example 1 beam with x-major node numbering, then shuffled nodes and cells."""
    side = (12 * scene.body.inertia) ** 0.25
    s = np.linspace(-side / 2, side / 2, 2)
    X, Y, Z = np.meshgrid(np.linspace(0.0, 10.0, 11), s, s, indexing="ij")
    mesh = hex_grid(np.stack([X, Y, Z], axis=-1))
    rng = np.random.default_rng(seed)
    nodes, cells = rng.permutation(mesh.p.shape[1]), rng.permutation(mesh.t.shape[1])
    new_index = np.argsort(nodes)
    mesh = type(mesh)(mesh.p[:, nodes], new_index[mesh.t[:, cells]])
    return mesh.with_boundaries({"root": lambda x: np.abs(x[0]) < 1e-9,
                                 "tip": lambda x: np.abs(x[0] - 10.0) < 1e-9})


def test_renumbered_beam(tmp_path):
    """Any numbering, through save_gmsh and load_mesh: the same solution up to round-off.

    Round-off is all that differs, but the slender beam amplifies it: cond(K) is
    4.6e11 (10 elements, 1 across the section) and the lateral tip deflection is
    the softest mode.  The same K solved by SuperLU and by dense LU differs there
    by 4e-6 relative, and so do the two numberings (4e-6 measured): 2e-5 for the
    lateral loads.  The axial tip displacement is well conditioned (3e-12
    measured, 1e-10 asked); round-off still excites the bending modes a little
    in the rest of that field (8e-8 of the largest displacement measured, 1e-6
    asked).
    """
    scene = ex1_scene()
    path = str(tmp_path / "renumbered.msh")
    save_gmsh(renumbered_beam(scene), path)
    mesh = load_mesh(path)
    cases = (((1.0, 0.0, 0.0), 1e-10, 1e-6), ((0.0, 1.0, 0.0), 2e-5, 2e-5), ((0.0, 0.0, 1.0), 2e-5, 2e-5))
    for force, tip_rtol, field_rtol in cases:
        generated, q_gen = static_tip(beam_mesh(scene), scene, force)
        renumbered, q_new = static_tip(mesh, scene, force)
        c = int(np.argmax(np.abs(force)))
        tip_gen, tip_new = generated.probe(q_gen)[0, c], renumbered.probe(q_new)[0, c]
        assert abs(tip_new - tip_gen) <= tip_rtol * abs(tip_gen), force
        X_gen, U_gen = by_position(generated, q_gen)
        X_new, U_new = by_position(renumbered, q_new)
        np.testing.assert_array_equal(X_gen, X_new)
        assert np.max(np.abs(U_new - U_gen)) <= field_rtol * np.max(np.abs(U_gen)), force


def test_vtu_variant_carries_the_same_boundaries():
    msh, vtu = load_mesh(BEAM), load_mesh(os.path.join(MESHES, "ex1_beam_hex.vtu"))
    assert facet_sets(vtu) == facet_sets(msh)


def as_gmsh41(path_22, path_41, binary):
    """Rewrite a gmsh 2.2 file as gmsh 4.1 with entities (one per physical group), as gmsh writes it."""
    m = meshio.read(path_22)
    cells, physical, geometrical = [], [], []
    dim_tags = np.tile([3, 1], (len(m.points), 1))
    for block, phys, geom in zip(m.cells, m.cell_data["gmsh:physical"], m.cell_data["gmsh:geometrical"]):
        for tag in np.unique(geom):  # meshio's 4.1 writer takes one entity per cell block
            mine = geom == tag
            cells.append((block.type, block.data[mine]))
            physical.append(phys[mine])
            geometrical.append(geom[mine])
            if block.dim == 2:
                dim_tags[np.unique(block.data[mine])] = [2, tag]
    meshio.write(path_41, meshio.Mesh(m.points, cells, point_data={"gmsh:dim_tags": dim_tags},
                                      cell_data={"gmsh:physical": physical, "gmsh:geometrical": geometrical},
                                      field_data=m.field_data), file_format="gmsh", binary=binary)


@pytest.mark.parametrize("binary", [False, True])
def test_gmsh41_physical_groups(tmp_path, binary):
    """gmsh 4.1 files (the format gmsh writes today) name boundaries through meshio's cell sets."""
    path = tmp_path / "beam41.msh"
    as_gmsh41(BEAM, path, binary)
    assert path.read_bytes().splitlines()[1].startswith(b"4.1")
    assert facet_sets(load_mesh(str(path))) == facet_sets(load_mesh(BEAM))


def test_committed_meshes_are_current(tmp_path):
    """``python meshes/make_meshes.py`` regenerates exactly the committed meshes."""
    written = make_meshes().main(str(tmp_path))
    assert len(written) >= 4
    for path in written:
        new, old = load_mesh(path), load_mesh(os.path.join(MESHES, os.path.basename(path)))
        assert type(new) is type(old)
        np.testing.assert_array_equal(new.p, old.p)
        np.testing.assert_array_equal(new.t, old.t)
        assert facet_sets(new) == facet_sets(old)
    assert sum(os.path.getsize(os.path.join(MESHES, f)) for f in os.listdir(MESHES)) < 2e6


def test_twisted_plate():
    mesh = load_mesh(os.path.join(MESHES, "twisted_plate_hex.msh"))
    assert {"root", "tip"} <= set(mesh.boundaries)
    volume = Basis(mesh, ElementHex2()).dx.sum()
    assert volume == pytest.approx(1.0 * 0.1 * 0.01, rel=1e-3)  # twisting keeps each section's area
    # the tip face is the root face turned by 30 degrees about x
    nodes = {name: mesh.p[:, np.unique(mesh.facets[:, np.asarray(mesh.boundaries[name])])]
             for name in ("root", "tip")}
    c, s = np.cos(np.radians(-30.0)), np.sin(np.radians(-30.0))
    back = np.array([nodes["tip"][1] * c - nodes["tip"][2] * s, nodes["tip"][1] * s + nodes["tip"][2] * c])
    assert sorted(map(tuple, np.round(back.T, 12))) == sorted(map(tuple, np.round(nodes["root"][1:].T, 12)))


def test_missing_boundary_is_a_scene_error():
    mesh = load_mesh(os.path.join(MESHES, "disk_hex.msh"))
    with pytest.raises(SceneError, match="'root'"):
        SolidModel(mesh, "hex2", 7800.0, 2e11, 0.3, NoMotion(), {"root": "clamped"})
    with pytest.raises(SceneError, match="'hub'"):
        SolidModel(mesh, "hex2", 7800.0, 2e11, 0.3, NoMotion(), {"inner": "clamped"},
                   tractions={"hub": (1.0, 0.0, 0.0)})
    # through a scene: the supports name root, and the disk has none
    scene = ex1_scene("solid.mesh = '../meshes/disk_hex.msh'")
    with pytest.raises(SceneError, match="'root'") as error:
        SolidModel.from_scene(scene, NoMotion())
    assert "inner" in str(error.value)  # and it says which boundaries there are


@pytest.mark.parametrize("name, content", [
    ("notes.msh", "this is not a mesh\n"),
    ("table.csv", "t,omega\n0,1\n"),
    ("empty.vtu", ""),
])
def test_unreadable_file_is_a_scene_error(tmp_path, name, content):
    path = tmp_path / name
    path.write_text(content)
    with pytest.raises(SceneError, match="cannot read the mesh") as error:
        load_mesh(str(path))
    assert str(path) in str(error.value)
    assert error.value.key == "solid.mesh"


def test_surface_mesh_is_a_scene_error(tmp_path):
    path = tmp_path / "square.vtu"
    meshio.write(path, meshio.Mesh(np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]]),
                                   [("quad", np.array([[0, 1, 2, 3]]))]))
    with pytest.raises(SceneError, match="hexahedral or tetrahedral") as error:
        load_mesh(str(path))
    assert str(path) in str(error.value)


def test_mixed_cells_are_a_scene_error(tmp_path):
    points = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1],
                       [0, 1, 1], [0, 0, 2.0]])
    path = tmp_path / "mixed.vtu"
    meshio.write(path, meshio.Mesh(points, [("hexahedron", np.arange(8)[None]),
                                            ("tetra", np.array([[4, 5, 7, 8]]))]))
    with pytest.raises(SceneError, match="mixes"):
        load_mesh(str(path))


def test_save_gmsh_refuses_interior_facets(tmp_path):
    mesh = load_mesh(BEAM)
    mesh = mesh.with_boundaries({"middle": lambda x: np.abs(x[0] - 5.0) < 1e-9}, boundaries_only=False)
    with pytest.raises(ValueError, match="interior"):
        save_gmsh(mesh, str(tmp_path / "x.msh"))
