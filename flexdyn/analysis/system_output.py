"""A system run's inertial outputs: the probes' positions, one VTK series per body, each body's peaks.

The bodies' frames at a state come from the system (:meth:`flexdyn.models.protocol.Model.body_frames`:
attitude ``A`` and origin ``r`` of each, composed down the tree), and then

- ``history.csv`` adds ``<body>.<probe>.X, .Y, .Z``: ``r + A^T (X0 + u)``, the probe's undeformed place
  ``X0`` in its body's frame (:func:`flexdyn.analysis.frame_output.probe_origins` of the body's scene)
  displaced by ``u``;
- the VTK series (``--vtk``, ``output.vtk_every``, ``output.vtk_frames``) is one part per body, indexed by
  one ``solution.pvd`` (:class:`flexdyn.io.vtk.PartsSeries`; ``vtk/<body>_NNNNN.vtu``): each body's points
  are its undeformed mesh carried by its frame, ``r + A^T X0``, and its ``displacement`` the deformation
  ``A^T u`` (its ``velocity``, relative to its frame, likewise in inertial components; other fields in the
  body's components), so that the parts stand where the bodies are and a warp by ``displacement`` (at any
  scale: ``flexdyn view``) draws their deformation;
- ``summary.json`` adds ``bodies``: per body its ``model``, ``dofs`` and ``max_displacement`` (m, over the
  rows of ``history.csv``), and for a flexible body ``max_von_mises`` (Pa) and ``max_von_mises_at``
  (its time and undeformed body-frame point), as a single body's run has them.
"""

import numpy as np

from ..errors import SceneError
from .frame_output import probe_origins
from .record import VTKFrames

__all__ = ["SystemView"]

#: The point fields that are vectors in a body's components, written in inertial ones.
VECTORS = ("displacement", "velocity")
#: The body models with stresses.
STRESSED = ("beam", "solid", "reduced")
#: Rows of a block whose stresses are followed at once.
BLOCK = 64


