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

__all__ = ["CHUNK_ENTRIES", "chunks", "scatter_add"]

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
