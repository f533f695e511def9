"""
A free-floating spinning beam
=============================

``free_spinning_beam.toml``: the hub centre is free (``hub.free = true``): it moves in the plane while the
beam spins and vibrates, and linear and angular momentum and the energy are conserved to second order in
the step. The page runs the first 3 s of the scene's 10 s.
"""

import flexdyn

scene = flexdyn.load_scene("free_spinning_beam.toml", overrides=["time.end=3", "output.plot=false"])
run = flexdyn.run(scene, model="beam", progress=False)
print(run)
fig = run.plot()
