"""The 3D solid against the beam reduction on the paper's Example 2, same section."""

import numpy as np
import pytest

import flexdyn
from flexdyn.models.solid.mesh import section

EX2 = "examples/weng1992_ex2.toml"


@pytest.mark.slow
def test_example2_solid_equals_beam_on_the_same_section():
    """Pinned-pinned spin-up, 0-8 s (the peak of the midpoint deflection is at 7.6 s).

    The solid (20 hex2, square section) and the beam given the square's area and density
    measured -0.064327 and -0.064350 m: 3.66e-4 apart (bound 5e-4), the size of the shear and
    finite-rotation differences seen on Example 1 (0.26 %).  The beam with Table 1's
    area, whose EA is 3.9 times smaller, sags -0.0994 m: the pinned beam stretches, so EA
    matters here, and the bound would catch a section mismatch.
    """
    scene = flexdyn.load_scene(EX2, overrides=["time.end=8.0", "solid.elements=20", "output.plot=false"])
    depth, width, density = section(scene)
    beam = flexdyn.run(scene.replace(body__area=depth * width, material__density=density), progress=False)
    solid = flexdyn.run(scene, model="solid", progress=False)
    peaks = [r.probes["mid"][:, 1].min() for r in (beam, solid)]
    assert peaks[1] == pytest.approx(peaks[0], rel=5e-4)
    assert np.interp(7.57, solid.t, solid.probes["mid"][:, 1]) == pytest.approx(peaks[1], rel=1e-3)
