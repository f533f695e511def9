"""VTK time series: one ``.vtu`` file per output time (per part: each body of a system), indexed by ``solution.pvd``.

pyvista and ParaView read the ``.pvd`` collection as a time series.  The index is
rewritten atomically after every frame, so an interrupted run leaves a valid
series of the frames written so far.  Times are written exactly (shortest
round-trip decimal), and linear cells are put in VTK's positive orientation
(scikit-fem's tetrahedra come in either), so cell volumes and face normals are
right in ParaView and pyvista.
"""

import os
from pathlib import Path

import numpy as np

__all__ = ["VTKSeries", "PartsSeries"]


class VTKSeries:
    """Writes ``DIR/solution.pvd`` and ``DIR/vtk/frame_NNNNN.vtu`` (meshio, binary VTU).

    Parameters
    ----------
    directory : path
        Output folder; ``vtk/`` is made inside it.
    points : (n, 3) array
        Undeformed positions in the body frame (m).
    cells : list of (str, array)
        meshio cell blocks, for example ``[("line", connectivity)]``; ``tetra``,
        ``tetra10`` and ``hexahedron`` cells of negative volume are renumbered
        (the cell order, and so the cell data, is kept).
    """

    def __init__(self, directory, points, cells):
        import meshio

        self._meshio = meshio
        self.directory = Path(directory)
        (self.directory / "vtk").mkdir(parents=True, exist_ok=True)
        self.points = np.asarray(points, dtype=float)
        self.cells = [(kind, _positive(kind, self.points, np.asarray(data))) for kind, data in cells]
        self.frames = []

    def write(self, t, point_data, cell_data=None):
        """Add the frame at time ``t`` (s) with point (and cell) data arrays."""
        name = f"vtk/frame_{len(self.frames):05d}.vtu"
        mesh = self._meshio.Mesh(self.points, self.cells, point_data=point_data,
                                 cell_data={k: [v] for k, v in (cell_data or {}).items()})
        mesh.write(self.directory / name, file_format="vtu")
        self.frames.append((t, name))
        self._write_index()

    def _write_index(self):
        write_index(self.directory, [(t, 0, name) for t, name in self.frames])


class PartsSeries:
    """Writes ``DIR/solution.pvd`` and ``DIR/vtk/<part>_NNNNN.vtu``: one series per part (a system's
    bodies), each part its own mesh whose points may move from frame to frame; the index names each file's
    part (``part="k"``), so that ParaView and pyvista read a multiblock of the parts at each time.

    Parameters
    ----------
    directory : path
    parts : list of (str, list of (str, array))
        Each part's name and meshio cell blocks (as :class:`VTKSeries`'s ``cells``).
    points : list of (n_k, 3) arrays
        Each part's points, on which the cells' orientation is taken.
    """

    def __init__(self, directory, parts, points):
        import meshio

        self._meshio = meshio
        self.directory = Path(directory)
        (self.directory / "vtk").mkdir(parents=True, exist_ok=True)
        self.names = [name for name, _ in parts]
        self.cells = [[(kind, _positive(kind, np.asarray(x, dtype=float), np.asarray(data))) for kind, data in cells]
                      for (_, cells), x in zip(parts, points)]
        self.rows, self.count = [], 0

    def write(self, t, frames):
        """Add the frame at time ``t`` (s): per part ``(points, point_data, cell_data)``."""
        for k, (name, cells, (points, point_data, cell_data)) in enumerate(zip(self.names, self.cells, frames)):
            file = f"vtk/{name}_{self.count:05d}.vtu"
            mesh = self._meshio.Mesh(np.asarray(points, dtype=float), cells, point_data=point_data,
                                     cell_data={key: [value] for key, value in (cell_data or {}).items()})
            mesh.write(self.directory / file, file_format="vtu")
            self.rows.append((t, k, file))
        self.count += 1
        write_index(self.directory, self.rows)


def write_index(directory, rows):
    """``directory/solution.pvd`` of ``rows`` ``(t, part, file)``, written atomically."""
    lines = "\n".join(f'    <DataSet timestep="{float(t)!r}" part="{part}" file="{name}"/>' for t, part, name in rows)
    text = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
            f"  <Collection>\n{lines}\n  </Collection>\n</VTKFile>\n")
    path = Path(directory) / "solution.pvd"
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="ascii")
    os.replace(tmp, path)


#: Renumbering that reverses a cell's orientation, by meshio cell type.
_FLIP = {
    "tetra": [0, 2, 1, 3],
    "tetra10": [0, 2, 1, 3, 6, 5, 4, 7, 9, 8],  # edges 01 <-> 02, 13 <-> 23
    "hexahedron": [4, 5, 6, 7, 0, 1, 2, 3],      # bottom face <-> top face
}


def _positive(kind, points, cells):
    """``cells`` with those of negative orientation renumbered (tetrahedra, trilinear hexahedra)."""
    if kind not in _FLIP or cells.size == 0:
        return cells
    x = points[cells]
    # the triple product at node 0 along the edges to nodes 1, 2 (tet) or 1, 3 (hex), and 3 (tet) or 4 (hex)
    a, b, c = (1, 2, 3) if kind.startswith("tetra") else (1, 3, 4)
    volume = np.einsum("ij,ij->i", np.cross(x[:, a] - x[:, 0], x[:, b] - x[:, 0]), x[:, c] - x[:, 0])
    out = cells.copy()
    flip = volume < 0
    out[flip] = cells[flip][:, _FLIP[kind]]
    return out
