"""
A spin-up driven by a hub torque
================================

``examples/hub_spinup.py`` runs ``hub_torque_spinup.toml``: Example 1 with the hub angle a coordinate,
driven by a PD torque that tracks the Eq. (68) spin-up, against the same model with the hub angle
prescribed (a constraint whose reaction is the torque the prescribed spin-up needs). It plots the hub
speed and its lag, both torques, both tip deflections and the energy balance ``E(t) - E(0) - W(t)`` of the
driven run, which closes to second order in the step. The whole 0-20 s runs.
"""

import runpy
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from flexdyn.scene.shipped import shipped_folder

EXAMPLES = shipped_folder()  # examples/ of the source tree
OUT = Path(tempfile.mkdtemp(prefix="flexdyn-gallery-"))
summary = runpy.run_path(str(EXAMPLES / "hub_spinup.py"))["main"](["--out", str(OUT)])

fig, ax = plt.subplots(figsize=(9, 7))
ax.imshow(plt.imread(OUT / "hub_spinup.png"))
ax.set_axis_off()
