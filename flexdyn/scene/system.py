"""Scenes of several bodies: ``[[bodies]]`` and ``[[joints]]`` (the contract in DESIGN.md, "systems of bodies").

A system scene is a TOML file with the tables every scene has for the run as a whole (``[time]``,
``[integrator]``, ``[solver]``, ``[motion]`` and ``[base]`` for the ground, ``[loads]`` for gravity,
``[output]``, ``[limits]``, ``[initial]``), a ``[[bodies]]`` entry per body and a ``[[joints]]`` entry
per joint.  The tables that describe one body (``[material]``, ``[body]``, ``[beam]`` ...) belong to a
body: in its scene file, its ``set`` overrides or its inline tables.

This module parses and checks the declaration (names, the tree, the keys and their kinds) and reads
each body's scene; :mod:`flexdyn.models.system.build` makes the model.  Errors are
:class:`flexdyn.errors.SceneError` naming ``bodies[i].key`` or ``joints[i].key``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

from ..errors import SceneError

__all__ = ["SystemScene", "BodySpec", "JointSpec", "SYSTEM_PARAMETERS", "BODY_KEYS", "JOINT_KEYS", "SYSTEM_TABLES", "BODY_MODELS",
           "JOINT_KINDS", "DRIVE_KINDS", "is_system", "load_system"]

#: The keys of ``[[bodies]]`` and ``[[joints]]`` entries: ``(key, type, default, unit, meaning)``, the
#: parameter table's columns (:data:`flexdyn.scene.scene.PARAMETERS` holds the single-body keys).
SYSTEM_PARAMETERS = (
    ("bodies.name", "str", "required", "", "The body's name (no dots, not \"ground\"); its probes are <name>.<probe>."),
    ("bodies.model", "str", "required", "", "rigid, beam (planar systems), reduced, solid or beam3d (the geometrically exact 3D beam)."),
    ("bodies.scene", "str", "required but for a rigid body given by mass", "",
     "A single-body scene file (relative to this file) the body takes its tables from; its [motion], [base] "
     "are not read (a warning), its [hub] or loads.gravity are refused."),
    ("bodies.set", "list of str", "[]", "", "KEY=VALUE overrides of the body's scene (as --set)."),
    ("bodies.<table>", "table", "", "", "Inline tables ([bodies.material] ...) overriding the body's scene."),
    ("bodies.mass", "float", "", "kg", "A rigid body without a scene: its mass."),
    ("bodies.center", "list of 3 floats", "[0, 0, 0]", "m", "A rigid body's centre of mass in its frame."),
    ("bodies.inertia", "list of 3 floats or 3x3", "required with mass", "kg m^2",
     "A rigid body's inertia about its frame origin: principal values or the dyadic."),
    ("bodies.torque", "list of 3 floats", "[0, 0, 0]", "N m",
     "A rigid body without a scene: a constant torque applied to it, in its frame's components (a thruster "
     "pair or reaction wheels that turn with the body)."),
    ("joints.name", "str", "required", "", "The joint's name (joints.csv columns <name>.angle, .rate, .torque; a free joint's <name>.x ... .wz)."),
    ("joints.kind", "str", "required", "", "fixed, revolute or free (six coordinates)."),
    ("joints.parent", "str", "required", "", "\"ground\" (moved by [motion] and [base]) or a body's name."),
    ("joints.child", "str", "required", "", "The body the joint carries; each body has exactly one joint."),
    ("joints.at", "list of 3 floats or { boundary }", "[0, 0, 0]", "m",
     "The joint's place in the parent's frame; on a beam parent a centre-line point or { boundary = \"tip\" "
     "| \"root\" }, moving and turning with the deformed section; on a solid or reduced parent a material "
     "point of its mesh or a named boundary of it (the face's mean displacement and least-squares rotation); "
     "on a beam3d parent a point of its reference line or { boundary = \"tip\" | \"root\" }, turning with "
     "the section."),
    ("joints.orientation", "{ axis, angle } or a list", "none", "deg",
     "The child frame's turn(s) in the parent's frame there, applied in order."),
    ("joints.axis", "list of 3 floats", "[0, 0, 1]", "", "A revolute joint's axis (parent frame)."),
    ("joints.drive", "table", "{ kind = \"none\" }", "",
     "A revolute joint's drive: none; an angle law spinup { omega, spinup_time } or constant { omega } (rad/s, "
     "s); torque { law = pd | constant | table, kp (N m/rad), kd (N m s/rad), feedforward (kg m^2), value "
     "(N m), table (CSV t,torque), reference = { kind = spinup | constant, ... } }; spring { stiffness "
     "(N m/rad), damping (N m s/rad), angle0 (deg) }."),
    ("joints.initial", "table", "zeros", "deg, rad/s, m, m/s",
     "Revolute { angle (deg), rate (rad/s) }; free { position, velocity (parent frame), angular_velocity "
     "(child frame, rad/s) }."),
)
#: Keys of a ``[[bodies]]`` entry besides inline scene tables (``material``, ``body``, ``beam`` ...).
BODY_KEYS = tuple(k.split(".")[1] for k, *_ in SYSTEM_PARAMETERS if k.startswith("bodies.") and "<" not in k)
#: Keys of a ``[[joints]]`` entry.
JOINT_KEYS = tuple(k.split(".")[1] for k, *_ in SYSTEM_PARAMETERS if k.startswith("joints."))
#: The tables of a system scene that belong to the run as a whole.
SYSTEM_TABLES = ("title", "time", "integrator", "solver", "motion", "base", "loads", "output", "limits", "initial",
                 "static")
#: Body models a system takes (``solid`` and ``reduced`` are parsed, not yet built: exit 2 at the model).
BODY_MODELS = ("rigid", "beam", "solid", "reduced", "beam3d")
JOINT_KINDS = ("fixed", "revolute", "free")
#: Revolute drives: none, an angle law (``[motion]`` kinds), a torque law, a spring and damper.
DRIVE_KINDS = ("none", "spinup", "constant", "torque", "spring")
_DRIVE_KEYS = {"none": (), "spinup": ("omega", "spinup_time"), "constant": ("omega",),
               "torque": ("law", "kp", "kd", "feedforward", "value", "table", "reference"),
               "spring": ("stiffness", "damping", "angle0")}
_INITIAL_KEYS = {"fixed": (), "revolute": ("angle", "rate"), "free": ("position", "velocity", "angular_velocity")}
# what the common scene needs to validate and that belongs to bodies in a system: never read
_PLACEHOLDER = {"material": {"density": 1.0, "young": 1.0, "poisson": 0.3},
                "body": {"length": 1.0, "area": 1.0, "inertia": 1.0}}


@dataclass
class BodySpec:
    """One ``[[bodies]]`` entry: its name, model, its scene (a :class:`flexdyn.scene.scene.Scene`, or None
    for a rigid body given by ``mass``, ``center`` and ``inertia``) and those."""

    index: int
    name: str
    model: str
    scene: object = None
    mass: float = None
    center: tuple = (0.0, 0.0, 0.0)
    inertia: tuple = None  # 3 principal values or a 3x3 dyadic, kg m^2
    torque: tuple = (0.0, 0.0, 0.0)  # N m, body components

    @property
    def key(self):
        return f"bodies[{self.index}]"


@dataclass
class JointSpec:
    """One ``[[joints]]`` entry, checked: angles in radians (the scene gives degrees)."""

    index: int
    name: str
    kind: str
    parent: str
    child: str
    at: object = (0.0, 0.0, 0.0)  # a point or {"boundary": name}
    turns: list = field(default_factory=list)  # [(axis, angle rad)], applied in order
    axis: tuple = (0.0, 0.0, 1.0)
    drive: dict = field(default_factory=lambda: {"kind": "none"})
    initial: dict = field(default_factory=dict)

    @property
    def key(self):
        return f"joints[{self.index}]"


class SystemScene:
    """A validated system scene: :attr:`common` (the run's tables, a :class:`flexdyn.scene.scene.Scene`),
    :attr:`bodies` in tree order (a parent before its children) and each body's joint in :attr:`joints`
    (same order).  Attributes not found here are the common scene's (``time``, ``integrator`` ...)."""

    def __init__(self, common, bodies, joints, source, data):
        self.__dict__.update(common=common, bodies=bodies, joints=joints, source=source, _data=data)

    def __getattr__(self, name):
        if "common" not in self.__dict__:  # unpickling (a worker process's job) asks before the state is set
            raise AttributeError(name)
        return getattr(self.__dict__["common"], name)

    def __repr__(self):
        return f"SystemScene(source={self.source!r}, bodies={[b.name for b in self.bodies]})"

    def to_dict(self):
        """The run's tables (resolved) with the bodies and joints as given."""
        out = {k: v for k, v in self.common.to_dict().items() if k in SYSTEM_TABLES}
        out["bodies"] = [{**b, "scene": (b.get("scene") and os.path.abspath(os.path.join(self.base_dir, b["scene"])))}
                         for b in self._data.get("bodies", [])]
        out["joints"] = self._data.get("joints", [])
        return out

    @property
    def max_displacement(self):
        return self.common.limits.max_displacement

    @property
    def probes(self):
        return {}

    def replace(self, *overrides, **keywords):
        """A new system scene with the run's tables overridden (``time.end=30`` ...)."""
        common = self.common.replace(*overrides, **keywords)
        return SystemScene(common, self.bodies, self.joints, self.source, self._data)


def is_system(data):
    """Whether TOML data declares a system (``[[bodies]]`` or ``[[joints]]``)."""
    return isinstance(data, dict) and ("bodies" in data or "joints" in data)


def load_system(data, source, base_dir, overrides, needs_time, build_scene, load_scene):
    """The :class:`SystemScene` of TOML ``data``; ``build_scene(data, overrides, source, base_dir,
    needs_time)`` validates the common tables and ``load_scene(path, overrides, needs_time=False)``
    reads a body's scene file (:mod:`flexdyn.scene.scene`'s, passed in to keep the import one way)."""
    data = dict(data)
    for name in data:
        if name not in SYSTEM_TABLES + ("bodies", "joints"):
            raise SceneError(f"in a system scene [{name}] belongs to a body (its scene file, its set overrides or "
                             f"an inline table of its [[bodies]] entry); the system's own tables are "
                             f"{', '.join(SYSTEM_TABLES)}", source=source, key=name)
    common_data = {k: v for k, v in data.items() if k not in ("bodies", "joints")}
    common = build_scene({**common_data, **_PLACEHOLDER}, overrides, source, base_dir, needs_time)
    for key in overrides:
        if key[0].split(".")[0] in _PLACEHOLDER:
            raise SceneError("a system's bodies take their own overrides (their set list)", source=source,
                             key=key[0])
    bodies = _bodies(data.get("bodies"), source, base_dir, load_scene)
    joints = _joints(data.get("joints"), source)
    bodies, joints = _tree(bodies, joints, source)
    return SystemScene(common, bodies, joints, source, data)


def _entries(items, what, source):
    if not isinstance(items, list) or not items or not all(isinstance(x, dict) for x in items):
        raise SceneError(f"expected one or more [[{what}]] tables", source=source, key=what)
    return items


def _name(entry, key, source, names):
    name = entry.get("name")
    if not isinstance(name, str) or not name or name == "ground" or "." in name:
        raise SceneError(f"expected a name (a string without dots, not 'ground'), got {name!r}", source=source,
                         key=f"{key}.name")
    if name in names:
        raise SceneError(f"the name {name!r} is taken by another entry", source=source, key=f"{key}.name")
    names.add(name)
    return name


def _vector(value, key, source, length=3):
    if (not isinstance(value, (list, tuple)) or len(value) != length
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in value)):
        raise SceneError(f"expected a list of {length} numbers, got {value!r}", source=source, key=key)
    return tuple(float(x) for x in value)


