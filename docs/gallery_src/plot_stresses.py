"""
Stresses in the spinning solid
==============================

Every run records the largest von Mises stress over the body and the run, and where and when it acts
(``summary.json``'s ``max_von_mises`` and ``max_von_mises_at``); with ``vtk=True`` it writes the stress
field of each frame: on the solid, the Cauchy stress recovered at the nodes and its von Mises form. Here
Example 1 on a coarse solid (6 quadratic hexahedra along the span), over the first 8 s (the spin-up and
the peak deflection) at a step of 0.025 s, and the field at the last frame, drawn by ``flexdyn view``'s
renderer (the deformation magnified, as the picture says).
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

import flexdyn
from flexdyn.io.view import offscreen_problem, view

OUT = Path(tempfile.mkdtemp(prefix="flexdyn-gallery-"))
scene = flexdyn.load_scene("weng1992_ex1.toml", overrides=[
    "solid.elements=6", "time.step=0.025", "time.end=8", "output.vtk_frames=20", "output.plot=false"])
solid = flexdyn.run(scene, model="solid", out=OUT / "solid", vtk=True, progress=False)
print(solid)
at = solid.summary["max_von_mises_at"]
print(f"peak von Mises {solid.summary['max_von_mises'] / 1e6:.3g} MPa at t = {at['t']:.3g} s, "
      f"undeformed position {at['position']} m")

# %%
# The von Mises stress (MPa) at t = 8 s: largest at the root's fibres, where the bending moment of the
# lagging beam is largest. In a notebook, ``solid.view()`` draws the same picture inline.

problem = offscreen_problem()
if problem:
    print(f"no 3D view: {problem}")
else:
    png = view(OUT / "solid", field="von_mises", screenshot=OUT / "von_mises.png", window_size=(1200, 600))
    fig, ax = plt.subplots(figsize=(10, 5))
    ax.imshow(plt.imread(png))
    ax.set_axis_off()
