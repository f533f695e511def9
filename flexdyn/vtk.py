"""VTK time series: one ``.vtu`` file per output time, indexed by ``solution.pvd``.

pyvista and ParaView read the ``.pvd`` collection as a time series.  The index is
rewritten atomically after every frame, so an interrupted run leaves a valid
series of the frames written so far.
"""

import os
from pathlib import Path

__all__ = ["VTKSeries"]


class VTKSeries:
    """Writes ``DIR/solution.pvd`` and ``DIR/vtk/frame_NNNNN.vtu`` (meshio, binary VTU).

    Parameters
    ----------
    directory : path
        Output folder; ``vtk/`` is made inside it.
    points : (n, 3) array
        Undeformed positions in the body frame (m).
    cells : list of (str, array)
        meshio cell blocks, for example ``[("line", connectivity)]``.
    """

    def __init__(self, directory, points, cells):
        import meshio

        self._meshio = meshio
        self.directory = Path(directory)
        (self.directory / "vtk").mkdir(parents=True, exist_ok=True)
        self.points, self.cells = points, cells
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
        rows = "\n".join(f'    <DataSet timestep="{t:.10g}" part="0" file="{name}"/>'
                         for t, name in self.frames)
        text = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n")
        path = self.directory / "solution.pvd"
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(text, encoding="ascii")
        os.replace(tmp, path)
