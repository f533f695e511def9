"""The ledger: which scene keys each model kind reads, and what it refuses.

One scene drives several paths (``flexdyn run --model beam|solid|reduced|rigid``,
``compare``, ``modes``), so every key a user sets must be either read by the
chosen model or refused with exit 2; nothing is dropped silently.  `check` is
called once, before a model is built (`flexdyn.models.registry.build_model`):

- a refusal of the chosen kind whose predicate holds is exit 2 with its message
  (a value the model cannot represent: the planar beam's spin about x, the
  rigid body's prescribed rotation, ...);
- a key the user set (in the file or by ``--set``: `flexdyn.scene.Scene.given`)
  to a value other than its default, that the chosen kind does not read, is
  exit 2 naming the key, the model and the models that do read it;
- unless the key belongs to another kind's own table (``[beam]`` on a solid
  run, ``[solid]`` on a beam run, ``[reduced]``, ``[rigid]``): that is no error,
  and `unused` lists it for ``summary.json``, with every key set to its default
  that the model does not read.

Entry format
------------
`KINDS` maps a kind's name to a `Kind`::

    "beam3d": Kind("beam3d", "--model beam3d", reads=COMMON + beam3d.SCENE_KEYS,
                   own_tables=("beam3d",), refusals=(Refusal("key", predicate, "why"), ...)),

``reads`` are glob patterns on dotted keys (``"loads.tip_force"``,
``"beam.*"``; `fnmatch` rules), ``own_tables`` the tables only this path reads,
``refusals`` the values it cannot represent, each a `Refusal` whose predicate
takes the scene.  A new
model kind is one new entry (and its ``--model`` name in `kind_of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from fnmatch import fnmatchcase
from typing import Callable

from ..errors import SceneError
from .schema import BY_KEY

__all__ = ["COMMON", "KINDS", "Kind", "Refusal", "check", "kind_of", "readers", "unused"]


@dataclass(frozen=True)
class Refusal:
    """A value a model kind cannot represent: exit 2 naming ``key`` when ``when(scene)`` holds.

    Parameters
    ----------
    key : str
        The dotted key the message names.
    when : callable
        ``when(scene) -> bool``.
    reason : str or callable
        The message, or ``reason(scene) -> str``.
    """

    key: str
    when: Callable
    reason: str | Callable

    def message(self, scene):
        return self.reason(scene) if callable(self.reason) else self.reason


@dataclass(frozen=True)
class Kind:
    """What one model kind reads of a scene.

    Parameters
    ----------
    name : str
        The kind (a key of `KINDS`).
    label : str
        How messages name it (``--model beam``, ...).
    reads : tuple of str
        Glob patterns of the dotted keys it reads.
    own_tables : tuple of str
        Tables that only this path reads: on another path, `unused` lists their keys.
    refusals : tuple of Refusal
        The values it cannot represent, checked in this order.
    """

    name: str
    label: str
    reads: tuple
    own_tables: tuple = ()
    refusals: tuple = ()

    def reads_key(self, key):
        return any(fnmatchcase(key, pattern) for pattern in self.reads)


COMMON = ("title", "material.*", "time.*", "integrator.*", "solver.*", "limits.*", "output.*", "study.*",
          "probes.*")
"""What every kind reads: the material, the run's time, integrator, solver, outputs and probes."""

_ELSEWHERE = "run it on the solid path (--model solid) or the reduced 3D model (--model reduced)"


def _about_z(axis):
    return axis is not None and axis[0] == axis[1] == 0.0


def _table_z(path):
    """The Z column of a base table (CSV with the columns t,X,Y,Z); zeros when it cannot be read (the
    motion's reader, flexdyn.kinematics.translation.TabulatedBase, reports that)."""
    import numpy as np

    try:
        return np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, case_sensitive=True)["Z"])
    except (OSError, ValueError, TypeError):
        return np.zeros(1)


