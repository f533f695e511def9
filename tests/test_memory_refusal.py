"""A direct factorization that will not fit in memory is refused before it starts (flexdyn.solvers.linear).

PARDISO's analysis (phase 11) reports the peak memory of the factorization to come
(iparm(15)-(17)); the run refuses it when that exceeds what /proc/meminfo says is available.
The tests fake a small machine by replacing :func:`flexdyn.solvers.linear.available_memory`.
SuperLU gives no estimate, and is never refused.
"""

import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.cli import main
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.solvers import linear

pytest.importorskip("pypardiso")

EX1 = "examples/weng1992_ex1.toml"
STEP = 0.01


@pytest.fixture(scope="module")
def tangent():
    """Example 1's solid (20 Hex2, 1092 unknowns): the tangent of a 10 ms Newmark step at rest."""
    scene = flexdyn.load_scene(EX1, overrides=['solid.clamp="full"'])
    model = build_model(scene, "solid", build_motion(scene))
    z = np.zeros(model.ndof)
    return model.evaluate(1.0, z, z, z, STEP * STEP / 4, STEP / 2, 1.0)[1]


def _solves(A, x, b):
    """A normwise backward error at round-off: ``|A x - b| <= 1e-13 (|A| |x| + |b|)`` (max-norms)."""
    norm = abs(A).sum(axis=1).max()
    return np.abs(A @ x - b).max() <= 1e-13 * (norm * np.abs(x).max() + np.abs(b).max())


MEASURE = """
import numpy as np, flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.solvers import linear

def rss():
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) * 1024 for line in status if line.startswith("VmRSS"))

scene = flexdyn.load_scene("examples/weng1992_ex1.toml", overrides=['solid.clamp="full"', "solid.elements=40",
                                                                     "solid.section_elements=2"])
model = build_model(scene, "solid", build_motion(scene))
z = np.zeros(model.ndof)
J = model.evaluate(1.0, z, z, z, 2.5e-5, 5e-3, 1.0)[1]
warm = linear.Pardiso()  # MKL loads its kernels at a first factorization: not the factors' memory
warm.factorize(J[:600, :600].tocsr())
del warm
solver, before = linear.Pardiso(), rss()
solver.factorize(J)
print(solver.estimate, rss() - before)
"""


def test_the_analysis_estimate_is_the_memory_a_factorization_takes():
    """Example 1's solid on 40 x 2 x 2 Hex2 (6,000 unknowns), in a fresh process after a warm-up
    factorization (MKL loads its kernels at the first one): the resident memory the kept factors add is
    of the estimate's size, which is what a refusal of a factorization that will not fit needs (the
    estimate is a peak: it includes the analysis's and the factorization's passing work space, which the
    allocator returns or keeps as it likes).  Measured 0.47, 0.74 and 1.06 of it in three environments
    (CI's fresh clone alone, a developer's venv, CI's clone beside another test run); the bounds hold
    the order of magnitude."""
    import subprocess

    done = subprocess.run([sys.executable, "-c", MEASURE], capture_output=True, text=True, check=True,
                          cwd=Path(__file__).parent.parent, env={**os.environ, "PYTHONPATH": "."})
    estimate, grown = (int(x) for x in done.stdout.split())
    assert 0.3 < grown / estimate < 1.5


def test_the_available_memory_is_read_from_meminfo():
    with open("/proc/meminfo") as meminfo:
        total = next(int(line.split()[1]) * 1024 for line in meminfo if line.startswith("MemTotal:"))
    assert 0 < linear.available_memory() <= total


@pytest.mark.parametrize("backend", [linear.Pardiso, linear.SymmetricPart])
def test_a_factorization_above_the_available_memory_is_refused(tangent, backend, monkeypatch):
    """A machine with 1 kB available: refused, with the way out named; SuperLU, with no estimate, runs."""
    monkeypatch.setattr(linear, "available_memory", lambda: 1024)
    with pytest.raises(linear.WillNotFit, match=r'solver.linear = "gmres-sections".*--model reduced'):
        backend().factorize(tangent)
    r = np.ones(tangent.shape[0])
    assert _solves(tangent, linear.SuperLU().factorize(tangent).solve(r), r)


def test_a_factorization_that_fits_is_not_refused(tangent, monkeypatch):
    """Available memory just above the estimate: the factorization runs and solves."""
    need = linear.Pardiso().factorize(tangent).estimate
    monkeypatch.setattr(linear, "available_memory", lambda: need + 1)
    r = np.ones(tangent.shape[0])
    assert _solves(tangent, linear.Pardiso().factorize(tangent).solve(r), r)


def test_a_run_is_refused_with_exit_3_and_its_summary_says_why(tmp_path, monkeypatch, capsys):
    """flexdyn run on the solid with solver.linear = "pardiso" on a machine with 1 MB available: exit 3
    (a solver failure: the scene is valid, the machine too small for it now), the message on one line,
    and summary.json failed with the same message at t = 0."""
    monkeypatch.setattr(linear, "available_memory", lambda: 1 << 20)
    out = tmp_path / "run"
    code = main(["run", EX1, "--model", "solid", "--out", str(out), "--quiet", "--set", 'solver.linear="pardiso"',
                 "--set", "time.end=0.05", "--set", "output.plot=false"])
    assert code == 3
    err = capsys.readouterr().err.strip()
    assert "refused before it starts" in err and "gmres-sections" in err and "--model reduced" in err
    assert len(err.splitlines()) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["steps"] == 0 and "needs" in summary["message"]
