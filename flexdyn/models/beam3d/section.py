"""Sections of the 3D beam: a 6x6 stiffness and the mass per length with its moments, along the span.

Strains and section forces are in the section frame ``[e1 e2 e3]``
(:mod:`flexdyn.models.beam3d.geometry`): ``(gamma_1, gamma_2, gamma_3, kappa_1, kappa_2, kappa_3)``,
extension, the shears along ``e2`` (lag) and ``e3`` (flap), torsion, and the curvatures about ``e2``
(flap bending, displacement ``w``) and ``e3`` (lag bending, displacement ``v``); the section forces
are ``C`` times them (Simo & Vu-Quoc 1986; BeamDyn's 6x6 ``K`` in another order, :func:`from_beamdyn`).

A section is tabulated at stations ``s`` (m of arc length from the root) and interpolated linearly
between them (as BeamDyn interpolates its stations); one station is a uniform section.  Where it
comes from:

* the scene's ``[section]``: each property a number or a table ``[[s, value], ...]`` over the span,
  and the offsets of the tension and shear centres from the reference line, which couple the
  stiffness (:func:`offset_stiffness`);
* ``section.file``: a BeamDyn blade file (6x6 stiffness and mass at each station) or an ElastoDyn
  one (flap and edge stiffness, mass and twist; EA and GJ from ``[section]`` or rigid);
* ``section.shape`` (a rectangle, a tube, an I by their dimensions) or ``section.from = "solid"`` (the solid
  path's generated section): sectionproperties' area, moments, warping torsion constant, shear areas and shear
  centre (:mod:`flexdyn.models.beam3d.shapes`);
* without any, the isotropic rectangle of ``body.area``, ``body.inertia`` and ``[material]``.
"""

import math
import os

import numpy as np

from ...errors import SceneError
from .blade_files import BeamDynBlade, read_blade_file
from ..section_shape import body_section_unread

__all__ = ["BeamSection", "rectangle_torsion", "offset_stiffness", "SECTION_KEYS", "OFFSET_KEYS", "RIGID_AXIAL",
           "RIGID_TORSION", "ROTARY_FLOOR"]

#: The properties of a scene's ``[section]``: each a number or a table ``[[s, value], ...]`` over the span.
SECTION_KEYS = ("ea", "ga_lag", "ga_flap", "gj", "ei_lag", "ei_flap", "mass", "inertia_lag", "inertia_flap",
                "inertia_polar")
#: The offsets ``[e2, e3]`` (m) from the reference line (or tables ``[[s, e2, e3], ...]``).
OFFSET_KEYS = ("tension_centre", "shear_centre", "mass_centre")
#: ``EA = GA = RIGID_AXIAL max(EI_flap, EI_lag)`` (1/m^2) for an ElastoDyn blade that states no EA:
#: pybmodes' stand-in for the axial stiffness ElastoDyn does not have (its ``_EA_OVER_EI_PER_LEN_SQ``).
RIGID_AXIAL = 1e3
#: ``GJ = RIGID_TORSION max(EI_flap, EI_lag)`` for an ElastoDyn blade that states no GJ (pybmodes' ``_GJ_OVER_EI``).
RIGID_TORSION = 100.0
#: An ElastoDyn blade's mass moments, ``inertia_flap = inertia_lag = ROTARY_FLOOR m`` (m^2): ElastoDyn has none,
#: and a zero one leaves the mass matrix singular; pybmodes' floor ``1e-6 (4 m)^2 m`` (``_rotary_inertia_floor``).
ROTARY_FLOOR = 1e-2

# BeamDyn's section frame (x flapwise, y edgewise, z along the span) to this one (e1 along the span, e2 lag,
# e3 flap): e1 = z, e2 = -y, e3 = x (right-handed), the same turn for the strains and the curvatures.
_TURN = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
_BEAMDYN = np.kron(np.eye(2), _TURN)


