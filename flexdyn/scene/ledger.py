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
- unless the key is another kind's own (``[beam]`` and ``body.shear_coefficient``
  on a solid run, ``[solid]`` on a beam run, ``[reduced]``, ``[rigid]``), or it
  describes the chosen kind's geometry another path's way (a `Description`:
  ``[section]`` and ``body.reference_line``, the beam3d path's, on a 3D path
  whose mesh comes from a file, which is that geometry): that is no error, and
  `unused` lists it for ``summary.json``, with every key set to its default that
  the model does not read.

Two paths on one scene (``flexdyn compare --models A,B``) run each on the keys
it reads (`path_scene`): a key one of them reads is no error on the other,
whose scene goes without it, and ``compare.json`` lists, per path, the keys it
did not read; a key neither reads is exit 2 naming it.

Entry format
------------
`KINDS` maps a kind's name to a `Kind`::

    "beam3d": Kind("beam3d", "--model beam3d", reads=COMMON + SCENE_KEYS,
                   own=tuple(f"{table}.*" for table in OWN_TABLES),
                   refusals=(Refusal("key", lambda scene: ..., "why it cannot"), ...)),

(``SCENE_KEYS`` and ``OWN_TABLES`` copied from the model package).  ``reads``
are glob patterns on dotted keys (``"loads.tip_force"``, ``"beam.*"``;
`fnmatch` rules), ``own`` the patterns only this path reads (its own tables),
``refusals`` the values it cannot represent, each a `Refusal` whose predicate
takes the scene, and ``describes`` (optional) the `Description` of its geometry
that another path's keys may give.  A new model kind is one new entry; its name is its
``--model`` name (the beam's hub variants, chosen by ``[hub]``, are the
exception: `kind_of`), and `flexdyn.models.registry.CLASSES` names its class.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fnmatch import fnmatchcase
from typing import Callable

from ..errors import SceneError
from .schema import BY_KEY, PLAIN

__all__ = ["BODY_RUN_TABLES", "COMMON", "CONDITIONS", "KINDS", "MUST_GIVE", "Description", "Kind", "Refusal",
           "body_run_keys", "check", "conditions", "kind_of", "path_scene", "readers", "unused"]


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
class Description:
    """Keys another path reads that describe a kind's geometry its own way, when ``when(scene)`` holds: on
    that kind they are no error, and `unused` lists them (the beam3d path's ``[section]`` and
    ``body.reference_line`` on a solid meshed from a file: the file is the solid's geometry, and the keys
    are the same geometry as the beam3d path reads it, so that one scene holds both).

    Parameters
    ----------
    patterns : tuple of str
        Glob patterns of the dotted keys.
    when : callable
        ``when(scene) -> bool``.
    """

    patterns: tuple
    when: Callable

    def covers(self, scene, key):
        return any(fnmatchcase(key, pattern) for pattern in self.patterns) and self.when(scene)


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
    own : tuple of str
        Glob patterns of what only this path reads (its own tables: ``"beam.*"``): on another path
        they are no error, and `unused` lists them.
    refusals : tuple of Refusal
        The values it cannot represent, checked in this order.
    conditions : dict, optional
        More keys read only under a choice, for this kind (as `CONDITIONS`).
    describes : tuple of Description, optional
        Other paths' keys that describe this kind's geometry (no error, listed by `unused`).
    """

    name: str
    label: str
    reads: tuple
    own: tuple = ()
    refusals: tuple = ()
    conditions: dict = field(default_factory=dict)
    describes: tuple = ()

    def reads_key(self, key):
        return any(fnmatchcase(key, pattern) for pattern in self.reads)


COMMON = ("title", "material.*", "time.*", "integrator.*", "solver.*", "limits.*", "output.*", "study.*",
          "static.*", "probes.*")
"""What every kind reads: the material, the run's time, integrator, solver, outputs, static load steps and probes."""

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

