"""
A three-blade rotor on a motor-driven hub
=========================================

``rotor3.toml``, a system of four bodies (:doc:`/guide/systems`): a rigid hub (200 kg, J_zz = 100 kg m^2)
on a revolute joint about z, driven by a PD motor torque that tracks the spin-up of Eq. (68) to 6 rad/s in
15 s, with the assembly's 1300 kg m^2 fed forward; three reduced blades (``rotor_blade.toml``: Example 1's beam as a
solid on its reduced basis, :doc:`/guide/reduced`) clamped to the hub at 0.5 m, 120 degrees apart, each pitched by
10 degrees about its span. The blades' inertia enters the motor joint's row (Eq. 51), so the torque is the
whole rotor's. The three blades' tips, each in its own frame, coincide (their cyclic symmetry,
``tests/test_system_scene.py``). The rotor runs on the compiled loop (`flexdyn.models.system.kernels`): the
page runs the scene's whole 20 s.
"""

import tempfile

import matplotlib.pyplot as plt
import numpy as np

import flexdyn
from flexdyn.kinematics.motion import SpinUp

scene = flexdyn.load_scene("rotor3.toml", overrides=["output.plot=false"])
rotor = flexdyn.run(scene, model="system", out=tempfile.mkdtemp(prefix="flexdyn-gallery-"), progress=False)
print(rotor)
motor = np.genfromtxt(rotor.out / "joints.csv", delimiter=",", names=True)
reference = SpinUp(6.0, 15.0)

fig, (speed, torque, tips) = plt.subplots(3, 1, sharex=True, figsize=(8, 8), constrained_layout=True)
speed.plot(motor["t"], motor["motorrate"], label="hub speed")
speed.plot(motor["t"], [reference.rate(t) for t in motor["t"]], "k--", label="the PD law's reference (Eq. 68)")
speed.set_ylabel("rad/s")
speed.legend()
torque.plot(motor["t"], 1e-3 * motor["motortorque"])
torque.set_ylabel("motor torque (kN m)")
for k, style in zip((1, 2, 3), ("-", "--", ":")):
    tips.plot(rotor.t, 1e3 * rotor.probes[f"blade{k}.tip"][:, 1], style, label=f"blade{k}.tip v")
tips.set_xlabel("t (s)")
tips.set_ylabel("tip v, own frame (mm)")
tips.legend()
fig.suptitle("rotor3.toml, 0-20 s")

# %%
# The rotor seen from above: each blade's tip in the inertial frame (history.csv's ``blade1.tip.X, Y``
# ...), composed down the tree from the hub's angle, the blade's fixed joint at 0.5 m and 120 degrees, and
# its own deflection; the three tracks are each other's turned by 120 degrees.
fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
history = np.genfromtxt(rotor.out / "history.csv", delimiter=",", names=True)
for k in (1, 2, 3):
    ax.plot(history[f"blade{k}tipX"], history[f"blade{k}tipY"], label=f"blade{k} tip")
    ax.plot([0.0, history[f"blade{k}tipX"][-1]], [0.0, history[f"blade{k}tipY"][-1]], "k-", lw=0.8)
ax.set_aspect("equal")
ax.set_xlabel("X (m)")
ax.set_ylabel("Y (m)")
ax.legend()
ax.set_title("tip tracks, 0-20 s, and the blades at 20 s")
