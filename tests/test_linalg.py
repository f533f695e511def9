"""The linear-algebra layer against numpy/scipy on dense and sparse systems."""

import numpy as np
import pytest
import scipy.sparse as sp

from flexdyn.solvers.linalg import SMALL, solve


@pytest.mark.parametrize("n", [1, 5, SMALL, SMALL + 20])
def test_dense_solve_matches_numpy(n):
    rng = np.random.default_rng(n)
    J = rng.normal(size=(n, n)) + n * np.eye(n)
    r = rng.normal(size=n)
    assert np.allclose(solve(J.copy(), r), np.linalg.solve(J, r), rtol=1e-12, atol=1e-12)


def test_pivoting_handles_a_zero_leading_entry():
    J = np.array([[0.0, 1.0], [1.0, 0.0]])
    assert np.allclose(solve(J.copy(), np.array([2.0, 3.0])), [3.0, 2.0])


def test_sparse_solve_matches_dense():
    n = 50
    J = sp.diags([-1.0, 2.5, -1.2], [-1, 0, 1], shape=(n, n), format="csr")
    r = np.arange(n, dtype=float)
    assert np.allclose(solve(J, r), np.linalg.solve(J.toarray(), r))


@pytest.mark.parametrize("n", [3, SMALL + 1])
def test_singular_matrix_raises(n):
    J = np.ones((n, n))
    with pytest.raises(np.linalg.LinAlgError, match="singular"):
        solve(J, np.ones(n))