BEAM3D = (
    Refusal("supports.root", lambda s: s.supports.root != "clamped",
            lambda s: f"the beam3d path is a cantilever, clamped at the root: got {s.supports.root!r}"),
    Refusal("supports.tip", lambda s: s.supports.tip != "free",
            lambda s: f"the beam3d path is a cantilever, free at the tip: got {s.supports.tip!r}"),
    Refusal("terms.drop", lambda s: "shear" in s.terms.drop,
            "the beam3d path has shear built in (its sections' GA); it cannot drop it"),
    Refusal("terms.strain", lambda s: s.terms.strain != "green",
            "the beam3d path is geometrically exact: terms.strain = 'linear' is the planar beam's"),
)
"""What the geometrically exact 3D beam (flexdyn.models.beam3d) cannot represent."""

_LOADS = ("loads.tip_force", "loads.line_load", "loads.frame", "loads.traction", "loads.gravity")
"""The loads of every flexible path (``loads.tip_moment`` needs sections: the beam3d path's)."""
_FLEXIBLE = ("supports.*", "motion.*", "base.*", "hub.torque", "initial.*", "terms.*", "damping.*") + _LOADS
"""What a flexible body reads besides its geometry: supports, motion, initial state, terms and loads."""
# -- damping and a quiet start (issue 22, item 4) --
QUIET_START = (
    Refusal("initial.state", lambda s: s.initial.state == "steady" and s.motion.kind != "constant",
            lambda s: f"initial.state = 'steady' is the equilibrium of a constant spin (motion.kind = 'constant'), "
                      f"got motion.kind = {s.motion.kind!r}: use 'static' for a body at rest at t = 0"),
    Refusal("initial.state", lambda s: s.initial.state == "static" and s.motion.kind == "constant",
            "the body spins at t = 0 (motion.kind = 'constant'): its equilibrium there is initial.state = 'steady'"),
    Refusal("initial.state", lambda s: s.initial.state != "rest" and s.initial.shape != "none",
            lambda s: f"initial.state = {s.initial.state!r} starts from an equilibrium: it cannot also be "
                      f"deflected by initial.shape = {s.initial.shape!r}"),
)
"""What the quiet start (an equilibrium at t = 0, flexdyn.analysis.simulate) cannot be."""
NO_DAMPING_ON_HUB = (
    *(Refusal(key, lambda s, key=key: s.value(key) != BY_KEY[key].default,
              f"{key} is not supported with a torque-driven hub: the damping of flexdyn.models.damping is in "
              "the beam's prescribed-motion residual") for key in ("damping.alpha", "damping.beta", "damping.ratios")),
    Refusal("initial.state", lambda s: s.initial.state != "rest",
            "initial.state is not supported with a torque-driven hub (its speed is an unknown)"),
)
"""What a torque-driven or free hub does not take of the damping and the quiet start."""
MODAL_DAMPING = (
    Refusal("damping.ratios", lambda s: bool(s.damping.ratios),
            "modal damping ratios need a model with few coordinates (--model beam, beam3d or reduced); the solid "
            "takes Rayleigh damping (damping.alpha, damping.beta)"),
)
"""The solid's modal damping: its eigenproblem would be the mesh's."""
_HUB = ("hub.torque", "hub.inertia", "hub.initial_speed", "hub.torque_value", "hub.torque_table", "hub.kp",
        "hub.kd", "hub.feedforward", "hub.free")
_BODY_3D = tuple(f"body.{name}" for name in ("length", "area", "inertia", "root_radius", "pointing"))
"""The body keys of the 3D paths (no shear coefficient: the solid has its shear built in)."""
_MESH = ("solid.mesh", "solid.section", "solid.quadrature")
"""The keys of the solid's mesh that the rigid body's mass properties depend on (the element and the
element counts change only the mesh it draws: the mass properties are exact on any of them)."""
# -- section shapes on the solid's generated mesh (issue 22 item 2, solidshapes) --
_SHAPE = ("section.shape", "section.width", "section.height", "section.outer_diameter", "section.wall",
          "section.flange", "section.web")
