"""
A rotor of three geometrically exact 3D beams, coned and pitched
================================================================

``rotor3_beam3d.toml``, a system of four bodies (:doc:`/guide/systems`): ``rotor3.toml``'s rigid hub on its
PD-driven motor joint (the spin-up of Eq. 68 to 6 rad/s in 15 s), carrying three geometrically exact 3D beams
(``rotor_blade3d.toml``: Example 1's beam with its lag stiffness in flap too, :doc:`/guide/beam3d`) clamped at
0.5 m, 120 degrees apart, each coned 5 degrees out of the plane of rotation and pitched 10 degrees. The blades'
sections turn on the rotation group, rebased after each step by the system's accept; their roots ride the hub.
The spin-up lags the blades (v), and the coning turns part of the centrifugal load across the span, so they
flap (w) as they spin up. A 3D beam has no compiled form in a system yet: the rotor steps on the Python loop,
and this page runs its first 2 s.
"""

import tempfile

import matplotlib.pyplot as plt
import numpy as np

import flexdyn
from flexdyn.kinematics.motion import SpinUp

scene = flexdyn.load_scene("rotor3_beam3d.toml", overrides=["output.plot=false", "time.end=2.0"])
rotor = flexdyn.run(scene, model="system", out=tempfile.mkdtemp(prefix="flexdyn-gallery-"), progress=False)
print(rotor)
motor = np.genfromtxt(rotor.out / "joints.csv", delimiter=",", names=True)
reference = SpinUp(6.0, 15.0)

fig, (speed, lag, flap) = plt.subplots(3, 1, sharex=True, figsize=(8, 8), constrained_layout=True)
speed.plot(motor["t"], motor["motorrate"], label="hub speed")
speed.plot(motor["t"], [reference.rate(t) for t in motor["t"]], "k--", label="the PD law's reference (Eq. 68)")
speed.set_ylabel("rad/s")
speed.legend()
for k, style in zip((1, 2, 3), ("-", "--", ":")):
    lag.plot(rotor.t, 1e3 * rotor.probes[f"blade{k}.tip"][:, 1], style, label=f"blade{k}.tip v")
    flap.plot(rotor.t, 1e3 * rotor.probes[f"blade{k}.tip"][:, 2], style, label=f"blade{k}.tip w")
lag.set_ylabel("tip v, lag (mm)")
flap.set_ylabel("tip w, flap (mm)")
flap.set_xlabel("t (s)")
lag.legend()
flap.legend()
fig.suptitle("rotor3_beam3d.toml, 0-2 s: each blade in its own (coned, pitched) frame")
