"""
The NREL 5MW blade from its BeamDyn file
========================================

``examples/nrel5mw_blade.toml`` reads the NREL 5MW reference blade (Jonkman et al. 2009) from OpenFAST's
BeamDyn blade file (``blades/NRELOffshrBsline5MW_BeamDyn_Blade.dat``, r-test, Apache-2.0): 49 stations, each
a 6x6 stiffness and a 6x6 mass matrix, with the pretwist of BeamDyn's key points as ``body.reference_line``
(:doc:`/guide/beam3d`). The page computes the first modes at rest and at the rated 12.1 rpm with ``--model
beam3d`` (3 elements of degree 6 with 12 Gauss points each: the first six frequencies within 3e-3 of 16
elements of degree 6's), each classified by its kinetic energy, and draws the section's
distributions. The BeamDyn file's mass is ElastoDyn's ``BMassDen`` without ``AdjBlMs = 1.04536``, and it has
the blade's finite shear stiffness, rotary inertia and torsion (GJ), which the ElastoDyn deck has not: at rest
its first flap mode is 0.6850 Hz against the deck's 0.6776 Hz (``plot_nrel5mw_blade_elastodyn.py``), and its
first torsion mode 5.56 Hz.
"""

import matplotlib.pyplot as plt
import numpy as np

import flexdyn
from flexdyn.models.beam3d import BeamSection

scene = flexdyn.load_scene("nrel5mw_blade.toml", needs_time=False)
result = flexdyn.modes(scene, model="beam3d", omegas=[0.0, 12.1 * np.pi / 30], count=6, plot=False, progress=False)
for row, rpm in enumerate((0.0, 12.1)):
    print(f"{rpm:4.1f} rpm: " + ", ".join(f"{w / (2 * np.pi):.4f} Hz {k}" for w, k in
                                          zip(result.frequencies[row], result.kinds[row])))

section = BeamSection.from_scene(scene, scene.body.length)
s = section.stations
fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
for index, label in ((4, "EI flap"), (5, "EI lag"), (3, "GJ")):
    top.semilogy(s, section.stiffness[:, index, index], label=label)
top.set_ylabel("N m^2")
top.legend(fontsize=8)
top.set_title("NREL 5MW blade, BeamDyn sections: " + "; ".join(
    f"{w / (2 * np.pi):.3f} Hz {k}" for w, k in zip(result.frequencies[1, :3], result.kinds[1, :3])) + " at 12.1 rpm",
    fontsize="medium")
bottom.plot(s, section.mass, label="mass (kg/m)")
bottom.set_xlabel("s (m from the root)")
bottom.legend(fontsize=8)
