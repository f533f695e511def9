"""
The intermediate-axis flip of a rigid body
==========================================

``examples/rigid_dzhanibekov.py`` integrates a torque-free rigid body (Eq. 59) set spinning almost about its
intermediate axis, on the rotation group, and measures the flip period from the sign changes of
``omega_2`` against the elliptic-integral closed form. ``rigid_box_flip.toml`` is the same flip as a scene
(``flexdyn run rigid_box_flip.toml --model rigid``), its body's inertia taken from the solid path's mesh.
The page runs 15 s of the script's default 30 s.
"""

import runpy
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from flexdyn.scene.shipped import shipped_folder

EXAMPLES = shipped_folder()  # examples/ of the source tree
OUT = Path(tempfile.mkdtemp(prefix="flexdyn-gallery-"))
summary = runpy.run_path(str(EXAMPLES / "rigid_dzhanibekov.py"))["main"](["--out", str(OUT), "--end", "15"])

fig, ax = plt.subplots(figsize=(8, 4.5))
ax.imshow(plt.imread(OUT / "dzhanibekov.png"))
ax.set_axis_off()

# %%
# The scene: a box tumbling about its intermediate axis, its inertia from its mesh (5 s of the scene's 20 s).

import flexdyn  # noqa: E402

box = flexdyn.run(flexdyn.load_scene("rigid_box_flip.toml", overrides=["time.end=5", "output.plot=false"]),
                  model="rigid", progress=False)
print(box)
fig = box.plot()