def _bodies(items, source, base_dir, load_scene):
    out, names = [], set()
    for i, entry in enumerate(_entries(items, "bodies", source)):
        key = f"bodies[{i}]"
        name = _name(entry, key, source, names)
        model = entry.get("model")
        if model not in BODY_MODELS:
            raise SceneError(f"expected a model, one of {', '.join(BODY_MODELS)}; got {model!r}", source=source,
                             key=f"{key}.model")
        spec = BodySpec(i, name, model)
        inline = {k: v for k, v in entry.items() if k not in BODY_KEYS}
        for k, v in inline.items():
            if not isinstance(v, dict):
                raise SceneError(f"unknown body key; a body has {', '.join(BODY_KEYS)} and inline scene tables",
                                 source=source, key=f"{key}.{k}")
        sets = entry.get("set", [])
        if not isinstance(sets, list) or not all(isinstance(s, str) for s in sets):
            raise SceneError("expected a list of \"KEY=VALUE\" strings", source=source, key=f"{key}.set")
        if "scene" in entry:
            path = entry["scene"]
            if not isinstance(path, str):
                raise SceneError(f"expected a scene file name, got {path!r}", source=source, key=f"{key}.scene")
            full = os.path.join(base_dir, path)
            if not os.path.isfile(full):
                raise SceneError(f"no such body scene file: {full}", source=source, key=f"{key}.scene")
            flat = dict(_flatten_tables(inline))
            try:
                scene = load_scene(full, sets, needs_time=False)
                spec.scene = scene.replace(**flat) if flat else scene
            except SceneError as exc:
                raise SceneError(f"body {name!r}: {exc}", source=source, key=f"{key}.scene") from None
        elif model != "rigid":
            raise SceneError(f"a {model} body needs a scene file (its material, body and discretization)",
                             source=source, key=f"{key}.scene")
        elif inline or sets:
            raise SceneError("a rigid body without a scene file takes mass, center, inertia and torque only",
                             source=source, key=f"{key}.set" if sets else f"{key}.{next(iter(inline))}")
        if model == "rigid" and ("mass" in entry or spec.scene is None):
            _rigid_properties(spec, entry, key, source)
        elif any(k in entry for k in ("mass", "center", "inertia", "torque")):
            key_given = next(k for k in ("mass", "center", "inertia", "torque") if k in entry)
            raise SceneError(f"mass, center, inertia and torque are a rigid body's given by its mass (this body's "
                             f"model is {model!r})", source=source, key=f"{key}.{key_given}")
        out.append(spec)
    return out


