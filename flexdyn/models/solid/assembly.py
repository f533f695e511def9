"""Element entries into a fixed sparse pattern, a chunk of elements at a time.

The element tangents of a 27-node hexahedron are 81 x 81; all of them at once
on a mesh of 160,000 unknowns are 0.3 GB, and the kernel's temporaries several
times that.  :func:`chunks` cuts the elements into groups of bounded size, and
:func:`scatter_add` adds one group's entries into the CSR data at precomputed
positions, so that peak memory grows with the matrix and not with the
element-tangent temporaries.

The set-up's own memory is bounded the same way: :func:`pattern` builds the CSR
pattern from the node graph (a node's neighbours at a time, no global arrays of
entry keys), :func:`positions` writes the int32 scatter maps into slices of one
array, and :func:`scatter_blocks` adds the 3x3 blocks of ``kron(M, B)`` (the
inertia terms) without temporaries of the blocks' size.  Without numba, the
pattern's loops run in Python (slow on large meshes).
"""

import numpy as np

try:
    from numba import njit
except ImportError:  # the numpy forms below (and the pattern's Python loops) serve without numba
    njit = None

__all__ = ["CHUNK_ENTRIES", "chunks", "scatter_add", "positions", "pattern", "scatter_blocks"]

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


def _find(indptr, indices, row, col):
    """Where ``(row, col)`` is in the CSR data: a binary search in the row's sorted columns."""
    lo, hi = indptr[row], indptr[row + 1]
    while lo < hi:
        mid = (lo + hi) // 2
        if indices[mid] < col:
            lo = mid + 1
        else:
            hi = mid
    return lo


if njit:  # compiled before the loops below that call it
    _find = njit(cache=True)(_find)


def _positions(rows, cols, free_index, indptr, indices, out):
    """``out`` (int32, row-major over each block's entries): where the entry (a, b) of each block, the
    row dof ``rows[e, a]`` and the column dof ``cols[e, b]``, lands in the CSR data, -1 for a fixed dof."""
    nel, nrows = rows.shape
    ncols = cols.shape[1]
    j = 0
    for e in range(nel):
        for a in range(nrows):
            row = free_index[rows[e, a]]
            for b in range(ncols):
                col = free_index[cols[e, b]]
                out[j] = -1 if row < 0 or col < 0 else _find(indptr, indices, row, col)
                j += 1


_compiled_positions = njit("void(int64[:, ::1], int64[:, ::1], int64[::1], int32[::1], int32[::1], int32[::1])",
                           cache=True)(_positions) if njit else None