"""The keys of a section by its shape (flexdyn.models.beam3d.shapes), which the solid's generated mesh reads too."""
SHAPED_MESH = (
    Refusal("section.shape", lambda s: s.section.shape is not None and "solid.section" in s.given,
            lambda s: f"section.shape = {s.section.shape!r} gives the generated mesh's section: solid.section = "
                      f"{s.solid.section!r} (the section of body.area and body.inertia) cannot go with it"),
)
"""A section by its shape and the section of body.area and body.inertia, both given to the solid's generated mesh."""
_SHAPE_ON_GENERATED = {key: ("solid.mesh", ("",)) for key in _SHAPE}
"""The shape is read on a generated mesh only: with a mesh file it describes the file's geometry the beam's way
(`MESH_FILE_GEOMETRY`), accepted and listed in ``summary.json``'s ``unused``."""
# -- end of section shapes on the solid --
_BODY_BEAM = _BODY_3D + ("body.shear_coefficient",)
_BEAM_OWN = ("beam.*", "body.shear_coefficient")
_RIGID_COMMON = tuple(p for p in COMMON if p != "material.*") + ("material.density",)  # no elasticity
_PD_TARGET = {"motion.*": ("hub.torque", ("pd",))}  # a torque-driven hub reads [motion] as the PD law's target
# -- per-path keys: one scene for the beam3d path and a solid meshed from a file (issue 22, compare) --
MESH_FILE_GEOMETRY = (Description(("section.*", "body.reference_line"), lambda s: bool(s.solid.mesh)),)
"""The beam3d path's section and reference line on a 3D path whose mesh is a file: the same geometry, the beam's way."""

KINDS = {
    "beam": Kind("beam", "--model beam", reads=COMMON + _BODY_BEAM + _FLEXIBLE + ("beam.*",), own=_BEAM_OWN,
                 refusals=PLANAR + QUIET_START),
    "hub": Kind("hub", "--model beam with a torque-driven hub (hub.torque)",
                reads=COMMON + _BODY_BEAM + _FLEXIBLE + _HUB + ("beam.*",), own=_BEAM_OWN,
                refusals=HUB + PLANAR + NO_DAMPING_ON_HUB, conditions=_PD_TARGET),
    "free": Kind("free", "--model beam with a free-floating hub (hub.free = true)",
                 reads=COMMON + _BODY_BEAM + _FLEXIBLE + _HUB + ("hub.mass", "hub.initial_velocity", "beam.*"), own=_BEAM_OWN,
                 refusals=HUB + PLANAR + NO_DAMPING_ON_HUB, conditions=_PD_TARGET),
    "solid": Kind("solid", "--model solid", reads=COMMON + _BODY_3D + _FLEXIBLE + _SHAPE + ("solid.*",),
                  own=("solid.*",), refusals=PRESCRIBED_SPIN + QUIET_START + MODAL_DAMPING + SHAPED_MESH,
                  conditions=_SHAPE_ON_GENERATED, describes=MESH_FILE_GEOMETRY),
    "reduced": Kind("reduced", "--model reduced",
                    reads=COMMON + _BODY_3D + _FLEXIBLE + _SHAPE + ("solid.*", "reduced.*"),
                    own=("reduced.*",), refusals=PRESCRIBED_SPIN + QUIET_START + SHAPED_MESH,
                    conditions=_SHAPE_ON_GENERATED, describes=MESH_FILE_GEOMETRY),
    "rigid": Kind("rigid", "--model rigid", reads=_RIGID_COMMON + _BODY_3D + _MESH + _SHAPE + (
        "motion.kind", "motion.base_acceleration", "base.*", "hub.torque", *_LOADS, "rigid.*"),
                  own=("rigid.*",), conditions={"rigid.velocity": ("rigid.pinned", (False,)), **_SHAPE_ON_GENERATED},
                  refusals=PRESCRIBED_SPIN + SHAPED_MESH + (
                      Refusal("motion.kind", lambda s: s.motion.kind != "none",
                              lambda s: f"the rigid path moves under its own inertia, got motion.kind = "
                                        f"{s.motion.kind!r}: set it to 'none' and give rigid.angular_velocity"),),
                  describes=MESH_FILE_GEOMETRY),
    "beam3d": Kind("beam3d", "--model beam3d", reads=COMMON + _BODY_BEAM + (
        "body.reference_line", *(k for k in _FLEXIBLE if k != "loads.traction"), "loads.tip_moment", "beam3d.*",
        "section.*"),
                   own=("beam3d.*",),
                   refusals=PRESCRIBED_SPIN + BEAM3D + QUIET_START),  # [section] is physics: refused elsewhere
    # (but on a solid meshed from a file, MESH_FILE_GEOMETRY)
}
"""Every model kind: what it reads, what only it reads, what it refuses."""
_BEAM_VARIANTS = ("hub", "free")  # chosen by [hub] under --model beam


