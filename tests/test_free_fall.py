"""A free body in uniform gravity falls without deforming (the equivalence principle).

The scene path of the free planar body (``hub.free = true`` with ``loads.gravity``) against the
same run without gravity: the elastic motion and the hub angle are the same, and G falls by
``g t^2 / 2`` more.  (Before this check the beam's own rows counted gravity a second time, and
the tip moved 1.9 m off in 1 s.)
"""

import numpy as np
from test_examples import ROOT

import flexdyn

SCENE = ROOT / "examples" / "free_spinning_beam.toml"


def test_free_body_falls_without_deforming():
    scene = flexdyn.load_scene(SCENE, ["time.end=0.5", "output.plot=false"])
    floating = flexdyn.run(scene, progress=False)
    falling = flexdyn.run(scene.replace("loads.gravity=[0.0, -9.81, 0.0]"), progress=False)
    tip, dropped = floating.probes["tip"], falling.probes["tip"]
    assert np.abs(tip).max() > 1e-5  # the beam vibrates: there is something to compare
    assert np.abs(dropped - tip).max() < 1e-9 * np.abs(tip).max() + 1e-15
    a, b = floating.final_state, falling.final_state
    assert abs(b.q[-3] - a.q[-3]) < 1e-12  # hub angle
    np.testing.assert_allclose(b.q[-2:] - a.q[-2:], [0.0, -9.81 * 0.5 ** 2 / 2], atol=1e-9)
