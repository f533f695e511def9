"""
A two-link flexible arm on driven joints
========================================

``flexible_arm.toml``, a system of two bodies (:doc:`/guide/systems`): two 5 m links of Example 1's
beam (``arm_link.toml``, 4 finite elements each). The shoulder, a revolute joint to the ground, turns by the spin-up law of
Eq. (68) to 1 rad/s in 5 s; the elbow, a revolute joint on the first link's deformed tip (it moves with
the link's ``u, v`` there and turns with its section), swings the other way by a second spin-up, to
-1.5 rad/s in 4 s. Each link's deflection is in its own frame. A joint on a flexible parent's deformed
point keeps a system on the Python loop, so the page runs the first 3 s of the scene's 8 s.
"""

import tempfile

import matplotlib.pyplot as plt
import numpy as np

import flexdyn

scene = flexdyn.load_scene("flexible_arm.toml", overrides=["time.end=3.0", "output.plot=false", "output.vtk_frames=6"])
arm = flexdyn.run(scene, model="system", out=tempfile.mkdtemp(prefix="flexdyn-gallery-"), vtk=True, progress=False)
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

# %%
# The arm in the inertial plane: the VTK series has one part per link (``vtk/upper_*.vtu``,
# ``vtk/fore_*.vtu``, one ``solution.pvd``), each link's mesh carried by its frame and its deformation in
# inertial components, so the warped points are where the link is. The deflections are millimetres on
# 10 m; the picture shows the joints' motion.
import meshio

fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
for k in range(7):
    for link, style in (("upper", "-"), ("fore", "--")):
        part = meshio.read(arm.out / "vtk" / f"{link}_{k:05d}.vtu")
        x = part.points + part.point_data["displacement"]
        ax.plot(x[:, 0], x[:, 1], style, color=plt.cm.viridis(k / 6), label=f"t = {0.5 * k:g} s" if link == "fore" else None)
ax.plot(0.0, 0.0, "ko")
ax.set_aspect("equal")
ax.set_xlabel("X (m)")
ax.set_ylabel("Y (m)")
ax.legend(fontsize="small")
ax.set_title("upper (solid) and fore (dashed) link, inertial frame")