def _planar(key, when, what):
    """A refusal of the planar beam path: it turns about body z and deflects in the x-y plane only."""
    return Refusal(key, when, lambda s: f"{what(s)}: the planar beam path turns about body z and deflects in the "
                                        f"x-y plane only; " + _ELSEWHERE)


PLANAR = (
    _planar("motion.kind", lambda s: s.motion.kind in ("precession", "table3"),
            lambda s: f"motion.kind = {s.motion.kind!r} turns the rotation axis"),
    _planar("motion.slew_axis", lambda s: s.motion.kind == "slew" and not _about_z(s.motion.slew_axis),
            lambda s: f"a slew about {list(s.motion.slew_axis)} is not about z"),
    _planar("motion.axis", lambda s: s.motion.kind in ("spinup", "constant", "table") and not _about_z(s.motion.axis),
            lambda s: f"a spin about {list(s.motion.axis)} is not about z"),
    _planar("loads.gravity", lambda s: bool(s.loads.gravity[2]),
            lambda s: f"gravity {list(s.loads.gravity)} has a component along the rotation axis Z"),
    *(_planar(key, lambda s, key=key: len(s.value(key)) == 3 and bool(s.value(key)[2]),
              lambda s, key=key: f"{key} = {list(s.value(key))} has a z component")
      for key in ("loads.tip_force", "loads.line_load")),
    _planar("loads.traction", lambda s: bool(s.loads.traction),
            lambda s: "a traction on a mesh boundary needs a mesh"),
    _planar("loads.frame", lambda s: s.loads.frame == "inertial" and (any(s.loads.tip_force) or any(s.loads.line_load)),
            lambda s: "a dead (inertial) load turns in the body frame"),
    _planar("motion.base_acceleration", lambda s: bool(s.motion.base_acceleration[2]),
            lambda s: f"the base acceleration {list(s.motion.base_acceleration)} has a Z component"),
    _planar("base.amplitude", lambda s: s.base.kind == "harmonic" and bool(s.base.amplitude[2] and s.base.frequency[2]),
            lambda s: f"the base shakes along Z (amplitude {list(s.base.amplitude)})"),
    _planar("base.table", lambda s: s.base.kind == "table" and bool(_table_z(s.base.table).any()),
            lambda s: "the base table moves along Z"),
)
"""What the planar beam path (Weng & Greenwood's Eq. 67 in the x-y plane) cannot represent."""


def _hub(key, when, why):
    return Refusal(key, when,
                   lambda s: f"not supported with a torque-driven hub (hub.torque = {s.hub.torque!r}): {why}")


HUB = (
    _hub("loads.gravity", lambda s: any(s.loads.gravity) and not s.hub.free, "gravity needs hub.free = true"),
    _hub("motion.base_acceleration", lambda s: any(s.motion.base_acceleration), "G moves only with hub.free"),
    _hub("base.kind", lambda s: s.base.kind != "none", "G moves only with hub.free"),
    _hub("motion.axis", lambda s: tuple(s.motion.axis) != (0.0, 0.0, 1.0), "the hub turns about +z"),
)
"""What a torque-driven hub (flexdyn.models.hub) cannot represent."""

PRESCRIBED_SPIN = (
    Refusal("hub.torque", lambda s: s.hub.torque != "prescribed",
            "a torque-driven hub needs the beam path (--model beam)"),
)
"""The 3D paths turn by a prescribed motion only."""

_FLEXIBLE = ("body.*", "supports.*", "motion.*", "base.*", "hub.torque", "initial.*", "terms.*", "loads.*")
_HUB_KEYS = ("hub.torque", "hub.inertia", "hub.initial_speed", "hub.torque_value", "hub.torque_table", "hub.kp",
             "hub.kd", "hub.feedforward", "hub.free")
_SOLID_KEYS = tuple(f"body.{name}" for name in ("length", "area", "inertia", "root_radius", "pointing"))
_MESH_KEYS = tuple(f"solid.{name}" for name in ("mesh", "element", "elements", "grading", "section_elements",
                                                 "section", "quadrature"))

