"""Systems of bodies joined in a tree (Eqs. 51-59): :class:`SystemModel`, the joints and the tree's kinematics."""

from .model import SystemModel

__all__ = ["SystemModel"]
