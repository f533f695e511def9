"""The solid's assembly in chunks of elements: the same residual and tangent as scikit-fem's
assembly of the SVK forms, whatever the chunk size (:mod:`flexdyn.models.solid.assembly`)."""

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import asm

from flexdyn.kinematics.motion import NoMotion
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
    assert len(model._chunks) == -(-8 // elements_per_chunk)
    U = np.random.default_rng(3).normal(size=(model.nodes, 3)) * 0.02
    z = np.zeros(U.size)
    r, K = model.evaluate(0.0, U.ravel(), z, z, 1.0, 0.0, 0.0)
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
    scipy's CSR indexing of a matrix whose data are the positions themselves; fixed dofs give -1."""
    if not compiled:
        monkeypatch.setattr(assembly, "_compiled_positions", None)
    dofs = np.array([[0, 1, 3], [1, 2, 3]])
    free_index = np.array([0, -1, 1, 2])  # dof 1 fixed
    indptr = np.array([0, 2, 5, 8], dtype=np.int32)  # every entry the elements touch
    indices = np.array([0, 2, 0, 1, 2, 0, 1, 2], dtype=np.int32)
    out = assembly.positions(dofs, free_index, indptr, indices)
    marker = sp.csr_matrix((np.arange(8.0), indices, indptr), shape=(3, 3))
    for e in range(2):
        for a in range(3):
            for b in range(3):
                r, c = free_index[dofs[e, a]], free_index[dofs[e, b]]
                expected = -1 if r < 0 or c < 0 else int(marker[r, c])
                assert out[9 * e + 3 * a + b] == expected
