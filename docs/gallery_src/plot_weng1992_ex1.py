"""
Example 1: the spin-up of a cantilever
======================================

``weng1992_ex1.toml``: the paper's Example 1, Table 1's aluminium beam, 10 m long, clamped to a hub that
spins up to 6 rad/s in 15 s (Eq. 68). On the beam path the whole 0-20 s run takes a fraction of a
second. The tip lags behind the turning frame during the spin-up (v < 0), then vibrates about the
small steady deflection of the spinning beam.
"""

import flexdyn

scene = flexdyn.load_scene("weng1992_ex1.toml", overrides=["output.plot=false"])
beam = flexdyn.run(scene, model="beam", progress=False)
print(beam)
fig = beam.plot()