_SPIN = ("spinup", "constant", "precession")
CONDITIONS = {
    "motion.omega": ("motion.kind", _SPIN),
    "motion.spinup_time": ("motion.kind", ("spinup", "precession")),
    "motion.axis": ("motion.kind", ("spinup", "constant", "table", "precession")),
    "motion.precession_*": ("motion.kind", ("precession",)),
    "motion.slew_*": ("motion.kind", ("slew",)),
    "motion.table": ("motion.kind", ("table", "table3")),
    "base.amplitude": ("base.kind", ("harmonic",)),
    "base.frequency": ("base.kind", ("harmonic",)),
    "base.table": ("base.kind", ("table",)),
    "hub.torque_value": ("hub.torque", ("constant",)),
    "hub.torque_table": ("hub.torque", ("table",)),
    "hub.k[pd]": ("hub.torque", ("pd",)),
    "hub.feedforward": ("hub.torque", ("pd",)),
    "initial.amplitude": ("initial.shape", ("cantilever", "half-sine")),
    "beam.elements": ("beam.basis", ("fe",)),
    "beam.axial_degree": ("beam.basis", ("fe",)),
    "beam.modes": ("beam.basis", ("modes",)),
    "solid.elements": ("solid.mesh", ("",)),
    "solid.grading": ("solid.mesh", ("",)),
    "solid.section*": ("solid.mesh", ("",)),
    "time.tolerance": ("time.adaptive", (True,)),
    "integrator.alpha": ("integrator.kind", ("hht",)),
    "integrator.rho_inf": ("integrator.kind", ("generalized-alpha",)),
    "integrator.beta": ("integrator.kind", ("newmark",)),
    "integrator.gamma": ("integrator.kind", ("newmark",)),
}
"""Keys read only when another key selects them: pattern -> (the selecting key, its values that read it).
Set otherwise, they are no error (a scene may keep the keys of several choices) but `unused` lists them."""


def conditions(kind):
    """``{pattern: (selector, values)}``: the keys ``kind`` reads only under a choice."""
    return {**CONDITIONS, **KINDS[kind].conditions}


def _selected(scene, kind, key):
    """Whether the choices that read ``key`` on ``kind`` are made (`conditions`)."""
    return all(scene.value(selector) in values for pattern, (selector, values) in conditions(kind).items()
               if fnmatchcase(key, pattern))


MUST_GIVE = tuple(key for key, param in PLAIN.items() if param.required) + ("material.shear", "material.poisson")
"""Keys a scene must give (one of the last two) whatever the model: `unused` lists those a model does not read."""


def kind_of(scene, model):
    """The ledger's kind of ``flexdyn run --model MODEL`` on ``scene`` (the beam's hub variants by ``[hub]``).

    Raises
    ------
    SceneError
        For an unknown model.
    """
    if model == "beam" and scene.hub.torque != "prescribed":
        return "free" if scene.hub.free else "hub"
    if model in KINDS and model not in _BEAM_VARIANTS:
        return model
    names = [name for name in KINDS if name not in _BEAM_VARIANTS]
    raise SceneError(f"unknown model {model!r}; expected one of {', '.join(names)}", source=scene.source,
                     key="--model")


def _set_to_default(scene, key):
    return scene.value(key) == BY_KEY[key].default


def _owned_elsewhere(kind, key):
    """Whether ``key`` is another path's own (its table, or a key only it reads)."""
    return not kind.reads_key(key) and any(
        any(fnmatchcase(key, pattern) for pattern in other.own) for other in KINDS.values() if other is not kind)


