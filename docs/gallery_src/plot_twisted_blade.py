"""
The reduced blade: a pre-twisted plate on a few coordinates
===========================================================

``twisted_blade.toml``: an aluminium plate 1 m long, its section turned linearly to 30 degrees at the tip
(``meshes/twisted_plate_hex.msh``), spun up about the body z axis. The twist couples flap and lag.
``--model reduced`` runs the solid of the scene on a few coordinates, ``u = Phi eta``, keeping its Green
strain: the lowest vibration modes, the static responses to the frame's loads and the modes' static
derivatives, built from the mesh (the paper's assumed modes, Eq. 30). The page runs the first 0.5 s of
the scene's 1.5 s; most of the time is the basis, built once.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

import flexdyn
from flexdyn.io.view import offscreen_problem, view

OUT = Path(tempfile.mkdtemp(prefix="flexdyn-gallery-"))
scene = flexdyn.load_scene("twisted_blade.toml", overrides=[
    "time.end=0.5", "output.vtk_frames=10", "output.plot=false"])
blade = flexdyn.run(scene, model="reduced", out=OUT / "blade", vtk=True, progress=False)
print(blade)
print("basis:", blade.summary["reduction"]["coordinates"], "coordinates,", blade.summary["reduction"]["kinds"])
fig = blade.plot()

# %%
# The full field of the reduced run at t = 0.5 s, coloured by the displacement:

problem = offscreen_problem()
if problem:
    print(f"no 3D view: {problem}")
else:
    png = view(OUT / "blade", field="displacement", screenshot=OUT / "blade.png", window_size=(1200, 600))
    picture, ax = plt.subplots(figsize=(10, 5))
    ax.imshow(plt.imread(png))
    ax.set_axis_off()
