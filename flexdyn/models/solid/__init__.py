"""The general 3D path: Saint Venant-Kirchhoff solids on scikit-fem elements (Eqs. 14-51).

The names are imported at their first use (PEP 562), so that what needs only the skfem-free parts
(:mod:`.elasticity`'s kernels, :mod:`.frame_factors`: a reduced run from its saved file) does not load
scikit-fem and the assembly's compiled kernels.
"""

import importlib

__all__ = ["SolidModel", "TERMS", "ElasticKernel", "internal_force_form", "tangent_form", "lame",
           "ELEMENTS", "beam_mesh", "load_mesh"]

#: The module of each name of :data:`__all__`.
_HOME = {"SolidModel": "model", "TERMS": "model", "ElasticKernel": "elasticity", "internal_force_form": "elasticity",
         "tangent_form": "elasticity", "lame": "elasticity", "ELEMENTS": "mesh", "beam_mesh": "mesh",
         "load_mesh": "mesh"}


def __getattr__(name):
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)


def __dir__():
    return sorted([*globals(), *__all__])
