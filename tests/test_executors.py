"""The executor seam (flexdyn.analysis.executors): jobs in worker processes give what they give in
this process, bit for bit; workers run one BLAS thread; a dead worker is a clear solver error."""

import os
import signal

import numpy as np
import pytest

import flexdyn
from flexdyn.analysis.compare import compare
from flexdyn.analysis.executors import InProcessExecutor, local_executor, run_jobs
from flexdyn.analysis.modes import modes
from flexdyn.analysis.stress import stress
from flexdyn.analysis.study import study
from flexdyn.errors import SceneError, SolverError

from test_examples import ROOT

EX1, EX3 = ROOT / "examples" / "weng1992_ex1.toml", ROOT / "examples" / "weng1992_ex3.toml"


def _thread_counts(_):
    """The BLAS/OpenMP libraries loaded in the worker and their thread counts."""
    from threadpoolctl import threadpool_info

    return {info["filepath"]: info["num_threads"] for info in threadpool_info()}


def test_local_workers_run_one_blas_thread():
    """threadpoolctl.threadpool_info() inside each local worker: every loaded BLAS/OpenMP library at
    one thread (this process's OpenBLAS has as many as the cores unless the environment says less)."""
    pytest.importorskip("threadpoolctl")
    with local_executor(2) as pool:
        counts = run_jobs(pool, _thread_counts, [0, 1, 2, 3], progress=False)
    assert all(counts) and all(n == 1 for job in counts for n in job.values()), counts


def _without_times(rows):
    return [{k: v for k, v in row.items() if k != "wall_s"} for row in rows]


def test_study_on_workers_equals_the_study_in_this_process():
    """Example 1's time ladder (1 s): the same histories, rows and orders, bit for bit."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=1"])
    here = study(scene, "beam", "time", executor=InProcessExecutor(), progress=False)
    there = study(scene, "beam", "time", workers=2, progress=False)
    assert all(np.array_equal(a, b) for a, b in zip(here.histories, there.histories))
    assert _without_times(here.rows) == _without_times(there.rows) and here.orders == there.orders


def test_chunked_sweep_is_the_same_on_any_executor_and_agrees_with_one_continuation():
    """Example 3's beam, 0 to 4 rad/s in 12 speeds: 3 chunks on workers equal 3 chunks in this process
    bit for bit; against one continuation the critical speed agrees within the root tolerance (1e-6
    rad/s) and the frequencies within 1e-6 relative (each chunk's first steady state comes from rest)."""
    scene = flexdyn.load_scene(EX3)
    one = modes(scene, omegas="0:4:12", count=3)
    here = modes(scene, omegas="0:4:12", count=3, chunks=3, executor=InProcessExecutor())
    there = modes(scene, omegas="0:4:12", count=3, chunks=3, progress=False)
    for name in ("frequencies", "growth", "indicator"):
        assert np.array_equal(getattr(here, name), getattr(there, name), equal_nan=True), name
    assert here.critical["critical_omega"] == there.critical["critical_omega"]
    assert abs(one.critical["critical_omega"] - there.critical["critical_omega"]) <= 1e-6
    np.testing.assert_allclose(there.frequencies, one.frequencies, rtol=1e-6)


def test_chunks_must_be_a_positive_integer():
    with pytest.raises(SceneError, match="--chunks"):
        modes(flexdyn.load_scene(EX3), omegas="0:4:4", chunks=0)


def test_stress_rows_on_workers_equal_those_in_this_process(tmp_path):
    """Two trivial cases side by side: the same rows, and stress.csv in the suite's order."""
    cases = ["zero_span", "zero_spin"]
    here = stress(tmp_path / "here", quick=True, cases=cases, executor=InProcessExecutor())
    there = stress(tmp_path / "there", quick=True, cases=cases)
    assert _without_times(here) == _without_times(there)
    lines = (tmp_path / "there" / "stress.csv").read_text().splitlines()
    assert [line.split(",")[0] for line in lines[1:]] == cases


@pytest.mark.slow
def test_compare_runs_both_paths_side_by_side_as_one_after_the_other(tmp_path):
    """Example 1 for 0.2 s on 4 solid elements: compare.json's differences equal, bit for bit."""
    scene = flexdyn.load_scene(EX1, overrides=["time.end=0.2", "solid.elements=4"])
    here = compare(scene, out=tmp_path / "here", executor=InProcessExecutor(), progress=False)
    there = compare(scene, out=tmp_path / "there", progress=False)
    assert here.summary["components"] == there.summary["components"]
    assert (tmp_path / "there" / "solid" / "history.csv").read_text() == \
        (tmp_path / "here" / "solid" / "history.csv").read_text()


def _die(_):
    os.kill(os.getpid(), signal.SIGKILL)


def test_a_dead_local_worker_is_a_solver_error():
    """A worker process killed (as the kernel's out-of-memory killer would) fails the jobs clearly."""
    with local_executor(1) as pool, pytest.raises(SolverError, match="lost its worker"):
        run_jobs(pool, _die, [0], label="test", progress=False)
