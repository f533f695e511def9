"""The reduced Timoshenko-beam path (Eqs. 60-67)."""

from .model import TERMS, BeamModel, Section
from .span import FiniteElementSpan, ModalSpan, support_constraints

__all__ = ["BeamModel", "Section", "TERMS", "FiniteElementSpan", "ModalSpan", "support_constraints"]
