"""Element entries into a fixed sparse pattern, a chunk of elements at a time.

The element tangents of a 27-node hexahedron are 81 x 81; all of them at once
on a mesh of 160,000 unknowns are 0.3 GB, and the kernel's temporaries several
times that.  :func:`chunks` cuts the elements into groups of bounded size, and
:func:`scatter_add` adds one group's entries into the CSR data at precomputed
positions, so that peak memory grows with the matrix and not with the
element-tangent temporaries.
"""

import numpy as np

try:
    from numba import njit
except ImportError:  # the numpy form below serves without numba
    njit = None

__all__ = ["CHUNK_ENTRIES", "chunks", "scatter_add", "positions"]

#: Element-tangent entries evaluated at once (32 MB of float64; about 600 Hex2 elements).
CHUNK_ENTRIES = 4_000_000


def chunks(elements, entries_per_element, size=None):
    """Slices of ``range(elements)`` with at most ``size`` (default :data:`CHUNK_ENTRIES`) entries each,
    at least one element."""
    step = max(1, (size or CHUNK_ENTRIES) // entries_per_element)
    return [slice(start, min(start + step, elements)) for start in range(0, elements, step)]


def _scatter_add(data, positions, values, scale):
    """``data[positions[j]] += scale * values[j]`` for every ``positions[j] >= 0``."""
    for j in range(positions.size):
        p = positions[j]
        if p >= 0:
            data[p] += scale * values[j]


_compiled = njit("void(float64[::1], int32[::1], float64[::1], float64)", cache=True)(_scatter_add) if njit else None


def scatter_add(data, positions, values, scale=1.0):
    """Add ``scale * values`` into ``data`` at ``positions`` (int32; -1 drops an entry: a fixed dof)."""
    values = np.ascontiguousarray(values, dtype=float).ravel()
    if _compiled is not None:
        _compiled(data, positions, values, scale)
        return
    keep = positions >= 0
    data += scale * np.bincount(positions[keep], weights=values[keep], minlength=data.size)


def _positions(dofs, free_index, indptr, indices, out):
    """``out`` (int32, row-major over each element's entries): where the entry (a, b) of each
    element's matrix lands in the CSR data, -1 for a fixed dof; a binary search in the row."""
    nel, size = dofs.shape
    j = 0
    for e in range(nel):
        for a in range(size):
            row = free_index[dofs[e, a]]
            for b in range(size):
                col = free_index[dofs[e, b]]
                if row < 0 or col < 0:
                    out[j] = -1
                else:
                    lo, hi = indptr[row], indptr[row + 1]
                    while lo < hi:
                        mid = (lo + hi) // 2
                        if indices[mid] < col:
                            lo = mid + 1
                        else:
                            hi = mid
                    out[j] = lo
                j += 1


_compiled_positions = njit("void(int64[:, ::1], int64[::1], int32[::1], int32[::1], int32[::1])",
                           cache=True)(_positions) if njit else None


def positions(dofs, free_index, indptr, indices):
    """CSR data positions of the entries of element matrices (row-major over each element's
    ``(a, b)``), -1 where a row or column is a fixed dof (``free_index`` -1).

    Parameters
    ----------
    dofs : (nel, size) int array
        The element's dofs (before elimination of the fixed ones).
    free_index : (n,) int array
        Free coordinate of each dof, -1 for a fixed one.
    indptr, indices : int32 arrays
        The CSR pattern, holding every entry (sorted column indices in each row).
    """
    out = np.empty(dofs.size * dofs.shape[1], dtype=np.int32)
    if _compiled_positions is not None:
        _compiled_positions(np.ascontiguousarray(dofs, dtype=np.int64), np.asarray(free_index, dtype=np.int64),
                            indptr, indices, out)
        return out
    size = dofs.shape[1]
    rows = free_index[np.repeat(dofs, size, axis=1).ravel()]
    cols = free_index[np.tile(dofs, (1, size)).ravel()]
    n = indptr.size - 1
    stored = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr)) * n + indices  # sorted row-major keys
    out[:] = np.where((rows >= 0) & (cols >= 0), np.searchsorted(stored, rows * n + cols), -1)
    return out
