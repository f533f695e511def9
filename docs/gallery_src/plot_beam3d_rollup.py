"""
The 3D beam rolled up into a circle
===================================

``--model beam3d`` is the geometrically exact (Simo-Reissner) beam (:doc:`/guide/beam3d`): its sections
turn by finite rotations, so a cantilever under a tip moment ``M = 2 pi EI / L`` rolls up into a full
circle of radius ``L / 2 pi``, the tip back at the root, turned by a full turn (Simo & Vu-Quoc 1986;
BeamDyn's ``bd_isotropic_rollup``). ``flexdyn static`` (here its Python form,
``flexdyn.analysis.static.static``) finds the equilibrium in load steps, each solved by Newton from the
last. The page draws the equilibria at a quarter, a half, three quarters and the whole moment, on 4
elements of degree 4, against the closed form's arcs of radius ``EI / M``. The scene is the one of
``tests/test_static.py`` (L = 10 m, EI = 100 N m^2), with probes every 0.25 m to draw the line.
"""

import matplotlib.pyplot as plt
import numpy as np

import flexdyn
from flexdyn.analysis.static import static

L, EI = 10.0, 100.0
FULL = 2.0 * np.pi * EI / L  # the moment that closes the circle (N m)
S = np.linspace(0.25, L, 40)
SCENE = {
    "title": "roll-up (Simo & Vu-Quoc 1986)",
    "material": {"density": 1.0, "young": 1.0e4, "shear": 1.0e4},
    "body": {"length": L, "area": 1.0, "inertia": 0.01},
    "section": {"ea": 1e4, "ga_lag": 1e4, "ga_flap": 1e4, "gj": 200.0, "ei_lag": EI, "ei_flap": EI, "mass": 1.0,
                "inertia_lag": 0.01, "inertia_flap": 0.01, "inertia_polar": 0.02},
    "motion": {"kind": "none"},
    "time": {"end": 1.0, "step": 0.1},  # a dict scene asks for [time]; a static solve does not read it
    "probes": {f"p{k}": {"s": float(s)} for k, s in enumerate(S)},
}

fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
for fraction in (0.25, 0.5, 0.75, 1.0):
    moment = fraction * FULL
    scene = flexdyn.scene_from_dict({**SCENE, "loads": {"tip_moment": [0.0, -moment, 0.0]}})
    result = static(scene, model="beam3d", steps=max(1, int(round(10 * fraction))))
    u = np.array([result.probes[f"p{k}"] for k in range(len(S))]).reshape(len(S), 3)
    x, z = np.concatenate([[0.0], S + u[:, 0]]), np.concatenate([[0.0], u[:, 2]])
    ax.plot(x, z, "o", markersize=3, label=f"beam3d, M = {fraction:g} x 2 pi EI / L")
    radius, angle = EI / moment, np.linspace(0.0, moment * L / EI, 200)
    ax.plot(radius * np.sin(angle), radius * (1.0 - np.cos(angle)), "k-", linewidth=0.8)
    tip = u[-1]
    print(f"M = {fraction:4.2f} x 2 pi EI / L: tip at x = {L + tip[0]:+.6f} m, z = {tip[2]:+.6f} m; "
          f"closed form x = {radius * np.sin(moment * L / EI):+.6f} m, z = {radius * (1 - np.cos(moment * L / EI)):+.6f} m")
ax.plot([], [], "k-", linewidth=0.8, label="closed form: arcs of radius EI / M")
ax.set_aspect("equal")
ax.set_xlabel("x (m)")
ax.set_ylabel("z (m)")
ax.legend(loc="upper right", fontsize=8)
ax.set_title("A cantilever rolled up by a tip moment (flexdyn static, --model beam3d)")
