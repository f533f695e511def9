"""Scenes: the declared, validated input of a simulation.

A scene is a TOML file with one table per section (``[material]``,
``[body]``, ``[time]``, ...).  Every accepted key is declared once, in
`flexdyn.scene.schema.PARAMETERS`; the same declarations drive validation
(`flexdyn.scene.validation`, through `load_scene` and `scene_from_dict`),
the resolved dictionary (`Scene.to_dict`) and the reference documentation
(`flexdyn.scene.reference`, printed by ``python -m flexdyn.docs``).

Values can be overridden without editing the file, either as
``"KEY=VALUE"`` strings (the command line's ``--set``; VALUE in TOML syntax,
a bare word counts as a string) or as keyword arguments with ``__`` for the
dot (``time__end=30.0``).  Overrides go through the same validation as the
file.  In the Python API, a value of None means "not given".
"""

from __future__ import annotations

import copy
import os
import sys
from types import SimpleNamespace

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from ..errors import SceneError
from .schema import SECTIONS
from .shipped import scene_path
from .validation import override_pairs, validate

__all__ = ["Scene", "Section", "load_scene", "scene_from_dict"]


def _read_only(self, *args):
    raise AttributeError("a scene is read-only; use Scene.replace()")


class Section(SimpleNamespace):
    """Read-only attribute access to the parameters of one scene section."""

    __setattr__ = __delattr__ = _read_only


class Scene:
    """A validated scene; build it with `load_scene` or `scene_from_dict`.

    Each section is an attribute holding its parameters (``scene.body.length``,
    ``scene.terms.drop``, ...); lists are tuples and optional parameters that
    were not given are None.  A scene is read-only: `replace` returns a
    modified copy.

    Attributes
    ----------
    title : str
        The scene's free text.
    source : str
        Scene file the scene was read from, or ``"<dict>"``.
    base_dir : str
        Absolute folder that relative paths in the scene resolve against.
    given : tuple of str
        The keys (dotted, probes left out) that the file or an override set, in table order;
        the others hold their defaults.
    """

    def __init__(self, values, probes, *, source, base_dir, data, overrides, needs_time=True, given=()):
        sections = {name: {} for name in SECTIONS}
        for key, value in values.items():
            section, _, name = key.rpartition(".")
            if section:
                sections[section][name] = value
            else:
                self.__dict__[name] = value
        self.__dict__.update({name: Section(**params) for name, params in sections.items()})
        self.__dict__.update(source=source, base_dir=base_dir, _values=values, _probes=probes,
                             _data=data, _overrides=overrides, _needs_time=needs_time, given=tuple(given))

    __setattr__ = __delattr__ = _read_only

    def __repr__(self) -> str:
        return f"Scene(source={self.source!r})"

    @property
    def probes(self) -> dict:
        """Probe name -> arc length s (m, a float) or body-frame point (x, y, z), in declaration order."""
        return dict(self._probes)

    @property
    def poisson(self) -> float:
        """Poisson's ratio, given or derived from the shear modulus."""
        m = self.material
        return m.young / (2 * m.shear) - 1 if m.poisson is None else m.poisson

    @property
    def shear_modulus(self) -> float:
        """Shear modulus (Pa), given or derived from Poisson's ratio."""
        m = self.material
        return m.young / (2 * (1 + m.poisson)) if m.shear is None else m.shear

    @property
    def root_x(self) -> float:
        """Body-frame x of the root (m): ``body.root_radius``, negative when the body points inward."""
        b = self.body
        return (1.0 if b.pointing == "outward" else -1.0) * b.root_radius

    @property
    def max_displacement(self):
        """Displacement limit (m): ``limits.max_displacement``, else ``body.length`` (None on a mesh
        scene without it: the model's size then)."""
        limit = self.limits.max_displacement
        return self.body.length if limit is None else limit

    def value(self, key):
        """The value of a dotted key (``scene.value("body.length")`` is ``scene.body.length``)."""
        return self._values[key]

    def to_dict(self) -> dict:
        """Return every parameter, defaults included, as a nested dict.

        Lists become lists, ``motion.table`` is absolute and unset optional
        parameters are None, so the result can be dumped to JSON and read back
        with `scene_from_dict`.
        """
        out = {}
        for key, value in self._values.items():
            *sections, name = key.split(".")
            node = out
            for section in sections:
                node = node.setdefault(section, {})
            node[name] = list(value) if isinstance(value, tuple) else value
        out["probes"] = {name: {"point": list(at)} if isinstance(at, tuple) else {"s": at}
                         for name, at in self._probes.items()}
        return out

    def replace(self, *overrides: str, **keywords) -> Scene:
        """Return a new, validated scene with some values overridden.

        Parameters
        ----------
        *overrides : str
            ``"KEY=VALUE"`` strings, VALUE in TOML syntax.
        **keywords
            Values by key, with ``__`` for the dot (``body__length=5.0``) or
            dotted through a dict (``**{"body.length": 5.0}``); None unsets.

        Returns
        -------
        Scene
            The scene as if it had been loaded with all overrides so far and
            these; defaults that depend on other values (the default ``tip``
            probe, the displacement limit) follow them.

        Raises
        ------
        SceneError
            If the result is not a valid scene.
        """
        pairs = self._overrides + override_pairs(overrides, keywords, self.source)
        return _build(self._data, pairs, self.source, self.base_dir, self._needs_time)


