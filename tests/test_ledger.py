"""Every scene key, on every model kind, is applied, refused or listed as unused: never dropped.

Generated from the parameter table (flexdyn.scene.PARAMETERS) and the ledger (flexdyn.scene.ledger).
For each kind (the beam with a prescribed spin, a torque-driven hub, a free-floating hub; the solid,
the reduced solid, the rigid body) and each key the model could read, the key is set to another
valid value (with the choice that reads it made: ``hub.kp`` under ``hub.torque = "pd"``), and then

- applied: the built model differs (its coordinate count, initial state, or residual and probes at a
  fixed state and time), or
- refused: SceneError (exit 2) naming the key or the choice it needs, or
- unused: another path's own key, listed in summary.json's ``unused`` (the ledger's `unused`).

The keys that the analysis reads for every model (time, integrator, solver, limits, output, study,
probes) are the analysis's, not the model's, and are left to their own tests.
"""

from fnmatch import fnmatchcase
from pathlib import Path

import numpy as np
import pytest

from flexdyn.errors import SceneError
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.scene import PARAMETERS, ledger, load_scene

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
ANALYSIS = ("title", "time.*", "integrator.*", "solver.*", "limits.*", "output.*", "study.*", "static.*", "probes*",
            "initial.state")  # the run's start (flexdyn.analysis.simulate; tests/test_quiet_start.py)

CASES = {  # kind -> (scene, overrides that keep it small, --model)
    "beam": ("weng1992_ex1.toml", ["beam.modes=3"], "beam"),
    "hub": ("hub_torque_spinup.toml", ["beam.modes=3"], "beam"),
    "free": ("free_spinning_beam.toml", ["beam.modes=3"], "beam"),
    "solid": ("weng1992_ex1.toml", ["solid.elements=2"], "solid"),
    "reduced": ("weng1992_ex1.toml", ["solid.elements=2", "reduced.modes=2"], "reduced"),
    "rigid": ("rigid_box_flip.toml", [], "rigid"),  # without its corner probe, which a change of size moves out
    "beam3d": ("weng1992_ex1.toml", ["beam3d.elements=2", "beam3d.degree=2"], "beam3d"),
}

KEYS = [p.key for p in PARAMETERS if "." in p.key and not any(fnmatchcase(p.key, a) for a in ANALYSIS)]


def tables(folder):
    """CSV files for the keys that name one: two of each, so that a change of file changes the input."""
    files = {
        "spin_a.csv": "t,omega\n0,0\n1,2\n10,3\n", "spin_b.csv": "t,omega\n0,0\n1,1\n10,3\n",
        "base_a.csv": "t,X,Y,Z\n0,0,0,0\n1,0.01,0.02,0\n10,0,0,0\n",
        "base_b.csv": "t,X,Y,Z\n0,0,0,0\n1,0.02,0.01,0\n10,0,0,0\n",
        "torque_a.csv": "t,torque\n0,10\n10,10\n", "torque_b.csv": "t,torque\n0,20\n10,20\n",
    }
    for name, text in files.items():
        (folder / name).write_text(text)
    return {name: f"'{folder / name}'" for name in files}


def toml(value):
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return f"'{value}'"
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(map(toml, value)) + "]"
    return repr(value)


def companions(kind, key, files):
    """Overrides that make the input behind ``key`` take effect on ``kind`` (a slew needs an angle, ...)."""
    extra = {
        "motion.precession_": ["motion.precession_axis=[0.0, 1.0, 0.0]", "motion.precession_rate=0.2"],
        "motion.slew_": ["motion.slew_angle=0.5"],
        "motion.table": [f"motion.table={files['spin_a.csv']}"],
        "base.kind": ["base.amplitude=[0.01, 0.02, 0.0]", "base.frequency=[1.0, 2.0, 0.0]"],
        "base.amplitude": ["base.frequency=[1.0, 2.0, 0.0]"],
        "base.frequency": ["base.amplitude=[0.01, 0.02, 0.0]"],
        "base.table": [f"base.table={files['base_a.csv']}"],
        "hub.torque_table": [f"hub.torque_table={files['torque_a.csv']}"],
        "hub.feedforward": ["motion.kind='spinup'", "motion.omega=2.0"],  # a reference that accelerates
        "initial.shape": ["initial.amplitude=0.01"],
        "reduced.tolerance": ["reduced.modes=0"],  # the tolerance chooses the modes when none are given
        "body.pointing": ["body.root_radius=0.5"],
        "loads.frame": ["loads.tip_force=[0.1, 0.2]"],
    }
    out = [item for start, items in extra.items() if key.startswith(start) for item in items]
    rectangle = ["section.shape='rectangle'", "section.width=0.02", "section.height=0.01"]
    tube = ["section.shape='tube'", "section.outer_diameter=0.1", "section.wall=0.01"]
    i_beam = ["section.shape='I'", "section.width=0.1", "section.height=0.2", "section.flange=0.01", "section.web=0.006"]
    shapes = {"section.shape": [], "section.width": rectangle, "section.height": rectangle,
              "section.outer_diameter": tube, "section.wall": tube, "section.flange": i_beam, "section.web": i_beam}
    if key in shapes:  # a shape with all its dimensions
        out += shapes[key]
    elif key.startswith("section.") and key not in ("section.file", "section.from"):  # all ten numbers (Example 1's)
        out += [f"section.{name}={value}" for name, value in SECTION.items()]
    if kind in ("hub", "free") and key.startswith("motion."):  # the PD law's target: a gain and a spin
        out += ["hub.kp=100.0", "motion.omega=2.0"]
    if key == "hub.torque" and kind != "beam":  # a law that turns the hub
        out += ["hub.kp=100.0", "hub.torque_value=5.0"]
    return out


