"""
Example 2: a pinned-pinned beam spun up to its critical speed
=============================================================

``weng1992_ex2.toml``: a 20 m beam pinned at both ends to a rigid body that spins up to 2.219 rad/s, the
critical speed the paper reports. Both ends pinned, the beam stretches as it bows, and the midpoint's
deflection grows as the speed nears the critical one. This model's critical speed, converged in the
number of assumed modes, is 2.18177 rad/s: the paper's 2.219 is what a coarse basis gives (between 3 and 4
polynomial modes per field; coarse bases are stiffer and converge from above). So the spin-up ends just
above this model's critical speed. The whole 0-40 s run on the beam path.
"""

import flexdyn

scene = flexdyn.load_scene("weng1992_ex2.toml", overrides=["output.plot=false"])
beam = flexdyn.run(scene, model="beam", progress=False)
print(beam)
fig = beam.plot()

# %%
# The critical speed of this model, from the linearization about the steady spin:

sweep = flexdyn.modes(flexdyn.load_scene("weng1992_ex2.toml", needs_time=False), model="beam", count=2,
                      plot=False)
print(f"critical speed {sweep.critical['critical_omega']:.6g} rad/s (the paper: 2.219)")