def rectangle_torsion(depth, width):
    """Saint-Venant torsion constant (m^4) of a ``depth x width`` rectangle: ``a b^3 (16/3 - 3.36 (b/a)
    (1 - b^4 / (12 a^4)))`` with ``a >= b`` the half sides (Roark, Table 10.7; error < 0.1 %)."""
    a, b = max(depth, width) / 2.0, min(depth, width) / 2.0
    return a * b ** 3 * (16.0 / 3.0 - 3.36 * (b / a) * (1.0 - b ** 4 / (12.0 * a ** 4)))


def offset_stiffness(diagonal, tension_centre=(0.0, 0.0), shear_centre=(0.0, 0.0)):
    """The 6x6 stiffness about the reference line of a section whose axial stiffness acts at the tension
    centre ``(t2, t3)`` and whose shear acts at the shear centre ``(a2, a3)`` (m, in ``e2, e3``):
    ``C = T^T D T`` with ``D = diag(EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag)`` (the bending stiffness about
    the tension centre, the torsion about the shear centre) and ``T`` the strains there,

        gamma_1(t) = gamma_1 + t3 kappa_2 - t2 kappa_3,   gamma_2(a) = gamma_2 - a3 kappa_1,
        gamma_3(a) = gamma_3 + a2 kappa_1

    (the fibre at ``x2 e2 + x3 e3`` stretches by ``kappa x (x2 e2 + x3 e3)``; Hodges 2006, Sec. 5.5)."""
    t2, t3 = tension_centre
    a2, a3 = shear_centre
    T = np.eye(6)
    T[0, 4], T[0, 5] = t3, -t2
    T[1, 3], T[2, 3] = -a3, a2
    return T.T @ np.diag(diagonal) @ T