def selection(kind, key):
    """The choices that read ``key`` on ``kind`` (ledger.conditions), as overrides."""
    return [f"{selector}={toml(values[0])}" for pattern, (selector, values) in ledger.conditions(kind).items()
            if fnmatchcase(key, pattern)]


SECTION = {"ea": 2.8e7, "ga_lag": 9.0e6, "ga_flap": 9.0e6, "gj": 1.0e3, "ei_lag": 14.0, "ei_flap": 14.0, "mass": 1.08,
           "inertia_lag": 1.0e-5, "inertia_flap": 1.0e-5, "inertia_polar": 2.0e-5}

SPECIAL = {  # key -> the changed value (TOML), where the generic rule below does not give one
    "material.shear": "2.6e10", "material.poisson": "0.3", "terms.drop": "['coriolis']", "solid.fix": "['tip:x']",
    "loads.traction": "{tip = [0.0, 1000.0, 0.0]}", "solid.mesh": f"'{ROOT / 'meshes' / 'ex1_beam_hex.msh'}'",
    "reduced.file": "'missing.reduced.npz'", "reduced.tolerance": "1e-6", "motion.table": "spin_b.csv", "base.table": "base_b.csv",
    "hub.torque_table": "torque_b.csv", "base.kind": "'harmonic'", "initial.shape": "'cantilever'",
    "body.reference_line": "[[0.0, 0.0, 0.0, 0.0], [10.0, 0.0, 0.0, 10.0]]",  # Example 1's line, twisted
    "damping.ratios": "[0.05]",
    "reduced.solver": "'iterative'",  # auto is direct on a small mesh: the other path, whose basis differs at round-off
    "section.file": f"'{ROOT / 'blades' / 'NRELOffshrBsline5MW_Blade.dat'}'",  # an ElastoDyn blade on 10 m
    "section.tension_centre": "[0.0, 0.01]", "section.shear_centre": "[0.01, 0.0]", "section.mass_centre": "[0.01, 0.02]", "section.shape": "'rectangle'",
}


def changed(param, current, files):
    """Another valid value of ``param`` (TOML), from its current value."""
    if param.key in SPECIAL:
        value = SPECIAL[param.key]
        return files.get(value, value)
    if param.key == "hub.torque":
        return "'constant'" if current == "pd" else "'pd'"
    if param.choices and param.type == "str":
        return toml(next(c for c in param.choices if c != current))
    if param.type == "bool":
        return toml(not current)
    if param.type == "int":
        return toml(current + 1)
    if param.type in ("float", "number or span table"):
        value = 1.05 * current if current else 0.5
        return toml(value if param.check is None or param.check(value) else 0.95 * current)
    if param.type == "list of float":
        return toml([0.0, 1.0, 0.0] if current is None else [x + 0.1 for x in current])
    raise AssertionError(f"no changed value for {param.key}")


def fingerprint(scene, model):
    """The built model's coordinate count, initial state, residual and probes at a fixed state and time."""
    system = build_model(scene, model, build_motion(scene))
    q0, v0 = system.initial_state(scene.initial.shape, scene.initial.amplitude)
    rng = np.random.default_rng(0)
    q, v, a = q0 + 1e-3 * rng.standard_normal(q0.size), v0 + 1e-2 * rng.standard_normal(q0.size), \
        1e-1 * rng.standard_normal(q0.size)
    return system.ndof, np.concatenate([q0, v0, system.residual(0.3, q, v, a), np.ravel(system.probe(q))])


def same(a, b):
    return a[0] == b[0] and np.array_equal(a[1], b[1])


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """The tables, and the rigid box's scene without its probe at a corner (the default tip probe)."""
    folder = tmp_path_factory.mktemp("ledger")
    text = (EXAMPLES / "rigid_box_flip.toml").read_text()
    (folder / "rigid_box_flip.toml").write_text(text[:text.index("[probes.far_corner]")])
    return folder


@pytest.fixture(scope="module")
def files(folder):
    return tables(folder)


def scene_path(name, folder):
    return folder / name if (folder / name).is_file() else EXAMPLES / name


def test_the_cases_are_the_kinds(folder):
    assert {kind: ledger.kind_of(load_scene(scene_path(name, folder), small), model)
            for kind, (name, small, model) in CASES.items()} == {kind: kind for kind in CASES}


@pytest.mark.slow  # 427 cases of 0.01-0.5 s each: 70 s on 2 shared cores
@pytest.mark.parametrize("key", KEYS)
@pytest.mark.parametrize("kind", list(CASES))
def test_every_key_is_applied_refused_or_unused(kind, key, folder, files):
    name, small, model = CASES[kind]
    path = scene_path(name, folder)
    entry = ledger.KINDS[kind]
    param = {p.key: p for p in PARAMETERS}[key]
    context = [*selection(kind, key), *companions(kind, key, files)] if entry.reads_key(key) else []
    try:
        before = load_scene(path, small + context)
        value = changed(param, before.value(key), files)
        after = load_scene(path, small + context + [f"{key}={value}"])
        new = fingerprint(after, model)
    except SceneError as error:  # refused: naming the key, the choice it needs, or a key the new choice leaves
        assert error.key == key or any(c.startswith(f"{error.key}=") for c in context) \
            or "not read by" in error.message, str(error)
        return
    if key in ledger.unused(after, model):
        assert not entry.reads_key(key), f"{key} is read by {kind} but listed unused"
        return
    assert not same(new, fingerprint(before, model)), f"{key} = {value} was dropped by {kind}"
