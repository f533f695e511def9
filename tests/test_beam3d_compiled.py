"""The 3D beam on the compiled time loop (flexdyn.models.beam3d.kernels, flexdyn.solvers.compiled) against
the Python loop, the readable oracle (itself verified in test_beam3d.py and test_beam3d_scene.py).

Both loops evaluate the same compiled kernels and turn the sections by the same accept after each step,
and stop Newton by the one rule (flexdyn.solvers.newton.stop).  Up to ``linalg.SMALL`` unknowns both solve
with the same compiled LU: the histories agree to round-off, with the same counts.  Above it the Python
loop factors with LAPACK, whose last bits differ: the noise-level last corrections then end some steps
one iteration sooner or later, and the histories agree to the stop tolerance's accumulation.
"""

from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.models.beam3d import kernels
from flexdyn.solvers import linalg

from helpers import assert_same_runs, on_both_loops

pytestmark = pytest.mark.skipif(not kernels.available, reason="numba is not installed")

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")


def both(overrides):
    scene = flexdyn.load_scene(EX1, overrides=["output.plot=false", *overrides])
    return on_both_loops(scene, model="beam3d")


def test_example1_both_loops_same_history():
    """Example 1's spin-up on 2 elements of degree 4 (48 unknowns, the compiled LU on both loops), 0-8 s
    (through the peak of tip v): the same counts and the tip history to 1e-12 m."""
    compiled, python = both(["beam3d.elements=2", "time.end=8.0"])
    assert compiled.summary["dofs"] <= linalg.SMALL
    assert compiled.summary["status"] == "ok" and compiled.summary["steps"] == 1000
    assert_same_runs(compiled, python, 1e-12)


def test_frame_loads_gravity_and_dead_loads_same_history():
    """The base translation, gravity and dead (inertial) tip force and moment, all turning into the body
    frame with the attitude, in a spin about a tilted axis (out-of-plane motion): the same counts and
    history to 1e-12 m."""
    compiled, python = both(["beam3d.elements=2", "time.end=1.0", 'motion.kind="constant"', "motion.omega=2.0",
                             "motion.axis=[0.0, 0.3, 1.0]", "motion.base_acceleration=[0.5, -0.2, 1.0]",
                             "loads.gravity=[0.0, 0.0, -9.81]", 'loads.frame="inertial"',
                             "loads.tip_force=[1.0, -2.0, 3.0]", "loads.tip_moment=[0.5, 0.2, -0.4]"])
    assert {"gravity", "base_translation", "applied_load"} <= set(compiled.summary["terms"])
    assert_same_runs(compiled, python, 1e-12)


def test_above_the_small_lu_the_histories_agree_to_the_stop_tolerance():
    """4 elements of degree 4 (96 unknowns: LAPACK on the Python loop), 0-8 s: the tip history within
    1e-9 m (measured 4.4e-11 m; 2.8e-9 m over 0-20 s, the Newton tolerance 1e-10 m per step accumulating)
    and the Newton iterations within 10 % (measured 2778 and 2779; 6665 and 6610 over 0-20 s)."""
    compiled, python = both(["time.end=8.0"])
    assert compiled.summary["loop"] == "compiled" and python.summary["loop"].startswith("python")
    assert compiled.summary["steps"] == python.summary["steps"] == 1000
    assert np.abs(compiled.probes["tip"] - python.probes["tip"]).max() < 1e-9
    its = compiled.summary["newton_iterations"], python.summary["newton_iterations"]
    assert abs(its[0] - its[1]) < 0.1 * its[1]


def test_a_run_that_stops_inside_a_compiled_call_counts_as_the_python_loop():
    """The divergence bound passed at a step inside a compiled call (256 steps): the run keeps the steps up to it,
    with the Python loop's counts (steps, Newton iterations, factorizations) and tip history to 1e-12 m."""
    compiled, python = both(["beam3d.elements=2", "time.end=8.0", "limits.max_displacement=0.05"])
    assert compiled.summary["status"] == "diverged" and 1 < compiled.summary["steps"] < 256
    assert_same_runs(compiled, python, 1e-12)


def test_motions_without_a_compiled_form_say_why(tmp_path):
    """A tabulated spin steps on the Python loop, and the summary says why."""
    table = tmp_path / "spin.csv"
    table.write_text("t,omega\n0,0\n1,1\n2,1\n")
    scene = flexdyn.load_scene(EX1, overrides=["output.plot=false", "time.end=0.05", 'motion.kind="table"',
                                               f'motion.table="{table}"'])
    assert "TabulatedSpin has no compiled form" in flexdyn.run(scene, model="beam3d", progress=False).summary["loop"]


def test_histories_of_a_block_are_those_of_each_row():
    """probe_history and max_displacement_history (the recorder's calls on a block of steps) equal probe and
    max_displacement row by row, on a probe inside an element."""
    from flexdyn.kinematics.motion import SpinUp
    from flexdyn.models.beam3d import Beam3DModel

    scene = flexdyn.load_scene(EX1, overrides=["beam3d.elements=3", "probes.mid.s=4.3"])
    model = Beam3DModel.from_scene(scene, SpinUp(6.0, 15.0))
    Q = np.random.default_rng(1).normal(size=(7, model.ndof))
    assert np.array_equal(model.probe_history(Q), np.stack([model.probe(q) for q in Q]))
    assert np.array_equal(model.max_displacement_history(Q), [model.max_displacement(q) for q in Q])


def test_each_recorded_step_reads_its_own_attitudes(tmp_path):
    """The outputs that read the sections' attitudes (sections.csv's section forces, the VTK frames' rotation
    field) on the compiled loop, which steps many steps per call and keeps each step's attitudes for its outputs
    (flexdyn.solvers.blocks), equal the Python loop's at every recorded step: Example 1 on 2 elements, 0-0.6 s
    (75 steps, one compiled call), a frame every 10 steps (each section force to 1e-9 of its column's largest,
    measured at round-off)."""
    import meshio

    scene = flexdyn.load_scene(EX1, overrides=["output.plot=false", "time.end=0.6", "beam3d.elements=2",
                                               "output.vtk_every=10"])
    runs = {loop: flexdyn.run(scene, model="beam3d", progress=False, out=tmp_path / loop, compiled=loop == "compiled")
            for loop in ("compiled", "python")}
    assert runs["compiled"].summary["loop"] == "compiled" and runs["python"].summary["loop"].startswith("python")
    tables = {loop: np.loadtxt(tmp_path / loop / "sections.csv", delimiter=",", skiprows=1) for loop in runs}
    scale = np.abs(tables["python"]).max(axis=0)
    assert len(tables["compiled"]) == len(tables["python"]) == 76
    assert np.all(np.abs(tables["compiled"] - tables["python"]) <= 1e-9 * np.maximum(scale, 1e-300))
    frames = sorted(p.name for p in (tmp_path / "python" / "vtk").glob("*.vtu"))
    assert len(frames) >= 8 and frames == sorted(p.name for p in (tmp_path / "compiled" / "vtk").glob("*.vtu"))
    for name in frames[1:]:
        rotation = {loop: meshio.read(tmp_path / loop / "vtk" / name).point_data["rotation"] for loop in runs}
        assert np.abs(rotation["compiled"] - rotation["python"]).max() <= 1e-9 * np.abs(rotation["python"]).max()