class BeamSection:
    """A section tabulated along the span: 6x6 stiffnesses, masses per length and the sections' mass moments.

    Parameters
    ----------
    stations : (n,) array_like
        Arc lengths (m) from the root, increasing; one station: a uniform section.
    stiffness : (n, 6, 6) array_like
        ``C`` at each station (N, N m, N m^2 blocks), symmetric positive definite.
    mass : (n,) array_like
        Mass per length (kg/m).
    inertia : (n, 3, 3) or (n, 3) array_like
        Mass moments per length (kg m) about the reference line in ``e1, e2, e3`` (a matrix, or its diagonal
        ``(inertia_polar, inertia_flap, inertia_lag)``, i.e. ``rho (I_lag + I_flap), rho I_flap, rho I_lag``).
    description : str
        Where the numbers come from (the run's ``summary.json``).
    twist : (n,) array_like, optional
        Structural twist (rad) at the stations, which the reference line takes when it has none (an
        ElastoDyn blade's ``StrcTwst``).
    mass_centre : (n, 2) array_like, optional
        The mass centre's offset ``(e2, e3)`` (m) from the reference line; default on it.
    """

    def __init__(self, stations, stiffness, mass, inertia, description="given", twist=None, mass_centre=None):
        self.stations = np.atleast_1d(np.asarray(stations, float))
        n = self.stations.size
        self.stiffness = np.asarray(stiffness, float).reshape(n, 6, 6)
        self.mass = np.asarray(mass, float).reshape(n)
        inertia = np.asarray(inertia, float)
        self.inertia = inertia.reshape(n, 3, 3) if inertia.size == 9 * n else np.stack(
            [np.diag(row) for row in inertia.reshape(n, 3)])
        self.description = description
        self.twist = None if twist is None else np.asarray(twist, float).reshape(n)
        self.mass_centre = np.zeros((n, 2)) if mass_centre is None else np.asarray(mass_centre, float).reshape(n, 2)

    def mass_centre_at(self, s):
        """The mass centre's offset ``(0, e2, e3)`` (m, section frame) at arc lengths ``s``: (S, 3)."""
        s = np.asarray(s, float)
        columns = [np.interp(s.ravel(), self.stations, c) if self.stations.size > 1 else np.full(s.size, c[0])
                   for c in self.mass_centre.T]
        return np.stack([np.zeros(s.size), *columns], axis=-1).reshape(s.shape + (3,))

    def at(self, s):
        """``(C, m, J)`` at arc lengths ``s`` (any shape ``S``): (S, 6, 6), S and (S, 3, 3), linear between
        the stations (constant beyond them)."""
        s = np.asarray(s, float)
        if self.stations.size == 1:
            return (np.broadcast_to(self.stiffness[0], s.shape + (6, 6)).copy(), np.full(s.shape, self.mass[0]),
                    np.broadcast_to(self.inertia[0], s.shape + (3, 3)).copy())
        flat = s.ravel()
        pick = lambda table: np.stack([np.interp(flat, self.stations, column) for column in  # noqa: E731
                                       table.reshape(len(self.stations), -1).T], axis=-1)
        return (pick(self.stiffness).reshape(s.shape + (6, 6)), pick(self.mass).reshape(s.shape),
                pick(self.inertia).reshape(s.shape + (3, 3)))

    @classmethod
    def diagonal(cls, ea, ga_lag, ga_flap, gj, ei_flap, ei_lag, mass, inertia_polar, inertia_flap, inertia_lag,
                 description="given"):
        """The uniform section with a diagonal stiffness ``diag(EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag)``."""
        return cls([0.0], np.diag([ea, ga_lag, ga_flap, gj, ei_flap, ei_lag]), [mass],
                   [(inertia_polar, inertia_flap, inertia_lag)], description)

    @classmethod
    def isotropic(cls, young, shear_modulus, density, area, i_lag, i_flap, torsion, shear_coefficient=5 / 6,
                  description="isotropic"):
        """``EA, k G A (both shears), G J, E I`` and ``rho A, rho I`` of a homogeneous section."""
        k = shear_coefficient
        return cls.diagonal(young * area, k * shear_modulus * area, k * shear_modulus * area,
                            shear_modulus * torsion, young * i_flap, young * i_lag, density * area,
                            density * (i_lag + i_flap), density * i_flap, density * i_lag, description)

    @classmethod
    def from_scene(cls, scene, length):
        """The section of a scene whose beam is ``length`` (m) long: ``section.file``, or the scene's
        ``[section]`` (all of :data:`SECTION_KEYS`, numbers or span tables, and :data:`OFFSET_KEYS`), or
        without either the isotropic section of :meth:`from_body`."""
        given = {key: getattr(scene.section, key) for key in SECTION_KEYS + OFFSET_KEYS}
        shaped = [key for key in ("shape", "from") if getattr(scene.section, key) is not None]
        dimensions = [key for key in ("width", "height", "outer_diameter", "wall", "flange", "web")
                      if getattr(scene.section, key) is not None]
        if dimensions and scene.section.shape is None:
            raise SceneError(f"section.{dimensions[0]} is a dimension of a section.shape, and none is given",
                             source=scene.source, key=f"section.{dimensions[0]}")
        if shaped:
            other = [f"section.{key}" for key, value in given.items() if value is not None] + (
                ["section.file"] if scene.section.file is not None else []) + [f"section.{key}" for key in shaped[1:]]
            if other:
                raise SceneError(f"section.{shaped[0]} gives the whole section: {other[0]} cannot go with it",
                                 source=scene.source, key=other[0])
            from .shapes import shape_section

            if scene.section.shape is not None:
                body_section_unread(scene, "section.shape")
            return shape_section(scene, cls, offset_stiffness)
        if scene.section.file is not None:
            body_section_unread(scene, "section.file")
            return cls.from_file(scene, length, given)
        if all(given[key] is None for key in SECTION_KEYS):
            return cls.from_body(scene)
        body_section_unread(scene, "the [section]")
        missing = [key for key in SECTION_KEYS if given[key] is None]
        if missing:
            raise SceneError(f"a [section] needs all of {', '.join(SECTION_KEYS)}; missing {', '.join(missing)}",
                             source=scene.source, key=f"section.{missing[0]}")
        tables = {key: _SpanTable(scene, key, value, length) for key, value in given.items() if value is not None}
        s = np.unique(np.concatenate([table.s for table in tables.values()]))
        g = {key: table(s) for key, table in tables.items()}
        zero = np.zeros((s.size, 2))
        tension, shear = g.get("tension_centre", zero), g.get("shear_centre", zero)
        stiffness = [offset_stiffness(d, t, a) for d, t, a in zip(
            np.column_stack([g[k] for k in ("ea", "ga_lag", "ga_flap", "gj", "ei_flap", "ei_lag")]), tension, shear)]
        inertia = np.column_stack([g["inertia_polar"], g["inertia_flap"], g["inertia_lag"]])
        tabled = [key for key, table in tables.items() if table.s.size > 1]
        what = "uniform" if not tabled else f"tables over the span ({', '.join(tabled)}), linear between {s.size} stations"
        offsets = [key for key in OFFSET_KEYS[:2] if key in tables]
        return cls(s, stiffness, g["mass"], inertia,
                   f"[section] of the scene, {what}: stiffness diag(ea, ga_lag, ga_flap, gj, ei_flap, ei_lag)"
                   + (f" about the {' and '.join(offsets)} (offset_stiffness)" if offsets else "")
                   + ", mass and mass moments (about the reference line) as given"
                   + (", the mass centre off the line (mass_centre)" if "mass_centre" in tables else ""),
                   mass_centre=g.get("mass_centre"))

    @classmethod
    def from_file(cls, scene, length, given):
        """The section of ``section.file``: a BeamDyn blade (only ``section.file`` in ``[section]``) or an
        ElastoDyn one (``section.ea`` and ``section.gj`` may be given, else they are rigid)."""
        path = os.path.join(scene.base_dir, scene.section.file)
        try:
            blade = read_blade_file(path)
        except OSError as exc:
            raise SceneError(f"cannot read the blade file {path}: {exc.strerror or exc}", source=scene.source,
                             key="section.file") from None
        except ValueError as exc:
            raise SceneError(f"{path}: {exc}", source=scene.source, key="section.file") from None
        allowed = () if isinstance(blade, BeamDynBlade) else ("ea", "gj")
        extra = [key for key, value in given.items() if value is not None and key not in allowed]
        if extra:
            kind = "a BeamDyn file gives every property" if not allowed else \
                "an ElastoDyn file gives the mass, the flap and edge stiffness (section.ea and section.gj may be given)"
            raise SceneError(f"section.{extra[0]} given with section.file: {kind}", source=scene.source,
                             key=f"section.{extra[0]}")
        if isinstance(blade, BeamDynBlade):
            section = from_beamdyn(blade, length, path)
        else:
            tables = {key: _SpanTable(scene, key, given[key], length) for key in allowed if given[key] is not None}
            section = from_elastodyn(blade, length, path, tables)
        bad = section.first_not_positive_definite()
        if bad is not None:
            raise SceneError(f"{path}: the stiffness matrix at station {bad + 1} (s = {section.stations[bad]:.6g} m) "
                             "is not symmetric positive definite", source=scene.source, key="section.file")
        return section

    def first_not_positive_definite(self):
        """Index of the first station whose stiffness is not symmetric (to 1e-9 of its largest entry) positive
        definite, or None."""
        for i, C in enumerate(self.stiffness):
            if np.abs(C - C.T).max() > 1e-9 * np.abs(C).max():
                return i
            try:
                np.linalg.cholesky(C)
            except np.linalg.LinAlgError:
                return i
        return None

    @classmethod
    def from_body(cls, scene):
        """The planar beam's section made 3D: the rectangle of ``body.area`` and ``body.inertia``,
        depth ``d = sqrt(12 I / A)`` in the plane of rotation (lag) and width ``A / d`` (flap), with its
        torsion constant (:func:`rectangle_torsion`) and ``body.shear_coefficient`` for both shears."""
        b, m = scene.body, scene.material
        missing = [f"body.{name}" for name in ("area", "inertia") if getattr(b, name) is None]
        if missing:
            raise SceneError(f"the beam3d path without a [section] needs {', '.join(missing)}", source=scene.source,
                             key=missing[0])
        depth = math.sqrt(12.0 * b.inertia / b.area)
        width = b.area / depth
        return cls.isotropic(m.young, scene.shear_modulus, m.density, b.area, b.inertia, depth * width ** 3 / 12.0,
                             rectangle_torsion(depth, width), b.shear_coefficient,
                             f"isotropic rectangle of body.area and body.inertia: depth {depth:.6g} m (lag, in the "
                             f"plane of rotation) x width {width:.6g} m (flap), E, G and rho of [material], "
                             f"k = {b.shear_coefficient:g} on both shears")


