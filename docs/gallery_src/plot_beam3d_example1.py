"""
Example 1 on the 3D beam against the planar beam
================================================

``weng1992_ex1.toml`` on two paths: ``--model beam3d``, the geometrically exact beam (:doc:`/guide/beam3d`),
on its isotropic rectangle of ``body.area`` and ``body.inertia`` (4 elements of degree 4), and the
planar beam of Eq. (67). Early in the spin-up the two agree (1e-4 relative at t = 2 s,
``tests/test_beam3d_scene.py``); near the peak the planar beam, whose Green strain keeps the small-rotation
curvature, lies 0.26 % above. Exudyn's geometrically exact beam gives a peak of 0.57384 m, which beam3d
matches within 2e-5 m. The page runs 0-8 s of the scene's 20 s (the peak is at 6.76 s).
"""

import matplotlib.pyplot as plt

import flexdyn

scene = flexdyn.load_scene("weng1992_ex1.toml", overrides=["time.end=8.0", "output.plot=false"])
runs = {model: flexdyn.run(scene, model=model, progress=False) for model in ("beam3d", "beam")}
for run in runs.values():
    print(run)

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6), constrained_layout=True)
for model, run in runs.items():
    top.plot(run.t, run.probes["tip"][:, 1], label=f"--model {model}")
top.axhline(-0.57384, color="k", linewidth=0.6, linestyle=":", label="Exudyn's peak, 0.57384 m")
top.set_ylabel("tip v (m)")
top.legend()
beam3d, beam = runs["beam3d"], runs["beam"]  # the same output times (the scene's)
bottom.plot(beam.t, 1e3 * (beam.probes["tip"][:, 1] - beam3d.probes["tip"][:, 1]))
bottom.set_ylabel("planar - beam3d (mm)")
bottom.set_xlabel("t (s)")
fig.suptitle("Example 1, 0-8 s: the geometrically exact 3D beam and the planar beam")
