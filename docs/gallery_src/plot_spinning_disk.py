"""
A spinning disk on a curved mesh
================================

``spinning_disk.toml``: a steel disk clamped to its shaft, on a curved 27-node hexahedral mesh (an annulus,
``meshes/disk_hex.msh`` from ``meshes/make_meshes.py``), spun up about its axis. The hoop and radial
stresses grow with the square of the speed. The page runs the first 10 ms of the scene's 60 ms on the
solid path (the whole run takes about a minute) and draws the von Mises stress at the last frame.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

import flexdyn
from flexdyn.io.view import offscreen_problem, view

OUT = Path(tempfile.mkdtemp(prefix="flexdyn-gallery-"))
scene = flexdyn.load_scene("spinning_disk.toml", overrides=["time.end=0.01", "output.vtk_frames=4",
                                                            "output.plot=false"])
disk = flexdyn.run(scene, model="solid", out=OUT / "disk", vtk=True, progress=False)
print(disk)
fig = disk.plot()

# %%
# The von Mises stress (MPa) at t = 10 ms:

problem = offscreen_problem()
if problem:
    print(f"no 3D view: {problem}")
else:
    png = view(OUT / "disk", field="von_mises", screenshot=OUT / "disk.png", window_size=(1000, 800))
    picture, ax = plt.subplots(figsize=(8, 6.4))
    ax.imshow(plt.imread(png))
    ax.set_axis_off()
