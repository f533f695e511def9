"""Sweeps on a dask.distributed cluster (``--scheduler`` / ``FLEXDYN_SCHEDULER``): a local cluster of
two worker processes on 127.0.0.1, started here and stopped after the module.

The results equal the local run's bit for bit, the jobs ran on the cluster's workers (the
scheduler's task stream names them), a job whose worker is killed runs again on another, and a
scheduler that does not answer is bad input (exit 2) within the timeout.
"""

import json
import os
import signal
import socket
import sys
import threading
import time

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

import flexdyn  # noqa: E402
from flexdyn.analysis import executors  # noqa: E402
from flexdyn.analysis.executors import dask_executor, run_jobs  # noqa: E402
from flexdyn.analysis.study import study  # noqa: E402
from flexdyn.cli import main  # noqa: E402
from flexdyn.errors import SceneError  # noqa: E402

from test_examples import ROOT  # noqa: E402

pytestmark = pytest.mark.slow  # a cluster takes ~10 s to start on two loaded cores
EX1, EX3 = str(ROOT / "examples" / "weng1992_ex1.toml"), str(ROOT / "examples" / "weng1992_ex3.toml")


@pytest.fixture(scope="module")
def cluster():
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers need not import this file
    with distributed.LocalCluster(host="127.0.0.1", n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as local:
        with distributed.Client(local) as watcher:
            yield local, watcher


def _ran_on(watcher, work):
    """``(work(), the workers the scheduler ran its tasks on)``."""
    with distributed.get_task_stream(watcher) as stream:
        result = work()
    return result, {task["worker"] for task in stream.data}


def test_study_on_the_cluster_equals_the_local_study(cluster):
    """Example 1's time ladder (1 s): histories, rows and orders equal the local run's; both workers ran."""
    local, watcher = cluster
    scene = flexdyn.load_scene(EX1, overrides=["time.end=1"])
    here = study(scene, "beam", "time", progress=False)
    with dask_executor(local.scheduler_address) as executor:
        there, workers = _ran_on(watcher, lambda: study(scene, "beam", "time", executor=executor, progress=False))
    assert all(np.array_equal(a, b) for a, b in zip(here.histories, there.histories))
    assert [r["error"] for r in here.rows] == [r["error"] for r in there.rows] and here.orders == there.orders
    assert workers == set(local.scheduler.workers)


def _without_times(critical):
    return {k: v for k, v in critical.items() if k != "wall_s"}


def test_cli_modes_with_a_scheduler_writes_what_the_local_sweep_writes(cluster, tmp_path, capsys):
    """flexdyn modes --chunks 3, locally and with --scheduler: the same modes.csv and critical.json,
    and the chunks ran on the cluster."""
    local, watcher = cluster
    argv = ["modes", EX3, "--omega", "0:4:9", "--count", "3", "--chunks", "3", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "here")]) == 0
    code, workers = _ran_on(watcher, lambda: main([*argv, "--out", str(tmp_path / "there"), "--scheduler",
                                                   local.scheduler_address]))
    assert code == 0 and workers and workers <= set(local.scheduler.workers)
    assert (tmp_path / "here" / "modes.csv").read_text() == (tmp_path / "there" / "modes.csv").read_text()
    here, there = (json.loads((tmp_path / d / "critical.json").read_text()) for d in ("here", "there"))
    assert _without_times(here) == _without_times(there)


def test_cli_stress_through_the_environment_variable(cluster, tmp_path, monkeypatch):
    """FLEXDYN_SCHEDULER instead of --scheduler: the stress rows equal the local ones."""
    local, watcher = cluster
    argv = ["stress", "--quick", "--case", "zero_span", "--case", "zero_spin", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "here")]) == 0
    monkeypatch.setenv(executors.SCHEDULER_ENV, local.scheduler_address)
    code, workers = _ran_on(watcher, lambda: main([*argv, "--out", str(tmp_path / "there")]))
    assert code == 0 and workers
    rows = [[line.rsplit(",", 1)[0] for line in (tmp_path / d / "stress.csv").read_text().splitlines()]
            for d in ("here", "there")]
    assert rows[0] == rows[1]  # every column but the last, wall_s


def test_cli_compare_with_a_scheduler_writes_what_the_local_compare_writes(cluster, tmp_path):
    """flexdyn compare (Example 1, 0.1 s, 2 solid elements): the same compare.json differences and
    histories; the two runs' folders written by the workers."""
    local, watcher = cluster
    argv = ["compare", EX1, "--set", "time.end=0.1", "--set", "solid.elements=2", "--set", "output.plot=false",
            "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "here")]) == 0
    code, workers = _ran_on(watcher, lambda: main([*argv, "--out", str(tmp_path / "there"), "--scheduler",
                                                   local.scheduler_address]))
    assert code == 0 and workers
    here, there = (json.loads((tmp_path / d / "compare.json").read_text()) for d in ("here", "there"))
    assert here["components"] == there["components"]
    assert (tmp_path / "here" / "compare.csv").read_text() == (tmp_path / "there" / "compare.csv").read_text()


def _thread_counts(_):
    from threadpoolctl import threadpool_info

    return [info["num_threads"] for info in threadpool_info()]


def test_dask_workers_run_one_blas_thread(cluster):
    pytest.importorskip("threadpoolctl")
    with dask_executor(cluster[0].scheduler_address) as executor:
        counts = run_jobs(executor, _thread_counts, [0, 1], progress=False)
    assert all(counts) and all(n == 1 for job in counts for n in job), counts


def _pid_after(seconds):
    time.sleep(seconds)
    return os.getpid()


def test_a_job_whose_worker_is_killed_runs_again(cluster):
    """SIGKILL to the worker process while it runs a 4 s job: the scheduler runs the job again on a
    live worker and the result comes from another process."""
    local, watcher = cluster
    pids = watcher.run(os.getpid)
    with dask_executor(local.scheduler_address) as executor:
        result = {}
        job = threading.Thread(target=lambda: result.update(pid=run_jobs(executor, _pid_after, [4.0],
                                                                          progress=False)[0]))
        job.start()
        busy = None
        for _ in range(100):  # wait for the job to start, 10 s at most
            busy = next((a for a, w in local.scheduler.workers.items() if w.processing), None)
            if busy:
                break
            time.sleep(0.1)
        assert busy, "the job did not start"
        os.kill(pids[busy], signal.SIGKILL)
        job.join(60)
    assert not job.is_alive() and result["pid"] != pids[busy]


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_scheduler_that_does_not_answer_is_an_input_error_within_the_timeout(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT_S", 2.0)
    start = time.perf_counter()
    code = main(["study", EX1, "--model", "beam", "--set", "time.end=1", "--out", str(tmp_path),
                 "--scheduler", f"tcp://127.0.0.1:{_free_port()}"])
    assert code == 2 and time.perf_counter() - start < 8.0
    assert "no dask scheduler answers at" in capsys.readouterr().err


def test_without_distributed_the_scheduler_asks_for_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed raises ImportError
    with pytest.raises(SceneError, match=r"flexdyn\[dask\]"):
        with dask_executor("tcp://127.0.0.1:8786"):
            pass
