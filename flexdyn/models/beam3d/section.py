"""Sections of the 3D beam: a 6x6 stiffness and the mass per length with its moments.

Strains and section forces are in the section frame ``[e1 e2 e3]``
(:mod:`flexdyn.models.beam3d.geometry`): ``(gamma_1, gamma_2, gamma_3, kappa_1, kappa_2, kappa_3)``,
extension, the shears along ``e2`` (lag) and ``e3`` (flap), torsion, and the curvatures about ``e2``
(flap bending, displacement ``w``) and ``e3`` (lag bending, displacement ``v``); the section forces
are ``C`` times them (Simo & Vu-Quoc 1986; BeamDyn's 6x6 ``K`` in the same order).
"""

import math

import numpy as np

from ...errors import SceneError

__all__ = ["BeamSection", "rectangle_torsion", "SECTION_KEYS"]

#: The keys of a scene's ``[section]`` (numbers, uniform along the span).
SECTION_KEYS = ("ea", "ga_lag", "ga_flap", "gj", "ei_lag", "ei_flap", "mass", "inertia_lag", "inertia_flap",
                "inertia_polar")


def rectangle_torsion(depth, width):
    """Saint-Venant torsion constant (m^4) of a ``depth x width`` rectangle: ``a b^3 (16/3 - 3.36 (b/a)
    (1 - b^4 / (12 a^4)))`` with ``a >= b`` the half sides (Roark, Table 10.7; error < 0.1 %)."""
    a, b = max(depth, width) / 2.0, min(depth, width) / 2.0
    return a * b ** 3 * (16.0 / 3.0 - 3.36 * (b / a) * (1.0 - b ** 4 / (12.0 * a ** 4)))


class BeamSection:
    """A uniform section: 6x6 stiffness ``C``, mass per length ``m`` and the section's mass moments.

    Parameters
    ----------
    stiffness : (6, 6) array_like
        ``C`` (N, N m, N m^2 blocks), symmetric positive definite.
    mass : float
        Mass per length (kg/m).
    inertia : (3,) array_like
        Mass moments per length (kg m) about ``e1, e2, e3``: ``(inertia_polar, inertia_flap,
        inertia_lag)``, i.e. ``rho (I_lag + I_flap), rho I_flap, rho I_lag``.
    description : str
        Where the numbers come from (a run's summary).
    """

    def __init__(self, stiffness, mass, inertia, description="given"):
        self.stiffness = np.asarray(stiffness, float).reshape(6, 6)
        self.mass = float(mass)
        self.inertia = np.diag(np.asarray(inertia, float))
        self.description = description

    @classmethod
    def diagonal(cls, ea, ga_lag, ga_flap, gj, ei_flap, ei_lag, mass, inertia_polar, inertia_flap, inertia_lag,
                 description="given"):
        """The section with a diagonal stiffness ``diag(EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag)``."""
        return cls(np.diag([ea, ga_lag, ga_flap, gj, ei_flap, ei_lag]), mass,
                   (inertia_polar, inertia_flap, inertia_lag), description)

    @classmethod
    def isotropic(cls, young, shear_modulus, density, area, i_lag, i_flap, torsion, shear_coefficient=5 / 6,
                  description="isotropic"):
        """``EA, k G A (both shears), G J, E I`` and ``rho A, rho I`` of a homogeneous section."""
        k = shear_coefficient
        return cls.diagonal(young * area, k * shear_modulus * area, k * shear_modulus * area,
                            shear_modulus * torsion, young * i_flap, young * i_lag, density * area,
                            density * (i_lag + i_flap), density * i_flap, density * i_lag, description)

    @classmethod
    def from_scene(cls, scene):
        """The scene's ``[section]`` (all of :data:`SECTION_KEYS`), or without one the isotropic section of
        :meth:`from_body`."""
        given = {key: getattr(scene.section, key) for key in SECTION_KEYS}
        if all(value is None for value in given.values()):
            return cls.from_body(scene)
        missing = [key for key, value in given.items() if value is None]
        if missing:
            raise SceneError(f"a [section] needs all of {', '.join(SECTION_KEYS)}; missing {', '.join(missing)}",
                             source=scene.source, key=f"section.{missing[0]}")
        g = given
        return cls.diagonal(g["ea"], g["ga_lag"], g["ga_flap"], g["gj"], g["ei_flap"], g["ei_lag"], g["mass"],
                            g["inertia_polar"], g["inertia_flap"], g["inertia_lag"],
                            "[section] of the scene: diagonal stiffness (ea, ga_lag, ga_flap, gj, ei_flap, ei_lag), "
                            "mass and mass moments as given")

    @classmethod
    def from_body(cls, scene):
        """The planar beam's section made 3D: the rectangle of ``body.area`` and ``body.inertia``,
        depth ``d = sqrt(12 I / A)`` in the plane of rotation (lag) and width ``A / d`` (flap), with its
        torsion constant (:func:`rectangle_torsion`) and ``body.shear_coefficient`` for both shears."""
        b, m = scene.body, scene.material
        depth = math.sqrt(12.0 * b.inertia / b.area)
        width = b.area / depth
        return cls.isotropic(m.young, scene.shear_modulus, m.density, b.area, b.inertia, depth * width ** 3 / 12.0,
                             rectangle_torsion(depth, width), b.shear_coefficient,
                             f"isotropic rectangle of body.area and body.inertia: depth {depth:.6g} m (lag, in the "
                             f"plane of rotation) x width {width:.6g} m (flap), E, G and rho of [material], "
                             f"k = {b.shear_coefficient:g} on both shears")
