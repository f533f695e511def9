"""
The NREL 5MW blade from its ElastoDyn deck, against pybmodes
============================================================

``examples/nrel5mw_blade_elastodyn.toml`` reads the NREL 5MW blade's ElastoDyn file
(``blades/NRELOffshrBsline5MW_Blade.dat``, OpenFAST r-test as pybmodes ships it): flap and edge stiffness,
mass (with ``AdjBlMs``) and structural twist at 49 stations; EA, GA and GJ are rigid, as ElastoDyn has them
(:doc:`/guide/beam3d`). The page computes the first six modes at rest and at the rated 12.1 rpm with
``--model beam3d`` and, when pybmodes is installed, pybmodes' modes of the same file side by side (its 193-node
mesh, the twist kept). ``tests/test_beam3d_sections.py`` holds the two within 8e-4 over ten modes;
``benchmarks/bench_nrel5mw_campbell.py`` sweeps both over 0-15 rpm and draws the Campbell diagram.
"""

from pathlib import Path
import warnings

import numpy as np

import flexdyn

RPM = (0.0, 12.1)
scene = flexdyn.load_scene("nrel5mw_blade_elastodyn.toml", needs_time=False)
ours = flexdyn.modes(scene, model="beam3d", omegas=np.array(RPM) * np.pi / 30, count=6, progress=False)
theirs = None
try:
    import pybmodes
    from pybmodes.models import RotatingBlade

    deck = Path(pybmodes.__file__).parent / "_examples" / "reference_decks" / "nrel5mw_land"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        blade = RotatingBlade.from_elastodyn(deck / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat",
                                             elastodyn_compatible=False).refine_mesh(193)
        theirs = []
        for rpm in RPM:
            blade._bmi.rot_rpm = rpm
            theirs.append(blade.run(n_modes=6, check_model=False).frequencies)
except ImportError:
    pass
for row, rpm in enumerate(RPM):
    print(f"{rpm:4.1f} rpm   flexdyn beam3d (Hz)   " + ("pybmodes (Hz)   ratio" if theirs else ""))
    for k in range(6):
        f = ours.frequencies[row, k] / (2 * np.pi)
        other = f"   {theirs[row][k]:10.4f}   {f / theirs[row][k]:.5f}" if theirs else ""
        print(f"  mode {k + 1} {ours.kinds[row, k]:>5}   {f:10.4f}{other}")
ours.plot()
