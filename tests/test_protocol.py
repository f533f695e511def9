"""Every model implements the declared model interface (flexdyn.models.protocol.Model).

Each model is built from a shipped scene (the beam, hub, free beam, solid, reduced and rigid paths of
flexdyn run, the free solid and the two constraint wrappers around scene models) and checked
member by member.  analysis/ and solvers/ use nothing else of a model: an AST walk of their code,
and runs, sweeps and a compare through a model that exposes only the protocol's members.
"""

import ast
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
    Q = np.stack([q, q])  # the histories of a block of steps: each row as the single-state member gives it
    assert np.allclose(model.probe_history(Q), model.probe(q)[None], rtol=1e-12, atol=1e-15)
    assert np.allclose(model.max_displacement_history(Q), model.max_displacement(q), rtol=1e-12, atol=1e-15)
    assert model.first_inadmissible(np.zeros(2), Q) is None and isinstance(model.summary_facts, dict)
    assert (model.frame_motion is model.motion) if label in ("beam", "solid", "reduced") else model.frame_motion is None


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


#: analysis modules that drive one concrete class, not a model through the protocol: the hub's and the
#: rigid body's test drivers (their own histories: torque, energy, momenta), and the reduce command,
#: which builds a ReducedModel and writes its basis.
CONCRETE_DRIVERS = {"drivers.py": "HubBeamModel and RigidBody histories", "reduce.py": "ReducedModel's basis"}
MODEL_NAMES = {"model", "system", "self.model", "self.system"}


def protocol_members(*protocols):
    """The members the protocols declare: their annotations and their methods."""
    return {name for protocol in protocols for cls in protocol.__mro__ if getattr(cls, "_is_protocol", False)
            and cls.__module__ == Model.__module__ for name in (*vars(cls).get("__annotations__", {}), *vars(cls))
            if not name.startswith("_")}


def test_analysis_and_solvers_name_only_protocol_members_on_a_model():
    """An AST walk of analysis/ and solvers/: every attribute read on an object named ``model``,
    ``system``, ``self.model`` or ``self.system`` is a member of the protocol (Model, FrameModel), and
    nothing probes such an object with hasattr or getattr.  Catches code the runs below do not take."""
    allowed = protocol_members(Model, FrameModel)
    root = Path(flexdyn.__file__).parent
    found = []
    for path in sorted([*(root / "analysis").glob("*.py"), *(root / "solvers").glob("*.py")]):
        if path.name in CONCRETE_DRIVERS:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and ast.unparse(node.value) in MODEL_NAMES:
                if node.attr not in allowed:
                    found.append(f"{path.name}:{node.lineno}: {ast.unparse(node)}")
            elif (isinstance(node, ast.Call) and ast.unparse(node.func) in ("hasattr", "getattr") and node.args
                  and ast.unparse(node.args[0]) in MODEL_NAMES):
                found.append(f"{path.name}:{node.lineno}: {ast.unparse(node)}")
    assert found == []


class BeyondProtocol(AssertionError):
    """A member beyond the protocol was asked of a model."""


class ProtocolOnly:
    """A model seen through its protocol only: any other attribute read, or any write, is recorded in
    ``touched`` and raises (an AssertionError, which hasattr and getattr's default do not swallow)."""

    def __init__(self, model, touched):
        allowed = protocol_members(Model, FrameModel) if isinstance(model, FrameModel) else protocol_members(Model)
        object.__setattr__(self, "_seen", (model, allowed, touched))

    def __getattr__(self, name):
        model, allowed, touched = object.__getattribute__(self, "_seen")
        if name not in allowed:
            touched.append(f"{type(model).__name__}.{name}")
            raise BeyondProtocol(f"{type(model).__name__}.{name} is not a protocol member")
        return getattr(model, name)

    def __setattr__(self, name, value):
        model, _, touched = object.__getattribute__(self, "_seen")
        touched.append(f"{type(model).__name__}.{name} = ...")
        raise BeyondProtocol(f"the analysis set {name} on the model")


@pytest.fixture
def touched(monkeypatch):
    """The members beyond the protocol that runs ask of their models (build_model wrapped)."""
    import flexdyn.analysis.modes as modes_module
    import flexdyn.analysis.simulate as simulate_module

    touched = []
    for module in (simulate_module, modes_module):
        build = module.build_model
        monkeypatch.setattr(module, "build_model", lambda *args, build=build: ProtocolOnly(build(*args), touched))
    return touched


SHORT = ["time.end=0.2", "motion.spinup_time=1.0", "output.vtk_every=5", "output.plot=false"]


@pytest.mark.slow
@pytest.mark.parametrize("name, path, overrides", [
    ("weng1992_ex1.toml", "beam", LIGHT + SHORT),
    ("weng1992_ex1.toml", "solid", LIGHT + SHORT),
    ("weng1992_ex1.toml", "reduced", LIGHT + SHORT),
    ("hub_torque_spinup.toml", "beam", ["time.end=0.1", "output.vtk_every=5"]),
    ("free_spinning_beam.toml", "beam", ["time.end=0.1", "output.vtk_every=5"]),
    ("rigid_box_flip.toml", "rigid", ["time.end=0.1", "output.vtk_every=5"]),
])
def test_a_run_asks_nothing_beyond_the_protocol(name, path, overrides, touched, tmp_path):
    """A short run with every output (history, rigid.csv, VTK, summary) on both loops, through a model
    that exposes only the protocol; on the frame models with the stress suite's Jacobi monitor."""
    from flexdyn.analysis.stress import _Jacobi

    scene = flexdyn.load_scene(EXAMPLES / name, overrides=overrides)
    monitor = _Jacobi(scene.replace("motion.kind=\"constant\"")) if path != "rigid" and "weng" in name else None
    for compiled in (True, False):
        result = flexdyn.run(scene, model=path, out=tmp_path / str(compiled), progress=False, compiled=compiled,
                             monitor=monitor)
        assert result.status == "ok", result.summary["message"]
    assert touched == []


@pytest.mark.slow
def test_modes_and_compare_ask_nothing_beyond_the_protocol(touched, tmp_path):
    """A two-speed sweep with mode shapes on the beam and the solid (the sweep's frozen-spin model and a
    fresh model per speed), and a compare, all in this process."""
    from concurrent.futures import ThreadPoolExecutor

    scene = flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml", overrides=LIGHT + SHORT)
    for path in ("beam", "solid"):
        for fresh in (False, True):
            flexdyn.modes(scene, model=path, omegas=[0.0, 2.0], count=3, plot=False, fresh=fresh, shapes=True,
                          out=tmp_path / f"{path}-{fresh}")
    with ThreadPoolExecutor(2) as pool:
        flexdyn.compare(scene, out=tmp_path, progress=False, executor=pool)
    assert touched == []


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