def positions(dofs, free_index, indptr, indices, columns=None, out=None):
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
    columns : (nel, size_c) int array, optional
        Column dofs of rectangular blocks (``dofs`` then holds their row dofs); default ``dofs``.
    out : (nel * size * size_c,) int32 array, optional
        Where to write the positions (a slice of a larger array: no copy).
    """
    columns = dofs if columns is None else columns
    nel, size = dofs.shape
    width = columns.shape[1]
    out = np.empty(nel * size * width, dtype=np.int32) if out is None else out
    if _compiled_positions is not None:
        _compiled_positions(np.ascontiguousarray(dofs, dtype=np.int64), np.ascontiguousarray(columns, dtype=np.int64),
                            np.asarray(free_index, dtype=np.int64), indptr, indices, out)
        return out
    rows = free_index[np.repeat(dofs, width, axis=1).ravel()]
    cols = free_index[np.tile(columns, (1, size)).ravel()]
    n = indptr.size - 1
    stored = np.repeat(np.arange(n, dtype=np.int64), np.diff(indptr)) * n + indices  # sorted row-major keys
    out[:] = np.where((rows >= 0) & (cols >= 0), np.searchsorted(stored, rows * n + cols), -1)
    return out


def _node_graph(elements, element_ptr, element_list, ptr, out):
    """The nodes that share an element with each node (itself included).  With ``out`` empty: their
    counts into ``ptr[1:]``; else: node ``I``'s, sorted, into ``out[ptr[I]:ptr[I + 1]]``.
    ``element_ptr``, ``element_list``: the elements of each node (CSR)."""
    nodes = element_ptr.size - 1
    mark = np.full(nodes, -1, dtype=np.int64)  # the last node that listed each node
    fill = out.size > 0
    for node in range(nodes):
        k = ptr[node] if fill else 0
        for j in range(element_ptr[node], element_ptr[node + 1]):
            for other in elements[element_list[j]]:
                if mark[other] != node:
                    mark[other] = node
                    if fill:
                        out[k] = other
                    k += 1
        if fill:
            out[ptr[node]:k].sort()
        else:
            ptr[node + 1] = k


def _dof_rows(node_ptr, neighbours, free_index, indptr, indices):
    """The CSR pattern of the free dofs from the node graph (dof ``3 node + component``).  With ``indices``
    empty: each free row's length into ``indptr[1:]``; else: its columns, sorted (``free_index``
    increases with the dof), into ``indices[indptr[row]:indptr[row + 1]]``."""
    fill = indices.size > 0
    row = 0
    for node in range(node_ptr.size - 1):
        for i in range(3):
            if free_index[3 * node + i] < 0:
                continue
            k = indptr[row] if fill else 0
            for j in range(node_ptr[node], node_ptr[node + 1]):
                for c in range(3):
                    col = free_index[3 * neighbours[j] + c]
                    if col >= 0:
                        if fill:
                            indices[k] = col
                        k += 1
            if not fill:
                indptr[row + 1] = k
            row += 1


if njit:
    _node_graph = njit("void(int64[:, ::1], int64[::1], int64[::1], int64[::1], int32[::1])", cache=True)(_node_graph)
    _dof_rows = njit("void(int64[::1], int32[::1], int64[::1], int64[::1], int32[::1])", cache=True)(_dof_rows)


def _two_passes(fill, size):
    """``(ptr, out)`` of a CSR structure that ``fill(ptr, out)`` counts (``out`` empty) then fills."""
    ptr = np.zeros(size + 1, dtype=np.int64)
    fill(ptr, np.empty(0, dtype=np.int32))
    np.cumsum(ptr, out=ptr)
    out = np.empty(ptr[-1], dtype=np.int32)
    fill(ptr, out)
    return ptr, out


def pattern(elements, free_index):
    """CSR pattern (``indptr``, ``indices``, int32) of the free dofs that share an element.

    Built from the node graph, a node's neighbours at a time, so that the memory it takes is that of
    the pattern itself: every dof of a node couples with every dof of the nodes it shares an element
    with (the pattern is the node graph's, in 3x3 blocks), less the fixed dofs.

    Parameters
    ----------
    elements : (nel, nloc) int array
        The nodes of each element.
    free_index : (3 nodes,) int array
        Free coordinate of each dof (``3 node + component``), -1 for a fixed one; increasing over the
        free dofs.
    """
    elements = np.ascontiguousarray(elements, dtype=np.int64)
    free_index = np.ascontiguousarray(free_index, dtype=np.int64)
    nodes = free_index.size // 3
    order = np.argsort(elements.ravel(), kind="stable")  # the element entries, grouped by node
    element_ptr = np.zeros(nodes + 1, dtype=np.int64)
    element_ptr[1:] = np.cumsum(np.bincount(elements.ravel(), minlength=nodes))
    element_list = order // elements.shape[1]
    node_ptr, neighbours = _two_passes(lambda p, o: _node_graph(elements, element_ptr, element_list, p, o), nodes)
    rows = int(np.count_nonzero(free_index >= 0))
    indptr, indices = _two_passes(lambda p, o: _dof_rows(node_ptr, neighbours, free_index, p, o), rows)
    if indptr[-1] > np.iinfo(np.int32).max:
        raise ValueError(f"{indptr[-1]} matrix entries: more than int32 indices hold")
    return indptr.astype(np.int32), indices


def _scatter_blocks(data, positions, values, block):
    """``data[positions[9 m + 3 i + k]] += values[m] * block[3 i + k]`` for every position >= 0."""
    for m in range(values.size):
        for j in range(9):
            p = positions[9 * m + j]
            if p >= 0:
                data[p] += values[m] * block[j]


_compiled_blocks = njit("void(float64[::1], int32[::1], float64[::1], float64[::1])",
                        cache=True)(_scatter_blocks) if njit else None


def scatter_blocks(data, positions, values, block):
    """Add ``kron(S, block)`` into ``data``: ``S`` a scalar matrix of the nodes (its entries ``values``),
    ``block`` a 3x3 matrix, ``positions`` (int32, nine for each entry of ``S``, row-major over the
    block, -1 for a fixed dof) where each product lands (:func:`positions` of each entry's 3 row
    and 3 column dofs)."""
    block = np.ascontiguousarray(block, dtype=float).ravel()
    values = np.ascontiguousarray(values, dtype=float)
    if _compiled_blocks is not None:
        _compiled_blocks(data, positions, values, block)
        return
    keep = positions >= 0
    data += np.bincount(positions[keep], weights=np.outer(values, block).ravel()[keep], minlength=data.size)
