"""Validation of scene data: conversion of each value, the checks across keys, the overrides.

`validate` turns the nested data of a TOML file (or dict) plus ``KEY=VALUE``
overrides into the plain values of every declared parameter
(`flexdyn.scene.schema.PARAMETERS`) and the probes; `flexdyn.scene.Scene`
wraps them.
"""

from __future__ import annotations

import difflib
import math
import numbers
import re
import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from ..errors import SceneError
from .paths import resolve_paths
from .schema import BY_KEY, MAX_STEPS, MESH_GEOMETRY, PLAIN, PROBE_POINT, PROBE_S, SECTIONS, TIME_SPAN

__all__ = ["override_pairs", "validate"]

_CANDIDATES = [*PLAIN, *SECTIONS, "probes"]
_PROBE_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_BARE_WORD = re.compile(r"[A-Za-z_][\w.-]*")
_FROM_OVERRIDE = " (value from override)"


def _is_number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


_TYPES = {  # type -> (what is expected, test, conversion)
    "float": ("a number (float)", _is_number, float),
    "int": ("an integer (int)",
            lambda v: isinstance(v, numbers.Integral) and not isinstance(v, bool), int),
    "str": ("a string (str)", lambda v: isinstance(v, str), str),
    "bool": ("a boolean (true or false)", lambda v: isinstance(v, bool), bool),
    "list of str": ("a list of strings",
                    lambda v: isinstance(v, (list, tuple)) and all(isinstance(x, str) for x in v), tuple),
    "list of float": ("a list of numbers",
                      lambda v: isinstance(v, (list, tuple)) and all(map(_is_number, v)),
                      lambda v: tuple(map(float, v))),
    "table of vectors": ("a table of NAME = [x, y, z]",
                         lambda v: isinstance(v, dict) and all(
                             isinstance(x, (list, tuple)) and len(x) == 3 and all(map(_is_number, x))
                             for x in v.values()),
                         lambda v: {name: tuple(map(float, x)) for name, x in v.items()}),
    "key points": ("a list of [x, y, z, twist_deg] rows or a CSV file name",
                   lambda v: isinstance(v, str) or (isinstance(v, (list, tuple)) and all(
                       isinstance(x, (list, tuple)) and len(x) == 4 and all(map(_is_number, x)) for x in v)),
                   lambda v: v if isinstance(v, str) else tuple(tuple(map(float, x)) for x in v)),
    # the 3D beam's sections (b3sections): a property along the span, a constant or a table of [s, value...] rows
    "number or span table": ("a number or a table [[s, value], ...] (s in m from the root)",
                             lambda v: _is_number(v) or _span_rows(v, 2), lambda v: _span_cast(v)),
    "pair or span table": ("a pair [e2, e3] or a table [[s, e2, e3], ...] (s in m from the root)",
                           lambda v: (isinstance(v, (list, tuple)) and len(v) == 2 and all(map(_is_number, v)))
                           or _span_rows(v, 3), lambda v: _span_cast(v)),
    "list of int": ("a list of integers",
                    lambda v: isinstance(v, (list, tuple)) and all(
                        isinstance(x, numbers.Integral) and not isinstance(x, bool) for x in v),
                    lambda v: tuple(map(int, v))),
}




def _span_rows(value, width):
    """Whether ``value`` is a list of at least two rows of ``width`` numbers (a span table)."""
    return isinstance(value, (list, tuple)) and len(value) >= 2 and all(
        isinstance(row, (list, tuple)) and len(row) == width and all(map(_is_number, row)) for row in value)


def _span_cast(value):
    """A number as float, a pair or the rows of a span table as tuples of floats."""
    if _is_number(value):
        return float(value)
    return tuple(tuple(map(float, row)) if isinstance(row, (list, tuple)) else float(row) for row in value)


def _show(value):
    return f"{type(value).__name__} {value!r}"


def _did_you_mean(word, candidates):
    close = difflib.get_close_matches(word, candidates, n=3, cutoff=0.8)
    return f"; did you mean {' or '.join(map(repr, close))}?" if close else ""


def _table(item, key, source):
    """Return ``item`` if it is a table (dict), else raise `SceneError`."""
    if not isinstance(item, dict):
        raise SceneError(f"expected a table, got {_show(item)}", source=source, key=key)
    return item


def _known(key, source):
    """Return ``key`` if it is a declared parameter, else raise `SceneError`."""
    if key not in PLAIN:
        candidates = [name for name in _CANDIDATES if ("." in name) == ("." in key)]
        raise SceneError("unknown parameter" + _did_you_mean(key, candidates), source=source, key=key)
    return key


