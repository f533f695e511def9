"""The general 3D path: Saint Venant-Kirchhoff solids on scikit-fem elements (Eqs. 14-51)."""

from .elasticity import ElasticKernel, internal_force_form, lame, tangent_form
from .mesh import ELEMENTS, beam_mesh, load_mesh
from .model import TERMS, SolidModel

__all__ = ["SolidModel", "TERMS", "ElasticKernel", "internal_force_form", "tangent_form", "lame",
           "ELEMENTS", "beam_mesh", "load_mesh"]