def from_beamdyn(blade, length, source="BeamDyn file"):
    """The section of a :class:`~flexdyn.models.beam3d.blade_files.BeamDynBlade` on a beam ``length`` (m) long:
    ``C = P K P^T``, the mass moments ``P_3 M_rr P_3^T`` (about the reference line) in this module's order (``P``
    the turn of the frames), and the mass centre ``(x_cm, y_cm)`` of the coupling block (BeamDyn's
    ``M[2, 3] = m y_cm``, ``M[2, 4] = -m x_cm``, the rest of the block the skew matrix of that offset).
    ValueError for a mass matrix that is not of that form (unequal translational masses, an axial offset)."""
    M = blade.mass
    m = M[:, 0, 0]
    x_cm, y_cm = -M[:, 2, 4] / m, M[:, 2, 3] / m
    xi = np.column_stack([x_cm, y_cm, np.zeros_like(m)])
    skew = np.zeros((len(m), 3, 3))
    skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -xi[:, 2], xi[:, 1], -xi[:, 0]
    skew = skew - np.swapaxes(skew, 1, 2)  # S(xi): S(xi) v = xi x v
    expected = np.zeros_like(M)
    expected[:, :3, :3] = m[:, None, None] * np.eye(3)
    expected[:, 3:, :3] = m[:, None, None] * skew
    expected[:, :3, 3:] = np.swapaxes(expected[:, 3:, :3], 1, 2)
    expected[:, 3:, 3:] = M[:, 3:, 3:]
    error = np.abs(M - expected).max(axis=(1, 2))
    bad = np.flatnonzero(error > 1e-9 * np.maximum(np.abs(M).max(axis=(1, 2)), 1e-300))
    if bad.size:
        raise ValueError(f"the mass matrix at station {bad[0] + 1} (eta = {blade.eta[bad[0]]:g}) is not "
                         "[[m I, m S(xi)^T], [m S(xi), J]] with the mass centre xi in the section plane")
    stiffness = _BEAMDYN @ blade.stiffness @ _BEAMDYN.T
    inertia = _TURN @ M[:, 3:, 3:] @ _TURN.T
    centre = xi @ _TURN.T  # (0, e2, e3) = (z, -y, x) of BeamDyn's offset
    offset = bool(np.any(centre))
    return BeamSection(blade.eta * length, stiffness, m, inertia,
                       f"BeamDyn blade file {os.path.basename(str(source))}: {blade.eta.size} stations, 6x6 stiffness "
                       "and mass from BeamDyn's frame (x flap, y edge, z span) to (e1 span, e2 = -y lag, e3 = x flap)"
                       + (", the mass centre off the line" if offset else ""), mass_centre=centre[:, 1:])


