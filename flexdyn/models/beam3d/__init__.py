"""The geometrically exact 3D beam path (``--model beam3d``): Simo-Reissner sections in the moving frame."""

from .geometry import ReferenceLine, read_key_points
from .model import TERMS, Beam3DModel
from .section import BeamSection

__all__ = ["Beam3DModel", "BeamSection", "ReferenceLine", "read_key_points", "TERMS", "SCENE_KEYS", "OWN_TABLES"]

#: The scene keys the beam3d path reads (glob patterns on dotted keys), for the scene ledger.
SCENE_KEYS = ("title", "material.*", "body.length", "body.area", "body.inertia", "body.shear_coefficient",
              "body.root_radius", "body.pointing", "body.reference_line", "supports.*", "motion.*", "base.*",
              "initial.*", "time.*", "integrator.*", "solver.*", "terms.*", "loads.tip_force", "loads.line_load",
              "loads.tip_moment", "loads.frame", "loads.gravity", "limits.*", "output.*", "probes", "probes.*",
              "beam3d.*", "section.*", "static.*")
#: The tables that belong to the beam3d path alone.
OWN_TABLES = ("beam3d", "section")
