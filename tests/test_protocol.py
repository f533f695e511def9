"""Every model implements the declared model interface (flexdyn.models.protocol.Model).

Each model is built from a shipped scene (the beam, hub, free beam, solid, reduced and rigid paths of
flexdyn run, the free solid and the two constraint wrappers around scene models) and checked
member by member; the run and the integrator use nothing else of a model (no hasattr probes).
"""

from pathlib import Path

import numpy as np
import pytest
from test_examples import ROOT

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.kinematics.motion import NoMotion
from flexdyn.models.constraints import KnifeEdge, PrescribedCoordinates, VelocityConstraints
from flexdyn.models.protocol import COORDINATE_KINDS, FRAME_TERMS, FrameModel, Model
from flexdyn.models.registry import build_model
from flexdyn.models.solid import SolidModel
from flexdyn.models.solid.free import FreeSolidModel

EXAMPLES = ROOT / "examples"
LIGHT = ["solid.elements=2", "beam.modes=4"]


def scene_model(name, path):
    scene = flexdyn.load_scene(EXAMPLES / name, overrides=LIGHT if "weng" in name else [])
    return build_model(scene, path, build_motion(scene))


def models():
    """(label, model) of every kind, each from a shipped scene."""
    ex1 = flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml", overrides=LIGHT)
    hub = scene_model("hub_torque_spinup.toml", "beam")
    free = scene_model("free_spinning_beam.toml", "beam")
    yield "beam", scene_model("weng1992_ex1.toml", "beam")
    yield "hub", hub
    yield "free beam", free
    yield "solid", scene_model("weng1992_ex1.toml", "solid")
    yield "reduced", scene_model("weng1992_ex1.toml", "reduced")
    yield "beam3d", scene_model("weng1992_ex1.toml", "beam3d")
    yield "free solid", FreeSolidModel(SolidModel.from_scene(ex1.replace('supports.tip="free"'), NoMotion(),
                                                             frame_terms=FRAME_TERMS))
    yield "rigid", scene_model("rigid_box_flip.toml", "rigid")
    yield "prescribed", PrescribedCoordinates(hub, {-1: build_motion(ex1)})
    yield "velocity constraints", VelocityConstraints(free, KnifeEdge(free.ndof))


MODELS = dict(models())


@pytest.mark.parametrize("label", MODELS)
def test_each_model_implements_the_protocol(label):
    model = MODELS[label]
    assert isinstance(model, Model)
    n = model.ndof
    assert len(model.coordinate_kinds) == n and set(model.coordinate_kinds) <= set(COORDINATE_KINDS)
    assert model.coordinate_scales.shape == (n,) and np.all(model.coordinate_scales > 0)
    assert all(isinstance(t, str) for t in model.terms) and model.size > 0
    q, v = model.initial_state()
    assert q.shape == v.shape == (n,)
    r, J = model.evaluate(0.0, q, v, np.zeros(n), 1e-4, 1e-2, 1.0)
    assert r.shape == (n,) and J.shape == (n, n)
    assert model.probe(q).shape == (len(model.probe_names), 3)
    assert model.max_displacement(q) >= 0.0 and model.check_state(0.0, q) is None
    points, cells = model.vtk_geometry()
    point_data, _ = model.vtk_fields(q, v)
    assert points.shape[1] == 3 and len(cells) > 0 and point_data["displacement"].shape == (len(points), 3)
    assert len(model.rigid_history(0.0, q, v)) == len(model.rigid_columns)
    assert model.accept is not None


def test_angles_and_multipliers_have_their_own_scales():
    """A hub angle counts ``1/reach`` rad (reach 10 m: Example 1's beam), a rotation vector ``1/size``."""
    hub, rigid = MODELS["hub"], MODELS["rigid"]
    assert hub.coordinate_kinds[-1] == "angle" and hub.coordinate_scales[-1] == pytest.approx(0.1)
    assert rigid.coordinate_kinds[-3:] == ("angle",) * 3
    assert rigid.coordinate_scales[-1] == pytest.approx(1.0 / rigid.size)
    assert MODELS["velocity constraints"].coordinate_kinds[-1] == "multiplier"


@pytest.mark.parametrize("label", ["beam", "solid", "reduced"])
def test_frame_models_evaluate_in_a_given_frame(label):
    model = MODELS[label]
    assert isinstance(model, FrameModel)
    q, v = model.initial_state()
    a = np.zeros(model.ndof)
    r1, _ = model.evaluate(3.0, q, v, a, 1e-4, 1e-2, 1.0)
    r2, _ = model.evaluate_in_frame(model.motion.frame(3.0), q, v, a, 1e-4, 1e-2, 1.0)
    assert np.abs(r1 - r2).max() <= 1e-12 * max(np.abs(r1).max(), 1.0)


@pytest.mark.parametrize("label", ["beam", "hub", "free beam", "solid", "prescribed", "velocity constraints"])
def test_tangent_false_returns_no_tangent_and_the_same_residual(label):
    model = MODELS[label]
    q, v = model.initial_state()
    a = np.full(model.ndof, 0.01)
    r1, J = model.evaluate(2.0, q, v, a, 1e-4, 1e-2, 1.0)
    r2, none = model.evaluate(2.0, q, v, a, 1e-4, 1e-2, 1.0, tangent=False)
    assert J is not None and none is None
    assert np.array_equal(r1, r2)


def test_the_run_and_the_integrator_probe_no_model():
    for module in ("analysis/simulate.py", "solvers/integrator.py"):
        text = (Path(flexdyn.__file__).parent / module).read_text()
        assert "hasattr(" not in text and "getattr(" not in text, module


def test_a_dense_model_reuses_a_kept_factorization_when_it_returns_no_tangent():
    """The beam returns no tangent for ``tangent=False``: with ``reuse_tangent`` the integrator solves
    with its kept factorization (modified Newton) and reaches the full-Newton solution to the
    tolerance's order (1e-10 m asked; measured 4e-12 m over 2 s) with fewer factorizations."""
    from flexdyn.solvers.integrator import Scheme, StepStats, integrate

    model = MODELS["beam"]
    q0, v0 = model.initial_state("cantilever", 0.1)
    runs = []
    for reuse in (False, True):
        stats = StepStats()
        *_, last = integrate(model, Scheme.newmark(), q0, v0, 0.0, 2.0, 0.01, stats=stats, reuse_tangent=reuse)
        runs.append((last.q, stats.factorizations, stats.newton_iterations))
    (full, f_full, _), (kept, f_kept, _) = runs
    assert np.abs(kept - full).max() < 1e-9
    assert f_kept < f_full / 2
