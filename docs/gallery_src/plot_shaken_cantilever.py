"""
A cantilever on a shaking base
==============================

``shaken_cantilever.toml``: Example 1's cantilever, not spinning, on a base that shakes along Y at 91 % of
its first resonance (``[base] kind = "harmonic"``). The tip beats near resonance; the closed-form modal
base-excitation response agrees to 0.25 % of the peak at h = 0.01 s (``tests/test_motion_verification.py``).
The whole 0-20 s run on the beam path.
"""

import flexdyn

scene = flexdyn.load_scene("shaken_cantilever.toml", overrides=["output.plot=false"])
run = flexdyn.run(scene, model="beam", progress=False)
print(run)
fig = run.plot()