def load_scene(path, overrides=(), *, needs_time=True, **keywords) -> Scene:
    """Read and validate a scene file.

    Parameters
    ----------
    path : str or os.PathLike
        TOML scene file; relative paths inside it resolve against its folder. A bare file name that names
        no file here is looked up among the shipped scenes (:func:`flexdyn.scene.shipped.scene_path`).
    overrides : iterable of str, optional
        ``"KEY=VALUE"`` strings (the command line's ``--set``), VALUE in TOML
        syntax; a bare word such as ``newmark`` counts as a string.
    needs_time : bool, optional
        False for a scene that is not simulated in time (the modes): ``time.end`` and ``time.step``
        may then be left out (None).
    **keywords
        More overrides, with ``__`` for the dot: ``time__end=30.0``.

    Returns
    -------
    Scene

    Raises
    ------
    SceneError
        If the file cannot be read or parsed, or the scene is invalid.
    """
    path = scene_path(path)
    source = str(path)
    try:
        with open(path, "rb") as file:
            data = tomllib.load(file)
    except FileNotFoundError:
        raise SceneError("no such scene file", source=source) from None
    except OSError as error:
        raise SceneError(f"cannot read scene file ({error.strerror})", source=source) from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise SceneError(f"invalid TOML: {error}", source=source) from None
    pairs = override_pairs(overrides, keywords, source)
    base_dir = os.path.dirname(os.path.abspath(path))
    from .system import is_system, load_system  # a scene of several bodies: flexdyn.scene.system

    if is_system(data):
        return load_system(data, source, base_dir, pairs, needs_time, _build, load_scene)
    return _build(data, pairs, source, base_dir, needs_time)


def scene_from_dict(data: dict, source="<dict>", base_dir=".", overrides=(), *, needs_time=True) -> Scene:
    """Validate a scene given as nested dict, shaped like the TOML file.

    Parameters
    ----------
    data : dict
        ``{"material": {"density": ...}, ...}``; None values count as not
        given.
    source : str, optional
        Name used in error messages and kept as `Scene.source`.
    base_dir : str or os.PathLike, optional
        Folder that relative paths resolve against.
    overrides : iterable of str, optional
        ``"KEY=VALUE"`` strings, as for `load_scene`.
    needs_time : bool, optional
        As for `load_scene`: False for a scene that is not simulated in time (a static run, the
        modes), which may leave out ``[time]`` (a run of it in time is then exit 2 naming the key).

    Returns
    -------
    Scene

    Raises
    ------
    SceneError
        If the scene is invalid.
    """
    pairs = override_pairs(overrides, {}, source)
    return _build(copy.deepcopy(data), pairs, source, os.path.abspath(base_dir), needs_time)



def _build(data, overrides, source, base_dir, needs_time=True):
    """Validate scene data plus ``(key, value)`` overrides into a `Scene`."""
    values, probes, given = validate(data, overrides, source, base_dir, needs_time)
    return Scene(values, probes, source=source, base_dir=base_dir, data=data, overrides=overrides,
                 needs_time=needs_time, given=given)
