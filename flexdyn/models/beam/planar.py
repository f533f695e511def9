"""What the planar beam path can represent: a rotation about body z and drivers in the x-y plane.

:func:`refuse_non_planar` turns every other driver of a scene into a :class:`SceneError` (exit 2)
that names the key and the path that handles it, instead of dropping its out-of-plane part.
"""

import numpy as np

from ...errors import SceneError

__all__ = ["refuse_non_planar"]

ELSEWHERE = "run it on the solid path (--model solid) or the reduced 3D model (--model reduced)"


def _about_z(axis):
    return axis is not None and axis[0] == axis[1] == 0.0


def refuse_non_planar(scene, motion):
    """Raise :class:`SceneError` for the first driver of ``scene`` (and its built ``motion``) out of the plane.

    The plane is the body's x-y plane; the rotation must be about body z (``motion.axis`` or
    ``motion.slew_axis`` along plus or minus z), gravity, loads and the base's motion without a z
    component, the loads fixed in the body frame.
    """
    m, loads, base = scene.motion, scene.loads, scene.base

    def refuse(key, what):
        raise SceneError(f"{what}: the planar beam path turns about body z and deflects in the x-y plane only; "
                         + ELSEWHERE, source=scene.source, key=key)

    if m.kind in ("precession", "table3"):
        refuse("motion.kind", f"motion.kind = {m.kind!r} turns the rotation axis")
    if m.kind == "slew" and not _about_z(m.slew_axis):
        refuse("motion.slew_axis", f"a slew about {list(m.slew_axis)} is not about z")
    if m.kind in ("spinup", "constant", "table") and not _about_z(m.axis):
        refuse("motion.axis", f"a spin about {list(m.axis)} is not about z")
    if loads.gravity[2]:
        refuse("loads.gravity", f"gravity {list(loads.gravity)} has a component along the rotation axis Z")
    for key in ("tip_force", "line_load"):
        value = getattr(loads, key)
        if len(value) == 3 and value[2]:
            refuse(f"loads.{key}", f"loads.{key} = {list(value)} has a z component")
    if loads.traction:
        refuse("loads.traction", "a traction on a mesh boundary needs a mesh")
    if loads.frame == "inertial" and (any(loads.tip_force) or any(loads.line_load)):
        refuse("loads.frame", "a dead (inertial) load turns in the body frame")
    if m.base_acceleration[2]:
        refuse("motion.base_acceleration", f"the base acceleration {list(m.base_acceleration)} has a Z component")
    if base.kind == "harmonic" and base.amplitude[2] and base.frequency[2]:
        refuse("base.amplitude", f"the base shakes along Z (amplitude {list(base.amplitude)})")
    if base.kind == "table" and np.any(_table_z(motion)):
        refuse("base.table", "the base table moves along Z")


def _table_z(motion):
    """The Z positions of the motion's tabulated base path (flexdyn.kinematics.translation.TabulatedBase)."""
    from ...kinematics.translation import PathSum, TabulatedBase

    paths = motion.path.paths if isinstance(motion.path, PathSum) else [motion.path] if motion.path else []
    return np.concatenate([p.positions[:, 2] for p in paths if isinstance(p, TabulatedBase)] or [np.zeros(1)])
