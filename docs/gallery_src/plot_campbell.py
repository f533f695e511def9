"""
A Campbell diagram and the critical speed
=========================================

``flexdyn modes weng1992_ex3.toml``: at each constant speed the steady state is found by Newton, the same
model code is linearized about it (mass, gyroscopic and tangent stiffness matrices) and the gyroscopic
eigenproblem solved. Example 3's first frequency falls to zero at the critical speed, past which the mode
diverges (drawn as minus its growth rate). The beam path's sweep takes a fraction of a second.
"""

import numpy as np

import flexdyn

scene = flexdyn.load_scene("weng1992_ex3.toml", needs_time=False)
campbell = flexdyn.modes(scene, model="beam", omegas=np.linspace(0.0, 4.0, 41), count=3, plot=False)
print(campbell)
fig = campbell.plot()
