"""
A two-link flexible arm on driven joints
========================================

``flexible_arm.toml``, a system of two bodies (:doc:`/guide/systems`): two 5 m links of Example 1's
beam (``arm_link.toml``, 4 finite elements each). The shoulder, a revolute joint to the ground, turns by the spin-up law of
Eq. (68) to 1 rad/s in 5 s; the elbow, a revolute joint on the first link's deformed tip (it moves with
the link's ``u, v`` there and turns with its section), swings the other way by a second spin-up, to
-1.5 rad/s in 4 s. Each link's deflection is in its own frame. A system runs on the Python loop, so the
page runs the first 3 s of the scene's 8 s.
"""

import tempfile

import matplotlib.pyplot as plt
import numpy as np

import flexdyn

scene = flexdyn.load_scene("flexible_arm.toml", overrides=["time.end=3.0", "output.plot=false"])
arm = flexdyn.run(scene, model="system", out=tempfile.mkdtemp(prefix="flexdyn-gallery-"), progress=False)
print(arm)
joints = np.genfromtxt(arm.out / "joints.csv", delimiter=",", names=True)

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6), constrained_layout=True)
top.plot(joints["t"], np.degrees(joints["shoulderangle"]), label="shoulder (ground to upper)")
top.plot(joints["t"], np.degrees(joints["elbowangle"]), label="elbow (upper's tip to fore)")
top.set_ylabel("joint angle (deg)")
top.legend()
for name in ("upper.tip", "fore.tip"):
    bottom.plot(arm.t, 1e3 * arm.probes[name][:, 1], label=f"{name} v (its link's frame)")
bottom.set_xlabel("t (s)")
bottom.set_ylabel("tip deflection v (mm)")
bottom.legend()
fig.suptitle("flexible_arm.toml, 0-3 s")