def _flatten(data, source):
    """Split nested scene data into plain values and probe tables.

    Returns
    -------
    values : dict
        Dotted key -> value as given.
    probes : dict or None
        Probe name -> ``{"s": value}``; None without a probes table.
    """
    values, probes = {}, None
    for name, item in _table(data, None, source).items():
        if name == "probes":
            probes = _probe_tables(item, source)
        elif name in SECTIONS:
            for field, value in _table(item, name, source).items():
                values[_known(f"{name}.{field}", source)] = value
        else:
            values[_known(name, source)] = item
    return values, probes


def _probe_tables(item, source):
    """Check probe names and keys; return ``{name: {"s": value}}`` copies."""
    probes = {}
    for name, fields in _table(item, "probes", source).items():
        key = f"probes.{name}"
        if not _PROBE_NAME.fullmatch(name):
            raise SceneError(f"invalid probe name {name!r}; names must match {_PROBE_NAME.pattern}",
                             source=source, key=key)
        for field in _table(fields, key, source):
            if field not in ("s", "point"):
                raise SceneError("unknown probe parameter; a probe has 's' or 'point'",
                                 source=source, key=f"{key}.{field}")
        probes[name] = dict(fields)
    return probes


def _parse_override(text, source):
    """Split ``"KEY=VALUE"`` into the key and the TOML (or bare-word) value."""
    key, equals, raw = text.partition("=")
    key, raw = key.strip(), raw.strip()
    if not equals or not key:
        raise SceneError(f"override {text!r} is not of the form KEY=VALUE", source=source)
    try:
        parsed = tomllib.loads("v = " + raw)
    except tomllib.TOMLDecodeError:
        parsed = {}
    if parsed.keys() == {"v"}:
        return key, parsed["v"]
    if _BARE_WORD.fullmatch(raw):
        return key, raw
    raise SceneError(f"cannot read override value {raw!r}: not TOML and not a bare word "
                     "(quote strings, e.g. KEY='\"a/b.csv\"')", source=source, key=key)


def override_pairs(overrides, keywords, source):
    """Return ``((dotted key, value), ...)`` from override strings and keywords."""
    if isinstance(overrides, str):
        overrides = (overrides,)
    pairs = [_parse_override(text, source) for text in overrides]
    return tuple(pairs + [(name.replace("__", "."), value) for name, value in keywords.items()])


def _nest(key, value):
    """``"a.b", v`` -> ``{"a": {"b": v}}``."""
    for part in reversed(key.split(".")):
        value = {part: value}
    return value


def _convert(param, value):
    """Return ``value`` converted to ``param.type`` and checked.

    Raises
    ------
    ValueError
        Saying what was expected.
    """
    expected, accepts, cast = _TYPES[param.type]
    sizes = (param.size,) if isinstance(param.size, int) else param.size
    if sizes:
        expected += f" with {' or '.join(map(str, sizes))} entries"
    if not accepts(value) or (sizes and len(value) not in sizes):
        raise ValueError(f"expected {expected}, got {_show(value)}")
    value = cast(value)
    entries = value if isinstance(value, tuple) else (value,)
    if entries and isinstance(entries[0], tuple):  # a span table: its values are checked, not the s column
        entries = tuple(x for row in value for x in row[1:])
    if isinstance(value, dict):
        entries = tuple(x for vector in value.values() for x in vector)
    if any(isinstance(x, float) and not math.isfinite(x) for x in entries):
        raise ValueError(f"must be finite, got {value!r}")
    if param.choices is not None:
        for entry in entries:
            if entry not in param.choices:
                raise ValueError(f"{entry!r} is not one of: {', '.join(param.choices)}")
    if param.check is not None and not all(map(param.check, entries)):
        every = "every entry " if isinstance(value, tuple) else ""
        raise ValueError(f"{every}must be {param.check}, got {value!r}")
    return value


