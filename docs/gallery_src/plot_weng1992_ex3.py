"""
Example 3: a beam at the rim of a wheel, pointing inward
========================================================

``weng1992_ex3.toml``: a cantilever at the rim of a wheel of radius 10 m, pointing towards the axis, at a
constant speed. The centrifugal force compresses it: below the critical speed it vibrates, above it the
deflection grows. The whole 0-60 s run on the beam path, at the scene's 3 rad/s.
"""

import flexdyn

scene = flexdyn.load_scene("weng1992_ex3.toml", overrides=["output.plot=false"])
beam = flexdyn.run(scene, model="beam", progress=False)
print(beam)
fig = beam.plot()
