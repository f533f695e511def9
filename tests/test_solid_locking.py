"""Near-incompressible material on the solid path: the locking warning and its remedy.

Static tip deflection of the Example 1 cantilever (10 hex2 elements, sliding clamp) under a
1 N tip load against Euler-Bernoulli, F L^3 / (3 E I) (shear adds 5e-5 of it): fully
integrated, the error grows from 0.4 % at nu = 0.3 to 2.6 % at nu = 0.49 and 5.9 % at
nu = 0.499 (volumetric locking); with solid.volumetric = "reduced" (selective reduced
integration) it is 1.2 % and 1.5 %, and on 20 elements 0.37 % (0.48 % fully integrated).
"""

import warnings
from pathlib import Path

import pytest

import flexdyn
from flexdyn.solvers.equilibrium import static_equilibrium
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")
E, I, L = 7.0e10, 2.0e-7, 10.0


def _tip_deflection_error(poisson, volumetric, elements=10):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = flexdyn.load_scene(EX1, overrides=["motion.kind=none", "loads.tip_force=[0.0, 1.0]",
                                                   f"solid.elements={elements}", f"solid.volumetric={volumetric}"],
                                   material__shear=None, material__poisson=poisson)
        system = build_model(scene, "solid", build_motion(scene))
    q = static_equilibrium(system, 0.0, None, 1e-12, 30)
    v = system.probe(q)[0, 1]
    return 1.0 - v / (L**3 / (3 * E * I)), [str(w.message) for w in caught], system


def test_near_incompressible_warns_and_the_reduced_rule_removes_the_locking():
    full, warned, system = _tip_deflection_error(0.49, "full")
    assert any("near-incompressible" in w and 'solid.volumetric = "reduced"' in w for w in warned)
    assert system.warnings == warned
    reduced, warned, _ = _tip_deflection_error(0.49, "reduced")
    assert not warned
    assert full > 0.02 and reduced < 0.5 * full and reduced < 0.015  # measured 2.6 %, 1.2 %
    full3, _, _ = _tip_deflection_error(0.499, "full")
    reduced3, _, _ = _tip_deflection_error(0.499, "reduced")
    assert full3 > 2 * full and reduced3 < 0.3 * full3  # measured 5.9 %, 1.5 %: locking grows with lambda
    normal_full, warned, _ = _tip_deflection_error(0.3, "full")
    normal_reduced, _, _ = _tip_deflection_error(0.3, "reduced")
    assert not warned and abs(normal_full - normal_reduced) < 5e-4 and normal_full < 0.005  # no harm
    fine, _, _ = _tip_deflection_error(0.49, "reduced", elements=20)
    assert 0 < fine < 0.005  # converging to the closed form (measured 0.37 %)


def test_run_summary_carries_the_warning(tmp_path):
    scene = flexdyn.load_scene(EX1, overrides=["time.end=0.02", "solid.elements=2", "output.plot=false"],
                               material__shear=None, material__poisson=0.49)
    with pytest.warns(UserWarning, match="near-incompressible"):
        result = flexdyn.run(scene, model="solid")
    assert result.status == "ok"
    assert "warning: near-incompressible" in result.summary["message"]
    assert any("lambda/mu = 49" in w for w in result.summary["warnings"])