def _rigid_properties(spec, entry, key, source):
    mass = entry.get("mass")
    if not isinstance(mass, (int, float)) or isinstance(mass, bool) or not mass > 0:
        raise SceneError(f"expected the body's mass (kg, > 0), got {mass!r}", source=source, key=f"{key}.mass")
    spec.mass = float(mass)
    spec.center = _vector(entry.get("center", [0.0, 0.0, 0.0]), f"{key}.center", source)
    inertia = entry.get("inertia")
    if isinstance(inertia, list) and len(inertia) == 3 and all(isinstance(r, list) for r in inertia):
        spec.inertia = tuple(_vector(r, f"{key}.inertia", source) for r in inertia)
    else:
        spec.inertia = _vector(inertia, f"{key}.inertia", source)
    spec.torque = _vector(entry.get("torque", [0.0, 0.0, 0.0]), f"{key}.torque", source)


def _flatten_tables(tables, prefix=""):
    for k, v in tables.items():
        if isinstance(v, dict):
            yield from _flatten_tables(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


def _turns(value, key, source):
    """``orientation``: ``{axis, angle}`` (degrees) or a list of them -> ``[(axis, radians)]``."""
    items = value if isinstance(value, list) else [value]
    out = []
    for turn in items:
        if not isinstance(turn, dict) or set(turn) - {"axis", "angle"} or "angle" not in turn:
            raise SceneError(f"expected {{ axis = [x, y, z], angle = degrees }} or a list of them, got {turn!r}",
                             source=source, key=key)
        axis = _vector(turn.get("axis", [0.0, 0.0, 1.0]), key, source)
        if not any(axis):
            raise SceneError("an axis must have a non-zero length", source=source, key=key)
        angle = turn["angle"]
        if not isinstance(angle, (int, float)) or isinstance(angle, bool):
            raise SceneError(f"expected an angle in degrees, got {angle!r}", source=source, key=key)
        out.append((axis, math.radians(angle)))
    return out


def _joints(items, source):
    out, names = [], set()
    for i, entry in enumerate(_entries(items, "joints", source)):
        key = f"joints[{i}]"
        for k in entry:
            if k not in JOINT_KEYS:
                raise SceneError(f"unknown joint key; a joint has {', '.join(JOINT_KEYS)}", source=source,
                                 key=f"{key}.{k}")
        name = _name(entry, key, source, names)
        kind = entry.get("kind")
        if kind not in JOINT_KINDS:
            raise SceneError(f"expected a joint kind, one of {', '.join(JOINT_KINDS)}; got {kind!r}", source=source,
                             key=f"{key}.kind")
        for k, what in (("parent", "a body's name or \"ground\""), ("child", "a body's name")):
            if not isinstance(entry.get(k), str):
                raise SceneError(f"expected {what}", source=source, key=f"{key}.{k}")
        spec = JointSpec(i, name, kind, entry["parent"], entry["child"])
        at = entry.get("at", [0.0, 0.0, 0.0])
        if isinstance(at, dict):
            if set(at) != {"boundary"} or not isinstance(at["boundary"], str):
                raise SceneError(f"expected [x, y, z] or {{ boundary = \"name\" }}, got {at!r}", source=source,
                                 key=f"{key}.at")
            spec.at = dict(at)
        else:
            spec.at = _vector(at, f"{key}.at", source)
        if "orientation" in entry:
            spec.turns = _turns(entry["orientation"], f"{key}.orientation", source)
        if "axis" in entry:
            if kind != "revolute":
                raise SceneError(f"a {kind} joint has no axis (a revolute joint's)", source=source, key=f"{key}.axis")
            spec.axis = _vector(entry["axis"], f"{key}.axis", source)
            if not any(spec.axis):
                raise SceneError("an axis must have a non-zero length", source=source, key=f"{key}.axis")
        if "drive" in entry:
            spec.drive = _drive(entry["drive"], kind, f"{key}.drive", source)
        initial = entry.get("initial", {})
        if not isinstance(initial, dict):
            raise SceneError("expected a table", source=source, key=f"{key}.initial")
        for k, v in initial.items():
            if k not in _INITIAL_KEYS[kind]:
                raise SceneError(f"a {kind} joint's initial state has {', '.join(_INITIAL_KEYS[kind]) or 'nothing'}",
                                 source=source, key=f"{key}.initial.{k}")
            if kind == "free":
                spec.initial[k] = _vector(v, f"{key}.initial.{k}", source)
            elif not isinstance(v, (int, float)) or isinstance(v, bool):
                raise SceneError(f"expected a number, got {v!r}", source=source, key=f"{key}.initial.{k}")
            else:
                spec.initial[k] = math.radians(v) if k == "angle" else float(v)
        if spec.drive["kind"] in ("spinup", "constant") and initial:
            raise SceneError("a prescribed angle law sets the joint's angle and rate", source=source,
                             key=f"{key}.initial")
        out.append(spec)
    return out


def _drive(drive, kind, key, source):
    if kind != "revolute":
        raise SceneError(f"a {kind} joint takes no drive (a revolute joint's: {', '.join(DRIVE_KINDS)})",
                         source=source, key=key)
    if not isinstance(drive, dict) or drive.get("kind") not in DRIVE_KINDS:
        raise SceneError(f"expected {{ kind = ... }}, one of {', '.join(DRIVE_KINDS)}; got {drive!r}", source=source,
                         key=f"{key}.kind")
    allowed = _DRIVE_KEYS[drive["kind"]]
    for k in drive:
        if k != "kind" and k not in allowed:
            raise SceneError(f"a {drive['kind']!r} drive has {', '.join(allowed) or 'no other keys'}", source=source,
                             key=f"{key}.{k}")
    out = dict(drive)
    if drive["kind"] in ("spinup", "constant"):
        for k in allowed:
            if not isinstance(drive.get(k), (int, float)) or isinstance(drive.get(k), bool):
                raise SceneError(f"expected a number ({'rad/s' if k == 'omega' else 's'})", source=source,
                                 key=f"{key}.{k}")
        if drive["kind"] == "spinup" and not drive["spinup_time"] > 0:
            raise SceneError("must be > 0", source=source, key=f"{key}.spinup_time")
    if drive["kind"] == "spring":
        for k in allowed:
            value = drive.get(k, 0.0)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise SceneError("expected a number", source=source, key=f"{key}.{k}")
            out[k] = math.radians(value) if k == "angle0" else float(value)
    if drive["kind"] == "torque":
        law = drive.get("law", "pd")
        if law not in ("pd", "constant", "table"):
            raise SceneError(f"expected law = \"pd\", \"constant\" or \"table\", got {law!r}", source=source,
                             key=f"{key}.law")
        out["law"] = law
        if law == "pd":
            reference = drive.get("reference")
            if not isinstance(reference, dict) or reference.get("kind") not in ("spinup", "constant"):
                raise SceneError("a PD law tracks a reference { kind = \"spinup\", omega, spinup_time } or "
                                 "{ kind = \"constant\", omega }", source=source, key=f"{key}.reference")
            out["reference"] = _drive(reference, "revolute", f"{key}.reference", source)
        if law == "table" and not isinstance(drive.get("table"), str):
            raise SceneError("expected a CSV file with columns t,torque", source=source, key=f"{key}.table")
    return out


def _tree(bodies, joints, source):
    """Bodies and their joints in tree order; exit 2 for unknown names, two parents, loops and orphans."""
    by_name = {b.name: b for b in bodies}
    parent_of = {}
    for j in joints:
        if j.parent != "ground" and j.parent not in by_name:
            raise SceneError(f"no body {j.parent!r} (the bodies: {', '.join(by_name)}; or \"ground\")",
                             source=source, key=f"{j.key}.parent")
        if j.child not in by_name:
            raise SceneError(f"no body {j.child!r} (the bodies: {', '.join(by_name)})", source=source,
                             key=f"{j.key}.child")
        if j.child in parent_of:
            raise SceneError(f"body {j.child!r} has two parents: joint {parent_of[j.child].name!r} already attaches "
                             "it (a system is a tree)", source=source, key=f"{j.key}.child")
        parent_of[j.child] = j
    for j in joints:  # a loop: walking up from the joint's parent comes back to its child
        seen, name = {j.child}, j.parent
        while name != "ground":
            if name in seen:
                raise SceneError(f"joint {j.name!r} closes a loop (a system is a tree: no body is its own "
                                 "ancestor)", source=source, key=f"{j.key}.parent")
            seen.add(name)
            if name not in parent_of:
                break
            name = parent_of[name].parent
    for b in bodies:
        if b.name not in parent_of:
            raise SceneError(f"body {b.name!r} has no joint: attach it with a [[joints]] entry (a \"free\" joint "
                             "to \"ground\" for a floating body)", source=source, key=f"{b.key}.name")
    order, placed = [], {"ground"}
    while len(order) < len(bodies):
        for b in bodies:
            if b.name not in placed and parent_of[b.name].parent in placed:
                order.append(b)
                placed.add(b.name)
    return order, [parent_of[b.name] for b in order]
