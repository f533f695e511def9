"""The rigid motion of a scene's ``[motion]`` and ``[base]`` tables."""

from ..errors import SceneError
from . import motion as motions
from .moving_axis import Precession, TabulatedRotation
from .translation import HarmonicBase, TabulatedBase

__all__ = ["build_motion"]


def build_motion(scene):
    """The base motion of a scene: the rotation of ``[motion]`` and the origin path of ``[base]``.

    Raises
    ------
    SceneError
        For a table that cannot be read (missing columns, times that do not increase).
    """
    m = scene.motion
    if m.kind == "spinup":
        motion = motions.SpinUp(m.omega, m.spinup_time, m.axis)
    elif m.kind == "constant":
        motion = motions.ConstantSpin(m.omega, m.axis)
    elif m.kind == "none":
        motion = motions.NoMotion(m.axis)
    elif m.kind == "precession":
        motion = Precession(m.omega, m.axis, m.precession_axis, m.precession_rate, m.precession_ramp,
                            m.spinup_time)
    elif m.kind == "slew":
        motion = motions.Slew(m.slew_angle, m.slew_time, m.slew_axis)
    else:
        reader = motions.TabulatedSpin.from_csv if m.kind == "table" else TabulatedRotation.from_csv
        try:
            motion = reader(m.table, m.axis) if m.kind == "table" else reader(m.table)
        except (OSError, ValueError) as exc:
            raise SceneError(f"cannot read the spin table: {exc}", source=scene.source, key="motion.table")
    motion.with_base_acceleration(m.base_acceleration)
    return motion.with_base(_base_path(scene))


def _base_path(scene):
    """The origin path of ``[base]``, or None."""
    b = scene.base
    if b.kind == "harmonic":
        return HarmonicBase(b.amplitude, b.frequency)
    if b.kind == "table":
        try:
            return TabulatedBase.from_csv(b.table)
        except (OSError, ValueError) as exc:
            raise SceneError(f"cannot read the base table: {exc}", source=scene.source, key="base.table")
    return None
