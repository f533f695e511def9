"""
A satellite's boom during a slew
================================

``satellite_slew.toml``: a 5 m boom on a spacecraft that slews 0.6 rad about (0, 1, 1)/sqrt 2 in 5 s, rest
to rest (``motion.kind = "slew"``, a versine rate). The boom bends during the slew and vibrates after it;
two Euler-Bernoulli modes integrated by ``solve_ivp`` give its residual amplitude to 0.85 %. The page runs
the solid over the first 2.5 s of the scene's 12 s (the full run takes about a minute); below it, the
stored picture of the full run.
"""


import matplotlib.pyplot as plt

import flexdyn
from flexdyn.scene.shipped import shipped_folder

scene = flexdyn.load_scene("satellite_slew.toml", overrides=["time.end=2.5", "output.plot=false"])
boom = flexdyn.run(scene, model="solid", progress=False)
print(boom)
fig = boom.plot()

# %%
# The full 0-12 s run (``flexdyn run satellite_slew.toml --model solid``), stored:

stored, ax = plt.subplots(figsize=(8, 4.5))
ax.imshow(plt.imread(shipped_folder().parent / "docs" / "img" / "satellite_slew.png"))
ax.set_axis_off()
