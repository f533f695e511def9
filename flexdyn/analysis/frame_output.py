"""Outputs in inertial components: the probes' positions ``r_G + A^T (X0 + u)`` and VTK displacements.

A run whose body frame follows the prescribed motion (the beam and solid paths; not the hub or
rigid paths, whose frame is an unknown) adds ``<probe>.X, <probe>.Y, <probe>.Z`` to
``history.csv``, and with ``output.vtk_frame = "inertial"`` writes the VTK displacement as
``r_G + A^T (X0 + u) - X0``, so that a warp by it shows the body turning and moving.
"""

import numpy as np

from ..errors import SceneError

__all__ = ["InertialView", "probe_origins"]


def probe_origins(scene):
    """Undeformed body-frame positions (n_probes, 3) of a scene's probes (m): a point probe's point,
    an arc-length probe's point on the centre line ``(root_x + s, 0, 0)`` (its section's centre)."""
    x0 = scene.root_x
    return np.array([at if isinstance(at, tuple) else (x0 + at, 0.0, 0.0) for at in scene.probes.values()],
                    dtype=float).reshape(-1, 3)


class InertialView:
    """The inertial outputs of a run, or nothing when the system's frame is not the prescribed motion.

    Parameters
    ----------
    scene : Scene
    system : model
        The discrete model; its frame follows ``motion`` when its ``frame_motion`` is ``motion``
        (:attr:`flexdyn.models.protocol.Model.frame_motion`).
    motion : flexdyn.kinematics.motion.RigidMotion
    """

    def __init__(self, scene, system, motion):
        self.motion = motion
        self.active = system.frame_motion is motion
        self.names = list(system.probe_names)
        self.origins = probe_origins(scene) if self.active else None
        if scene.output.vtk_frame == "inertial" and not self.active:
            raise SceneError("this path's frame is not the prescribed motion (its rotation is an unknown): "
                             "the VTK output is in body components only", source=scene.source,
                             key="output.vtk_frame")
        self.vtk_inertial = scene.output.vtk_frame == "inertial"

    @property
    def columns(self):
        """History columns after the displacements: ``<probe>.X, <probe>.Y, <probe>.Z`` per probe."""
        return [f"{name}.{c}" for name in self.names for c in "XYZ"] if self.active else []

    def positions(self, t, displacements):
        """Inertial positions (n_probes, 3), m, of the probes displaced by ``displacements`` (body, m)."""
        return self.motion.to_inertial(t, self.origins + displacements)

    def rows(self, T, displacements, Q):
        """A block's history rows (m, columns): per time of ``T`` (m,) the displacements (m, n_probes, 3), then
        (when active) the inertial positions, the block at once (``Q``, the rows' coordinates, is not needed here:
        :class:`flexdyn.analysis.system_output.SystemView` reads it)."""
        if not self.active:
            return displacements
        m, n = len(T), 3 * len(self.origins)  # n: explicit, for an empty block (m = 0) too
        D = np.reshape(displacements, (m, n // 3, 3))
        return np.concatenate([D.reshape(m, n), self.motion.to_inertial_rows(T, self.origins + D).reshape(m, n)],
                              axis=1)

    def vtk_fields(self, t, points, fields):
        """``(point_data, cell_data)`` with the displacement in the components of ``output.vtk_frame``."""
        point_data, cell_data = fields
        if self.vtk_inertial:
            point_data = dict(point_data)
            U = point_data["displacement"]
            point_data["displacement"] = self.motion.to_inertial(t, points + U) - points
        return point_data, cell_data

    @property
    def summary_facts(self):
        """No entries of its own in ``summary.json`` (a system's view adds each body's peaks)."""
        return {}

    def vtk_frames(self, out, system, every, cadence):
        """The run's VTK output (:class:`flexdyn.analysis.record.VTKFrames`: the model's one mesh)."""
        from .record import VTKFrames

        return VTKFrames(out, system, self, every, cadence)
