"""Sections of the 3D beam from a shape: a rectangle, a tube or an I, or the solid path's generated section.

The section's geometry (in the section plane: ``e2``, lag, in the plane of rotation; ``e3``, flap, out of
it) is meshed and solved by sectionproperties (Pilkey's finite-element warping analysis, ``Section``):
the area, the second moments about the centroid, the Saint-Venant torsion constant from the warping
function, the shear areas and the shear centre.  With ``[material]``'s E, G and rho the section is
``EA, G A_s2, G A_s3, GJ, E I_flap, E I_lag`` about the centroid (the reference line), the shear centre's
offset coupling shear and torsion (:func:`flexdyn.models.beam3d.section.offset_stiffness`), and the mass
moments ``rho (I_lag + I_flap), rho I_flap, rho I_lag``.

Shapes (``section.shape``), dimensions in m:

* ``rectangle``: ``width`` along ``e2``, ``height`` along ``e3``;
* ``tube``: ``outer_diameter`` and ``wall`` (a circle of 128 sides);
* ``I``: flanges ``width`` wide and ``flange`` thick, the web ``web`` thick, ``height`` overall along ``e3``.

``section.from = "solid"`` takes the section the solid path meshes (``solid.section``: the square of the
same EI with its density scaled, or the rectangle of ``body.area`` and ``body.inertia``), so that one scene
gives both paths on the same geometry.
"""

import numpy as np

from ...errors import SceneError
from ..section_shape import shape_dimensions

__all__ = ["shape_properties", "shape_section"]

def _geometry(shape, d):
    """The sectionproperties geometry of ``shape`` with dimensions ``d``, its x along e2 and y along e3."""
    from sectionproperties.pre.library import circular_hollow_section, i_section, rectangular_section

    if shape == "rectangle":
        return rectangular_section(d=d["height"], b=d["width"])
    if shape == "tube":
        return circular_hollow_section(d=d["outer_diameter"], t=d["wall"], n=128)
    return i_section(d=d["height"], b=d["width"], t_f=d["flange"], t_w=d["web"], r=0.0, n_r=1)


def shape_properties(shape, dimensions, elements=2000):
    """``dict(area, i_flap, i_lag, torsion, shear_lag, shear_flap, shear_centre)`` of a shape (m^2, m^4, m^4, m^4,
    m^2, m^2, (e2, e3) m from the centroid), by sectionproperties on about ``elements`` triangles."""
    from sectionproperties.analysis import Section

    geometry = _geometry(shape, dimensions)
    geometry.create_mesh(mesh_sizes=[geometry.calculate_area() / elements])
    section = Section(geometry)
    section.calculate_geometric_properties()
    section.calculate_warping_properties()
    ixx, iyy, _ = section.get_ic()
    a_sx, a_sy = section.get_as()
    centre = np.subtract(section.get_sc(), section.get_c())
    centre[np.abs(centre) < 1e-5 * np.sqrt(section.get_area())] = 0.0  # the mesh's noise on a symmetric shape
    return {"area": section.get_area(), "i_flap": float(ixx), "i_lag": float(iyy), "torsion": float(section.get_j()),
            "shear_lag": float(a_sx), "shear_flap": float(a_sy), "shear_centre": tuple(float(x) for x in centre)}


def shape_section(scene, section_class, offset_stiffness):
    """The :class:`~flexdyn.models.beam3d.section.BeamSection` (``section_class``) of ``section.shape`` or
    ``section.from = "solid"``, with ``[material]``'s E, G and rho; SceneError for a missing dimension or
    sectionproperties not installed."""
    s = scene.section
    density = scene.material.density
    solid = getattr(s, "from") is not None
    if solid:
        from ..solid.mesh import section as solid_section, square_warning

        missing = [f"body.{name}" for name in ("area", "inertia") if getattr(scene.body, name) is None]
        if missing:
            raise SceneError(f"section.from = 'solid' takes the solid's section of body.area and body.inertia: give "
                             f"{', '.join(missing)}", source=scene.source, key=missing[0])
        square_warning(scene, stacklevel=4)
        depth, width, density = solid_section(scene)
        shape, dimensions = "rectangle", {"width": depth, "height": width}
        where = f"the solid path's {scene.solid.section} section (solid.section)"
    else:
        shape, dimensions = shape_dimensions(scene)
        where = f"section.shape = {shape!r}"
    try:
        p = shape_properties(shape, dimensions)
    except ImportError:
        raise SceneError("a section from its shape needs sectionproperties: pip install 'flexdyn[sections]'",
                         source=scene.source, key="section.from" if solid else "section.shape") from None
    except ValueError as exc:  # a wall thicker than the radius, a web wider than the flange, ...
        raise SceneError(f"{where}: {exc}", source=scene.source, key="section.shape") from None
    E, G = scene.material.young, scene.shear_modulus
    stiffness = offset_stiffness([E * p["area"], G * p["shear_lag"], G * p["shear_flap"], G * p["torsion"],
                                  E * p["i_flap"], E * p["i_lag"]], shear_centre=p["shear_centre"])
    text = ", ".join(f"{k} {v:.6g} m" for k, v in dimensions.items())
    return section_class([0.0], stiffness, [density * p["area"]],
                         [(density * (p["i_flap"] + p["i_lag"]), density * p["i_flap"], density * p["i_lag"])],
                         f"{where} ({text}) by sectionproperties: A {p['area']:.6g} m^2, I_flap {p['i_flap']:.6g}, "
                         f"I_lag {p['i_lag']:.6g}, J {p['torsion']:.6g} m^4 (warping), shear areas "
                         f"{p['shear_lag']:.6g}, {p['shear_flap']:.6g} m^2; E, G of [material], rho {density:g}")