def check(scene, model, skip=()):
    """Exit 2 (`SceneError`) for what the chosen model would drop or cannot represent.

    Parameters
    ----------
    scene : flexdyn.scene.Scene
    model : str
        The ``--model`` name (``beam``, ``solid``, ``reduced``, ``rigid``).
    skip : tuple of str
        Tables the caller takes over (a system's body: :data:`BODY_RUN_TABLES`, and ``motion`` and
        ``base``, which the system's joints replace): neither their keys nor refusals on them are checked.

    Raises
    ------
    SceneError
        Naming the key: a refusal's message, or that the model does not read it and which models do.
    """
    kind = KINDS[kind_of(scene, model)]
    for refusal in kind.refusals:
        if refusal.key.partition(".")[0] not in skip and refusal.when(scene):
            raise SceneError(refusal.message(scene), source=scene.source, key=refusal.key)
    dropped = _dropped(scene, kind, skip)
    if dropped:
        raise SceneError(f"not read by {kind.label}; read by {readers(dropped[0])}", source=scene.source,
                         key=dropped[0])


def _dropped(scene, kind, skip=()):
    """The keys the user set that ``kind`` would drop: not read, not another path's own, not describing its
    geometry, not set to their default, not required of every scene, not in a table of ``skip``."""
    return [key for key in scene.given
            if not (kind.reads_key(key) or _owned_elsewhere(kind, key) or _described(scene, kind, key)
                    or _set_to_default(scene, key) or key in MUST_GIVE or key.partition(".")[0] in skip)]


def _described(scene, kind, key):
    """Whether ``key`` describes ``kind``'s geometry another path's way (`Kind.describes`)."""
    return any(description.covers(scene, key) for description in kind.describes)


def path_scene(scene, model, models):
    """The scene ``model`` runs on as one of the paths ``models`` of a comparison: ``scene`` without the keys
    the user set that ``model`` does not read but another of ``models`` does, so that each path is built
    from the keys it reads (``compare.json`` lists each path's `unused` keys of ``scene``).

    Raises
    ------
    SceneError
        Naming a key that none of ``models`` reads, and the models that do.
    """
    kinds = {name: KINDS[kind_of(scene, name)] for name in models}
    dropped = _dropped(scene, kinds[model])
    nowhere = [key for key in dropped if not any(other.reads_key(key) for other in kinds.values())]
    if nowhere:
        raise SceneError(f"not read by {' or '.join(kind.label for kind in kinds.values())}; read by "
                         f"{readers(nowhere[0])}", source=scene.source, key=nowhere[0])
    return scene.replace(**{key: None for key in dropped}) if dropped else scene


def readers(key):
    """The models that read ``key``, as a message names them (a beam variant only when the plain beam does not)."""
    labels = {}
    for kind in KINDS.values():
        if kind.reads_key(key):
            labels.setdefault(kind.label.split(" with ")[0], kind.label)
    return ", ".join(labels.values()) or "no model"


#: The tables of a body's scene that a system does not read: the system's own run tables replace them.
BODY_RUN_TABLES = ("time", "integrator", "solver", "output", "limits", "initial", "static")


def body_run_keys(scene):
    """``<body>.<key>`` of each key set in a system's body scenes in :data:`BODY_RUN_TABLES` (in body order)."""
    return [f"{spec.name}.{key}" for spec in scene.bodies if spec.scene is not None
            for key in spec.scene.given if key.partition(".")[0] in BODY_RUN_TABLES]


def unused(scene, model):
    """The keys the user set that ``model`` does not read (``summary.json``'s ``unused``), in table order:
    another path's own keys, keys set to their default, and keys whose choice is not made (`CONDITIONS`:
    ``hub.kp`` with ``hub.torque = "table"``); for a system, its bodies' run tables (`body_run_keys`)."""
    if model == "system":  # the system's own tables; each body's scene is checked on its body's kind
        return body_run_keys(scene)
    kind = KINDS[kind_of(scene, model)]
    return [key for key in scene.given if not kind.reads_key(key) or not _selected(scene, kind.name, key)]
