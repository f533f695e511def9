"""Systems of bodies joined in a tree (Eqs. 51-59): :class:`SystemModel`, the joints and the tree's kinematics.

For the scene ledger: a system scene reads the run's tables below (:data:`SCENE_KEYS`) and owns its
``[[bodies]]`` and ``[[joints]]`` (:data:`OWN_TABLES`; their keys are
:data:`flexdyn.scene.system.BODY_KEYS` and :data:`flexdyn.scene.system.JOINT_KEYS`).  Each body reads
its own scene's keys as its model kind does (``beam``, ``reduced``, ``solid``, ``rigid``: the ledger's
check on that kind, :func:`flexdyn.scene.ledger.check`, a key the body's model does not read an exit 2
naming the body and the key), less ``[motion]``, ``[base]`` and the run's tables
(:data:`flexdyn.scene.ledger.BODY_RUN_TABLES`: ``[time]``, ``[integrator]``, ``[output]`` ...), which the
system's replace: a body's ``[motion]`` or ``[base]`` given is a warning in summary.json, its run tables a
warning and their keys listed under ``unused`` as ``<body>.<key>``; its ``[hub]`` or ``loads.gravity``
an exit 2.
"""

from .model import SystemModel

__all__ = ["SystemModel", "SCENE_KEYS", "OWN_TABLES"]

#: The dotted keys a system scene reads for the run as a whole (the ground's motion, gravity, the run).
SCENE_KEYS = ("title", "time.*", "integrator.*", "solver.*", "motion.*", "base.*", "loads.gravity", "output.*",
              "limits.*", "initial.*", "static.*")
#: The system path's own tables.
OWN_TABLES = ("bodies", "joints")
