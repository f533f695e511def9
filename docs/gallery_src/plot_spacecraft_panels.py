"""
A spacecraft with two flexible panels, slewed by a torque on its bus
====================================================================

``spacecraft_panels.toml``, a system of three bodies (:doc:`/guide/systems`): a 200 kg rigid bus on a
free joint (six coordinates: a floating base) and two solar panels, each the reduced 3D body of
``spacecraft_panel.toml`` (a 5 m aluminium strip, first clamped bending frequency 15.2 rad/s), fixed to
the bus's +x and -x faces. A constant torque on the bus (``bodies.torque = [1, 0, 10]`` N m, bus
components) slews it; the panels bend in the slew plane and feed back on the bus. ``system.csv``
gives the total momenta: the linear one stays zero, the angular one grows by the torque's impulse.
A free joint keeps a system on the Python loop, so the page runs the first 1 s of the scene's 10 s.
"""

import tempfile

import matplotlib.pyplot as plt
import numpy as np

import flexdyn

scene = flexdyn.load_scene("spacecraft_panels.toml", overrides=["time.end=1.0", "output.plot=false"])
craft = flexdyn.run(scene, model="system", out=tempfile.mkdtemp(prefix="flexdyn-gallery-"), progress=False)
print(craft)
joints = np.genfromtxt(craft.out / "joints.csv", delimiter=",", names=True)
totals = np.genfromtxt(craft.out / "system.csv", delimiter=",", names=True)

fig, (spin, momentum, tips) = plt.subplots(3, 1, sharex=True, figsize=(8, 8), constrained_layout=True)
for axis in ("x", "z"):
    spin.plot(joints["t"], joints[f"orbitw{axis}"], label=f"bus w{axis}")
spin.set_ylabel("rad/s")
spin.legend()
momentum.plot(totals["t"], totals["hz"], label="h_z, system.csv")
momentum.plot(totals["t"], 10.0 * totals["t"], "k--", label="the torque's impulse, 10 N m x t")
momentum.set_ylabel("N m s")
momentum.legend()
for name in ("left.tip", "right.tip"):
    tips.plot(craft.t, 1e3 * craft.probes[name][:, 1], label=f"{name} v (its panel's frame)")
tips.set_xlabel("t (s)")
tips.set_ylabel("tip v (mm)")
tips.legend()
fig.suptitle("spacecraft_panels.toml, 0-1 s")
