"""The solid's assembly in chunks of elements: the same residual and tangent as scikit-fem's
assembly of the SVK forms, whatever the chunk size; the CSR pattern from the node graph against
scipy's product of the element incidence; the mass blocks against scipy.sparse.kron; the whole
tangent with supports and frame factors against scikit-fem's forms
(:mod:`flexdyn.models.solid.assembly`)."""

import warnings

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import BilinearForm, MeshHex, MeshTet, asm

from flexdyn.kinematics.motion import NoMotion
from flexdyn.kinematics.rotations import skew
from flexdyn.models.solid import SolidModel, assembly, internal_force_form, tangent_form
from test_solid_model import E, NU, RHO, oracle_body, vector_basis


def body(volumetric):
    """test_solid_model's distorted 2x2x2 Hex2 cube, with full or selective reduced integration."""
    return SolidModel(oracle_body("hex2", "green").mesh, "hex2", RHO, E, NU, NoMotion(), {}, volumetric=volumetric)


@pytest.mark.parametrize("elements_per_chunk, volumetric", [(3, "full"), (1, "reduced")])
def test_chunked_assembly_matches_scikit_fem(monkeypatch, elements_per_chunk, volumetric):
    """8 Hex2 elements in chunks of 3 (an uneven last chunk): residual and tangent at a random finite
    displacement against scikit-fem's assembly of internal_force_form / tangent_form (round-off,
    1e-10 relative as in test_kernel_matches_scikit_fem_forms); with selective reduced integration,
    in chunks of one element against the single-chunk model (it has no scikit-fem oracle of its own)."""
    monkeypatch.setattr(assembly, "CHUNK_ENTRIES", elements_per_chunk * 81 ** 2)
    model = body(volumetric)
    U = np.random.default_rng(3).normal(size=(model.nodes, 3)) * 0.02
    z = np.zeros(U.size)
    r, K = model.evaluate(0.0, U.ravel(), z, z, 1.0, 0.0, 0.0)
    assert len(model._chunks) == -(-8 // elements_per_chunk)  # the pattern is made at the first tangent
    if volumetric == "full":
        vb, perm = vector_basis(model, "hex2")
        lam, mu = model.lame
        x = np.empty(vb.N)
        x[perm] = U.ravel()
        d = vb.interpolate(x)
        f_ref = asm(internal_force_form(lam, mu), vb, d=d)[perm]
        K_ref = asm(tangent_form(lam, mu), vb, d=d)[perm][:, perm]
    else:
        monkeypatch.setattr(assembly, "CHUNK_ENTRIES", 10 ** 9)
        f_ref, K_ref = body(volumetric).evaluate(0.0, U.ravel(), z, z, 1.0, 0.0, 0.0)
    assert np.abs(r - f_ref).max() <= 1e-10 * np.abs(f_ref).max()
    assert abs(K - K_ref).max() <= 1e-10 * abs(K_ref).max()


def test_scatter_add_drops_negative_positions():
    data = np.zeros(3)
    assembly.scatter_add(data, np.array([0, -1, 2, 0], dtype=np.int32), np.array([1.0, 5.0, 2.0, 3.0]), 2.0)
    assert data.tolist() == [8.0, 0.0, 4.0]


@pytest.mark.parametrize("compiled", [True, False], ids=["numba", "numpy"])
def test_positions_address_the_pattern(monkeypatch, compiled):
    """Each element entry's position holds its own (row, column) in the CSR pattern: checked against
    scipy's CSR indexing of a matrix whose data are the positions themselves; fixed dofs give -1.
    The same for rectangular blocks (other column dofs: the mass blocks)."""
    if not compiled:
        monkeypatch.setattr(assembly, "_compiled_positions", None)
    dofs = np.array([[0, 1, 3], [1, 2, 3]])
    free_index = np.array([0, -1, 1, 2])  # dof 1 fixed
    indptr = np.array([0, 2, 5, 8], dtype=np.int32)  # every entry the elements touch
    indices = np.array([0, 2, 0, 1, 2, 0, 1, 2], dtype=np.int32)
    marker = sp.csr_matrix((np.arange(8.0), indices, indptr), shape=(3, 3))
    columns = np.array([[3, 0], [2, 1]])  # rectangular blocks: rows dofs[e], columns columns[e]
    for cols in (dofs, columns):
        out = assembly.positions(dofs, free_index, indptr, indices, columns=cols)
        width = cols.shape[1]
        for e in range(2):
            for a in range(3):
                for b in range(width):
                    r, c = free_index[dofs[e, a]], free_index[cols[e, b]]
                    expected = -1 if r < 0 or c < 0 else int(marker[r, c])
                    assert out[3 * width * e + width * a + b] == expected


def supported_box(element, cells=(3, 2, 2)):
    """A box of ``cells`` hexahedra (or their tetrahedra), vertices moved at random off the clamped face
    x = 0 and within the floor z = 0: that face clamped, the floor held in z only (nodes with one dof
    fixed)."""
    cls = MeshTet if element.startswith("tet") else MeshHex
    mesh = cls.init_tensor(*[np.linspace(0.0, n / cells[1], n + 1) for n in cells])
    shift = np.random.default_rng(5).uniform(-0.08, 0.08, mesh.p.shape)
    shift[0, mesh.p[0] == 0.0] = 0.0
    shift[2, mesh.p[2] == 0.0] = 0.0
    mesh = cls(mesh.p + shift, mesh.t).with_boundaries({"root": lambda x: x[0] < 1e-12,
                                                        "floor": lambda x: x[2] < 1e-12})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # hex1 warns that it locks in bending
        return SolidModel(mesh, element, RHO, E, NU, NoMotion(), {"root": "clamped", "floor": "z"})


def free_index(model):
    index = np.full(3 * model.nodes, -1)
    index[model._free] = np.arange(model.ndof)
    return index


@pytest.mark.parametrize("compiled", [True, False], ids=["numba", "python"])
@pytest.mark.parametrize("element", ["hex2", "tetp2", "hex1"])
def test_pattern_is_the_element_incidence_product(monkeypatch, element, compiled):
    """The CSR pattern from the node graph is that of B^T B, B the (elements x free dofs) incidence
    built by scipy: every pair of free dofs that share an element, sorted in each row."""
    if not compiled:
        monkeypatch.setattr(assembly, "_node_graph", assembly._node_graph.py_func)
        monkeypatch.setattr(assembly, "_dof_rows", assembly._dof_rows.py_func)
    model = supported_box(element)
    index = free_index(model)
    elements = model.kernel.nodes
    indptr, indices = assembly.pattern(elements, index)
    dofs = index[(3 * elements[:, :, None] + np.arange(3)).reshape(len(elements), -1)]
    e, d = np.nonzero(dofs >= 0)
    B = sp.csr_matrix((np.ones(e.size), (e, dofs[e, d])), shape=(len(elements), model.ndof))
    ref = (B.T @ B).tocsr()
    ref.sort_indices()
    assert indptr.dtype == indices.dtype == np.int32
    np.testing.assert_array_equal(indptr, ref.indptr)
    np.testing.assert_array_equal(indices, ref.indices)


@pytest.mark.parametrize("compiled", [True, False], ids=["numba", "numpy"])
def test_mass_blocks_are_the_kronecker_product(monkeypatch, compiled):
    """scatter_blocks at the model's mass positions adds kron(M, B) on the free dofs, M scikit-fem's
    scalar mass and B a random 3x3 block: each entry M_IK B_ik exactly, against scipy.sparse.kron
    (one product each, so to the bit), and for each E_ik alone."""
    if not compiled:
        monkeypatch.setattr(assembly, "_compiled_blocks", None)
    model = supported_box("hex2")
    model._pattern()  # made at the first tangent
    free = model._free
    rng = np.random.default_rng(6)
    for block in [rng.normal(size=(3, 3))] + [np.eye(3)[:, [i]] @ np.eye(3)[[k]] for i in range(3) for k in range(3)]:
        data = np.zeros(model._nnz)
        assembly.scatter_blocks(data, model._mass_positions, model.scalar_mass.data, block)
        K = sp.csr_matrix((data, model._indices, model._indptr), shape=(model.ndof, model.ndof))
        ref = sp.kron(model.scalar_mass, block, format="csr")[free][:, free]
        assert abs(K - ref).max() == 0.0


@pytest.mark.parametrize("element", ["hex2", "tetp2"])
def test_supported_tangent_matches_scikit_fem(element):
    """The whole tangent cq dR/dq + cv dR/dv + ca dR/da with supports (a clamped face, a face held in z)
    and general frame factors, against scikit-fem's assembly of tangent_form plus the vector mass form
    rho (B u) . v, restricted to the free dofs: round-off (1e-10 relative, as above)."""
    model = supported_box(element, (2, 1, 1))
    vb, perm = vector_basis(model, element)
    lam, mu = model.lame
    rng = np.random.default_rng(7)
    U = np.zeros(3 * model.nodes)
    U[model._free] = rng.normal(size=model.ndof) * 0.02
    cq, cv, ca = 1.0, 0.3, 2.5
    factors = (2.0 * skew(rng.normal(size=3)), rng.normal(size=(3, 3)), rng.normal(size=(3, 3)), rng.normal(size=3))
    block = cv * factors[0] + cq * factors[1] + ca * np.eye(3)
    x = np.empty(vb.N)
    x[perm] = U
    mass = BilinearForm(lambda u, v, w: RHO * np.einsum("ik,k...,i...->...", block, np.asarray(u), np.asarray(v)))
    ref = (cq * asm(tangent_form(lam, mu), vb, d=vb.interpolate(x)) + asm(mass, vb))[perm][:, perm]
    ref = ref.tocsr()[model._free][:, model._free]
    z = np.zeros(model.ndof)
    _, K = model.evaluate_factors(factors, U[model._free], z, z, cq, cv, ca)
    assert abs(K - ref).max() <= 1e-10 * abs(ref).max()