def from_elastodyn(blade, length, source="ElastoDyn file", tables=None):
    """The section of an :class:`~flexdyn.models.beam3d.blade_files.ElastoDynBlade` on a beam ``length`` (m)
    long: ``EI_flap = AdjFlSt FlpStff``, ``EI_lag = AdjEdSt EdgStff``, ``m = AdjBlMs BMassDen``, the twist
    ``StrcTwst``, the mass moments :data:`ROTARY_FLOOR` ``m`` (ElastoDyn has none); ``EA`` and ``GJ`` from ``tables`` (``"ea"``, ``"gj"``:
    callables of ``s``) or rigid (:data:`RIGID_AXIAL`, :data:`RIGID_TORSION`), the shears rigid."""
    tables = tables or {}
    s = blade.fraction * length
    for table in tables.values():
        s = np.union1d(s, table.s)
    at = lambda column: np.interp(s, blade.fraction * length, column)  # noqa: E731
    flap, lag = blade.adjust_flap * at(blade.flap_stiffness), blade.adjust_edge * at(blade.edge_stiffness)
    stiff = np.maximum(flap, lag)
    ea = tables["ea"](s) if "ea" in tables else RIGID_AXIAL * stiff
    gj = tables["gj"](s) if "gj" in tables else RIGID_TORSION * stiff
    ga = RIGID_AXIAL * stiff
    stiffness = [np.diag(row) for row in np.column_stack([ea, ga, ga, gj, flap, lag])]
    stated = [f"{key.upper()} of [section]" for key in ("ea", "gj") if key in tables]
    rigid = [name for name, key in (("EA", "ea"), ("GJ", "gj")) if key not in tables]
    mass = blade.adjust_mass * at(blade.mass)
    inertia = ROTARY_FLOOR * np.column_stack([2.0 * mass, mass, mass])
    return BeamSection(s, stiffness, mass, inertia,
                       f"ElastoDyn blade file {os.path.basename(str(source))}: {blade.fraction.size} stations, flap "
                       f"and edge stiffness x {blade.adjust_flap:g}, {blade.adjust_edge:g} (AdjFlSt, AdjEdSt), mass x "
                       f"{blade.adjust_mass:g} (AdjBlMs), StrcTwst as the twist, mass moments {ROTARY_FLOOR:g} m^2 x m; "
                       + ", ".join(stated + [f"{', '.join(rigid + ['GA'])} rigid ({RIGID_AXIAL:g} max EI / m^2 for "
                                             f"EA and GA, {RIGID_TORSION:g} max EI for GJ)"]),
                       twist=np.radians(at(blade.twist_deg)))


