"""
A flexible block flips about its intermediate axis
==================================================

``examples/solid_dzhanibekov.py``: a free-floating 1 m x 0.6 m x 0.3 m block (two quadratic hexahedra,
Young's modulus 1 GPa) set turning at one revolution a second about its intermediate principal axis, with
1 % about the smallest; no load. The frame's position and attitude are coordinates of the solid
(``flexdyn.models.solid.free.FreeSolidModel``), and the same body as a rigid body (Eq. 59) runs alongside.
The flip period of the flexible block is the closed form's to 2e-7 at h = 5 ms (``tests/test_solid_free.py``).
The page runs 4 s of the script's 12 s at h = 10 ms.
"""

import runpy

import matplotlib.pyplot as plt

from flexdyn.scene.shipped import shipped_folder

example = runpy.run_path(str(shipped_folder() / "solid_dzhanibekov.py"))  # examples/ of the source tree
flexible, rigid = example["simulate"](1e9, 4.0, 0.01)

fig, ax = plt.subplots(figsize=(8, 3.5))
ax.plot(flexible["t"], flexible["omega_y"], label="flexible block (solid path)")
ax.plot(rigid["t"], rigid["omega"][:, 1], "--", label="rigid body (Eq. 59)")
ax.set_xlabel("t (s)")
ax.set_ylabel("omega_y (rad/s), body frame")
ax.set_title("The intermediate axis flips: omega_y changes sign")
ax.legend()
