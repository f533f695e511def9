"""The geometrically exact 3D beam path (``--model beam3d``): Simo-Reissner sections in the moving frame."""

from .geometry import ReferenceLine, read_key_points
from .model import TERMS, Beam3DModel
from .section import BeamSection

__all__ = ["Beam3DModel", "BeamSection", "ReferenceLine", "read_key_points", "TERMS"]
