"""Reduced 3D bodies: a solid mesh's SVK body on a few assumed deflection forms (Eq. 30), projected exactly."""

from .basis import DERIVATIVES, Basis, FrameAxes, build_basis
from .model import ReducedModel
from .tensors import ElasticTensors, project

__all__ = ["ReducedModel", "Basis", "FrameAxes", "build_basis", "DERIVATIVES", "ElasticTensors", "project"]