KINDS = {
    "beam": Kind("beam", "--model beam", COMMON + _FLEXIBLE + ("beam.*",), ("beam",), PLANAR),
    "hub": Kind("hub", "--model beam with a torque-driven hub (hub.torque)", COMMON + _FLEXIBLE + _HUB_KEYS
                + ("beam.*",), ("beam",), HUB + PLANAR),
    "free": Kind("free", "--model beam with a free-floating hub (hub.free = true)",
                 COMMON + _FLEXIBLE + _HUB_KEYS + ("hub.mass", "hub.initial_velocity", "beam.*"), ("beam",),
                 HUB + PLANAR),
    "solid": Kind("solid", "--model solid", COMMON + _SOLID_KEYS + _FLEXIBLE[1:] + ("solid.*",), ("solid",),
                  PRESCRIBED_SPIN),
    "reduced": Kind("reduced", "--model reduced", COMMON + _SOLID_KEYS + _FLEXIBLE[1:] + ("solid.*", "reduced.*"),
                    ("reduced",), PRESCRIBED_SPIN),
    "rigid": Kind("rigid", "--model rigid", COMMON + _SOLID_KEYS + _MESH_KEYS
                  + ("motion.kind", "motion.base_acceleration", "base.*", "hub.torque", "loads.*", "rigid.*"),
                  ("rigid",), PRESCRIBED_SPIN + (
                      Refusal("motion.kind", lambda s: s.motion.kind != "none",
                              lambda s: f"the rigid path moves under its own inertia, got motion.kind = "
                                        f"{s.motion.kind!r}: set it to 'none' and give rigid.angular_velocity"),)),
}
"""Every model kind: what it reads, its own tables, what it refuses."""


def kind_of(scene, model):
    """The ledger's kind of ``flexdyn run --model MODEL`` on ``scene`` (the beam's hub variants by ``[hub]``).

    Raises
    ------
    SceneError
        For an unknown model.
    """
    if model == "beam" and scene.hub.torque != "prescribed":
        return "free" if scene.hub.free else "hub"
    if model in ("beam", "solid", "reduced", "rigid"):
        return model
    raise SceneError(f"unknown model {model!r}; expected one of beam, solid, reduced or rigid",
                     source=scene.source, key="--model")


def _set_to_default(scene, key):
    return scene.value(key) == BY_KEY[key].default


def _owned_elsewhere(kind, key):
    table = key.partition(".")[0]
    return any(table in other.own_tables for other in KINDS.values() if other.name != kind.name) \
        and table not in kind.own_tables


def check(scene, model):
    """Exit 2 (`SceneError`) for what the chosen model would drop or cannot represent.

    Parameters
    ----------
    scene : flexdyn.scene.Scene
    model : str
        The ``--model`` name (``beam``, ``solid``, ``reduced``, ``rigid``).

    Raises
    ------
    SceneError
        Naming the key: a refusal's message, or that the model does not read it and which models do.
    """
    kind = KINDS[kind_of(scene, model)]
    for refusal in kind.refusals:
        if refusal.when(scene):
            raise SceneError(refusal.message(scene), source=scene.source, key=refusal.key)
    for key in scene.given:
        if kind.reads_key(key) or _owned_elsewhere(kind, key) or _set_to_default(scene, key):
            continue
        raise SceneError(f"not read by {kind.label}; read by {readers(key)}", source=scene.source, key=key)


def readers(key):
    """The models that read ``key``, as a message names them (a beam variant only when the plain beam does not)."""
    labels = {}
    for kind in KINDS.values():
        if kind.reads_key(key):
            labels.setdefault(kind.label.split(" with ")[0], kind.label)
    return ", ".join(labels.values()) or "no model"


def unused(scene, model):
    """The keys the user set that ``model`` does not read: another path's own tables, and keys set to their
    default (``summary.json``'s ``unused``), in table order."""
    if model == "system":  # a system reads its own tables; each body's scene is checked on its body's kind
        return []
    kind = KINDS[kind_of(scene, model)]
    return [key for key in scene.given if not kind.reads_key(key)]