class SystemView:
    """The inertial outputs of a system run (the :class:`flexdyn.analysis.frame_output.InertialView` of a
    system scene, :class:`flexdyn.scene.system.SystemScene`).

    Parameters
    ----------
    scene : flexdyn.scene.system.SystemScene
    system : flexdyn.models.system.SystemModel
    """

    active = False  # Result.positions: the positions need the joints' coordinates (history.csv has them)
    vtk_inertial = True

    def __init__(self, scene, system):
        if scene.output.vtk_frame == "body" and "output.vtk_frame" in scene.given:
            raise SceneError("a system's VTK series places each body in the inertial frame (its deformation in "
                             "inertial components); output.vtk_frame = 'body' is for one body",
                             source=scene.source, key="output.vtk_frame")
        self.system = system
        specs = {spec.name: spec for spec in scene.bodies}
        frames = system.body_frames(0.0, np.zeros(system.ndof))
        self.bodies = [(f.name, f.body, f.coordinates) for f in frames]
        self.models = {f.name: specs[f.name].model for f in frames}
        self.origins = [probe_origins(specs[f.name].scene) if specs[f.name].scene is not None and f.body.probe_names
                        else np.zeros((len(f.body.probe_names), 3)) for f in frames]
        self.names = list(system.probe_names)
        self._rows = []  # the rows whose stresses are not yet followed
        self.peaks = {f.name: {"model": self.models[f.name], "dofs": f.body.ndof, "max_displacement": 0.0,
                               **({"max_von_mises": 0.0, "max_von_mises_at": None}
                                  if self.models[f.name] in STRESSED else {})} for f in frames}

    @property
    def columns(self):
        """History columns after the displacements: ``<body>.<probe>.X, .Y, .Z`` per probe."""
        return [f"{name}.{c}" for name in self.names for c in "XYZ"]

    def positions(self, T, Q, displacements):
        """Inertial positions (m, n_probes, 3), m, of the probes displaced by ``displacements`` (m, n_probes, 3:
        each body's frame, in :attr:`names` order) at the recorded rows ``T`` (m,), ``Q`` (m, ndof)."""
        out, k = [], 0
        for frame, origins in zip(self.system.body_frames(T, Q), self.origins):
            n = len(origins)
            local = origins + displacements[:, k:k + n]
            out.append(frame.origin[:, None] + np.einsum("bpj,bji->bpi", local, frame.attitude))
            k += n
        return np.concatenate(out, axis=1) if out else np.zeros((len(T), 0, 3))

    def rows(self, T, displacements, Q):
        """A block's history rows (m, columns): the displacements (m, n_probes, 3), then the inertial positions;
        follows the peaks."""
        self._follow(T, Q)
        m = len(T)
        return np.concatenate([np.reshape(displacements, (m, -1)),
                               self.positions(T, Q, displacements).reshape(m, -1)], axis=1)

    def _follow(self, T, Q):
        """Each body's largest displacement over the rows ``Q``; its stresses a block of :data:`BLOCK` rows at
        a time (:meth:`flexdyn.models.protocol.Model.largest_peak_stress`, which takes the rows at once)."""
        for name, body, coordinates in self.bodies:
            peak = self.peaks[name]
            largest = body.max_displacement_history(np.ascontiguousarray(Q[:, coordinates]))
            peak["max_displacement"] = max(peak["max_displacement"], float(np.max(largest)))
        self._rows += [(t, np.array(q, dtype=float)) for t, q in zip(np.asarray(T, dtype=float).tolist(), Q)]
        if len(self._rows) >= BLOCK:
            self._stresses()

    def _stresses(self):
        if not self._rows:
            return
        times, Q = np.array([t for t, _ in self._rows]), np.array([q for _, q in self._rows])
        self._rows = []
        for name, body, coordinates in self.bodies:
            peak = self.peaks[name]
            if "max_von_mises" in peak:
                found = body.largest_peak_stress(Q[:, coordinates], peak["max_von_mises"])
                if found is not None:
                    k, value, position = found
                    peak["max_von_mises"] = float(value)
                    peak["max_von_mises_at"] = {"t": float(times[k]), "position": [float(x) for x in position]}

    @property
    def summary_facts(self):
        """``summary.json``'s ``bodies``: each body's peaks over the rows of ``history.csv``."""
        self._stresses()
        return {"bodies": self.peaks}

    def vtk_frames(self, out, system, every, cadence):
        """The VTK output of the run: one part per body (:class:`SystemFrames`)."""
        return SystemFrames(out, system, every, cadence)


class SystemFrames(VTKFrames):
    """The VTK series of a system: one part per body, in the inertial frame (the module's docstring)."""

    def __init__(self, out, system, every, cadence):
        from ..io.vtk import PartsSeries

        self.system, self.every, self.cadence = system, every, cadence
        frames = system.body_frames(0.0, np.zeros(system.ndof))
        geometry = [f.body.vtk_geometry() for f in frames]
        self.points = [np.asarray(points, dtype=float) for points, _ in geometry]
        self.series = PartsSeries(out, [(f.name, cells) for f, (_, cells) in zip(frames, geometry)], self.points)

    def write(self, rows):
        frames = self.system.body_frames(rows.t, rows.Q)  # the tree composed once for the rows
        for i, (t, q, v) in enumerate(zip(rows.t.tolist(), rows.Q, rows.V)):
            parts = []
            for frame, points in zip(frames, self.points):
                s, A = frame.coordinates, frame.attitude[i]
                point_data, cell_data = frame.body.vtk_fields(q[s], v[s])
                point_data = {k: (np.asarray(x) @ A if k in VECTORS else x) for k, x in point_data.items()}
                parts.append((frame.origin[i] + points @ A, point_data, cell_data))
            self.series.write(t, parts)