def validate(data, overrides, source, base_dir, needs_time=True):
    """Validate scene data plus ``(key, value)`` overrides.

    Returns
    -------
    values : dict
        Dotted key -> converted value, every plain parameter (defaults included).
    probes : dict
        Probe name -> arc length s (float) or point (tuple of 3).
    given : tuple of str
        The plain keys the file or an override set (not None), in table order: what
        `flexdyn.scene.ledger` checks against the model that reads the scene.

    Raises
    ------
    SceneError
        Naming the file and the key, if the scene is invalid.
    """
    given, probes = _flatten(data, source)
    probe_overrides, overridden = {}, set()
    for key, value in overrides:
        try:
            new_values, new_probes = _flatten(_nest(key, value), source)
        except SceneError as error:
            raise SceneError(error.message + _FROM_OVERRIDE, source=source, key=error.key) from None
        given.update(new_values)
        overridden.update(new_values)
        for name, fields in (new_probes or {}).items():
            probe_overrides.setdefault(name, {}).update(fields)
            overridden.update(f"probes.{name}.{field}" for field in fields)

    for key, other in (("material.poisson", "material.shear"), ("material.shear", "material.poisson")):
        if key in overridden and other not in overridden:  # an override of one restates the material
            given.pop(other, None)

    def fail(message, key):
        return SceneError(message + (_FROM_OVERRIDE if key in overridden else ""), source=source, key=key)

    # a meshed body, or a beam3d body with its own [section], takes no area and inertia (the beam paths check them)
    mesh_scene = bool(given.get("solid.mesh")) or any(key.startswith("section.") for key in given)

    def resolve(param, key, value):
        if value is None:
            if param.required and not (mesh_scene and key in MESH_GEOMETRY) and (needs_time or key not in TIME_SPAN):
                unit = f" [{param.unit}]" if param.unit else ""
                raise fail(f"missing required parameter ({param.meaning.rstrip('.')}{unit})", key)
            return None if param.required else param.default  # a mesh scene's beam geometry
        try:
            return _convert(param, value)
        except ValueError as error:
            raise fail(str(error), key) from None

    values = {key: resolve(param, key, given.get(key)) for key, param in PLAIN.items()}

    shear, poisson = values["material.shear"], values["material.poisson"]
    if (shear is None) == (poisson is None):
        raise fail("give exactly one of material.shear and material.poisson"
                   + (" (both are given)" if shear is not None else ""), "material")
    if shear is not None:
        nu, bounds = values["material.young"] / (2 * shear) - 1, BY_KEY["material.poisson"].check
        if not bounds(nu):
            raise fail(f"implies Poisson's ratio E/(2G) - 1 = {nu:g}, which must be {bounds}",
                       "material.shear")
    if values["supports.root"] == values["supports.tip"] == "free" and not values["solid.fix"]:
        raise fail("supports.root and supports.tip cannot both be 'free' (unless solid.fix holds the body)",
                   "supports")
    resolve_paths(values, base_dir, fail)
    length, radius = values["body.length"], values["body.root_radius"]
    if length is not None and radius > 1e6 * length:
        raise fail(f"{radius:g} m is more than 1e6 body.length ({length:g} m): the span would be lost to "
                   "round-off at the root's distance", "body.root_radius")
    end, step = values["time.end"], values["time.step"]
    if end is not None and step is not None and (end + step == end or (
            not values["time.adaptive"] and end / step > MAX_STEPS)):
        raise fail(f"{end / step:.3g} steps of {step:g} s in time.end = {end:g} s: a run takes at most "
                   f"{MAX_STEPS:.0e} steps, and each must advance the time", "time.step")
    if values["hub.free"] and values["hub.torque"] == "prescribed":
        raise fail("a free-floating body (hub.free = true) needs a torque-driven hub: set hub.torque "
                   "(\"constant\" with hub.torque_value = 0 for a torque-free body)", "hub.free")
    kind = values["motion.kind"]
    if kind == "precession" and values["motion.precession_axis"] is None:
        raise fail("required when motion.kind = 'precession': the inertial axis [X, Y, Z] the spin axis "
                   "turns about", "motion.precession_axis")
    if kind == "precession" and given.get("motion.spinup_time") is None:
        values["motion.spinup_time"] = None  # a constant spin: the spin-up only when asked for
    for key in ("motion.axis", "motion.precession_axis", "motion.slew_axis"):
        if values[key] is not None and not any(values[key]):
            raise fail(f"an axis must have a non-zero length, got {list(values[key])}", key)

    length = values["body.length"]
    if probes is None and length is None and not probe_overrides:
        raise fail("a scene on a mesh without body.length needs a [probes] table (point = [x, y, z])", "probes")
    tables = {"tip": {"s": length}} if probes is None else probes
    for name, fields in probe_overrides.items():
        tables.setdefault(name, {}).update(fields)
    probe_at = {}  # name -> s (float) or point (tuple of 3)
    for name, fields in tables.items():
        if ("s" in fields) == ("point" in fields):
            raise fail("give exactly one of s (arc length) and point (x, y, z)", f"probes.{name}")
        if "point" in fields:
            probe_at[name] = tuple(resolve(PROBE_POINT, f"probes.{name}.point", fields["point"]))
            continue
        key = f"probes.{name}.s"
        probe_at[name] = s = resolve(PROBE_S, key, fields["s"])
        if length is not None and s > length:
            raise fail(f"probe {name!r} at s = {s} m lies outside the body (0 to {length} m)", key)
    if values["study.probe"] and values["study.probe"] not in probe_at:
        raise fail(f"no probe {values['study.probe']!r}; the scene's probes: {', '.join(probe_at)}",
                   "study.probe")
    return values, probe_at, tuple(key for key in PLAIN if given.get(key) is not None)