class _SpanTable:
    """One ``[section]`` property along the span: a constant, or a table ``[[s, v...], ...]`` interpolated
    linearly in ``s``, strictly increasing and covering ``[0, length]`` (else SceneError naming ``key``)."""

    def __init__(self, scene, key, value, length):
        tabled = isinstance(value, tuple) and value and isinstance(value[0], tuple)
        if not tabled:
            self.s, self.values = np.zeros(1), np.atleast_2d(np.asarray(value, float))
            return
        rows = np.asarray(value, float)
        self.s, self.values = rows[:, 0], rows[:, 1:]
        where = dict(source=scene.source, key=f"section.{key}")
        if np.any(np.diff(self.s) <= 0.0):
            i = int(np.flatnonzero(np.diff(self.s) <= 0.0)[0])
            raise SceneError(f"the table is not increasing in span: s = {self.s[i]:g} m is followed by "
                             f"{self.s[i + 1]:g} m", **where)
        if self.s[0] > 1e-9 * length or self.s[-1] < length * (1.0 - 1e-9):
            raise SceneError(f"the table covers s = {self.s[0]:g} to {self.s[-1]:g} m; it must cover the span, "
                             f"0 to body.length = {length:g} m", **where)

    def __call__(self, s):
        """The property at ``s`` (len(s),) or, for a pair, (len(s), 2)."""
        out = np.column_stack([np.interp(s, self.s, column) if self.s.size > 1 else np.full(len(s), column[0])
                               for column in self.values.T])
        return out[:, 0] if out.shape[1] == 1 else out
