"""Where independent jobs run: local worker processes, this process, or a dask.distributed cluster.

Every analysis that runs independent jobs (the levels of :func:`flexdyn.analysis.study.study`,
the speed chunks of :func:`flexdyn.analysis.modes.modes`, the rows of
:func:`flexdyn.analysis.stress.stress`, the two runs of :func:`flexdyn.analysis.compare.compare`,
the verification report's comparisons) takes an ``executor`` with the
:class:`concurrent.futures.Executor` interface and hands its jobs to :func:`run_jobs`.
Without one it uses :func:`local_executor`, worker processes on this machine.
The results do not depend on the executor: each job is a pure function of its arguments,
evaluated with one BLAS thread (:func:`one_blas_thread`) wherever it runs.

:func:`executor_for` is what the command line uses: a dask cluster when ``--scheduler ADDRESS``
or the environment variable ``FLEXDYN_SCHEDULER`` names one (:func:`dask_executor`, needs
``pip install flexdyn[dask]``), else each analysis's local processes.  On a cluster, a job whose worker dies is
run again on another worker by the dask scheduler (up to its ``distributed.scheduler.allowed-failures``,
default 3, times); a job that raises is not retried (flexdyn's jobs are deterministic: it would
raise again).  Jobs that write files (compare's run folders) write them on the worker, so their
output folder must be on a file system the workers share, as on a batch system's cluster.
"""

import os
import sys
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager, nullcontext

from ..errors import SceneError, SolverError

__all__ = ["SCHEDULER_ENV", "CONNECT_TIMEOUT_S", "InProcessExecutor", "limit_blas_threads", "one_blas_thread",
           "local_executor", "dask_executor", "executor_for", "owned_executor", "run_jobs", "completed_jobs"]

SCHEDULER_ENV = "FLEXDYN_SCHEDULER"  #: environment variable with a dask scheduler's address
CONNECT_TIMEOUT_S = 10.0  #: how long to wait for a dask scheduler to answer (s)
BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def limit_blas_threads():
    """One BLAS/OpenMP thread in this process from now on (the initializer of a local worker process).

    Sets ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS`` and ``MKL_NUM_THREADS`` to 1 for libraries
    loaded later, and, with threadpoolctl installed, limits the libraries already loaded (numpy's
    and scipy's OpenBLAS are loaded before any job runs in a forked worker).  A dask worker's nanny
    sets the same variables before it starts the worker.
    """
    for name in BLAS_THREAD_VARIABLES:
        os.environ[name] = "1"
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return
    threadpool_limits(limits=1)


@contextmanager
def one_blas_thread():
    """One BLAS/OpenMP thread for the block, the limits restored after it (needs threadpoolctl; without
    it, a no-op: the loaded libraries keep the threads the environment gave them)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1):
        yield


class InProcessExecutor(Executor):
    """Runs each job in this process when it is submitted (for jobs inside jobs, debugging and tests).

    ``submit`` returns a finished :class:`concurrent.futures.Future`; an exception raised by the job
    is set on it, as a pool would.
    """

    def submit(self, fn, /, *args, **kwargs):
        future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # as a pool would; Ctrl-C and SystemExit pass through
            future.set_exception(exc)
        return future


def local_executor(workers=None):
    """Worker processes on this machine (``workers``, default the cores), each with one BLAS thread."""
    return ProcessPoolExecutor(max_workers=workers or os.cpu_count(), initializer=limit_blas_threads)


@contextmanager
def dask_executor(address, timeout=None):
    """A :class:`concurrent.futures.Executor` on the dask.distributed scheduler at ``address``.

    Parameters
    ----------
    address : str
        The scheduler's address, e.g. ``tcp://10.0.0.5:8786``.
    timeout : float, optional
        Seconds to wait for the scheduler to answer; default :data:`CONNECT_TIMEOUT_S`.

    Raises
    ------
    SceneError
        When dask.distributed is not installed, or no scheduler answers at ``address`` within
        ``timeout`` (the command line exits 2).
    """
    try:
        from distributed import Client
    except ImportError:
        raise SceneError("a dask scheduler needs dask.distributed: pip install 'flexdyn[dask]'",
                         key="--scheduler") from None
    timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
    try:
        _probe(address, timeout)
        client = Client(address, timeout=f"{timeout}s", set_as_default=False)
    except Exception as exc:  # refused, timed out, a malformed address, or a peer that is not a scheduler
        raise SceneError(f"no dask scheduler answers at {address!r} within {timeout:g} s "
                         f"({type(exc).__name__}: {str(exc) or 'no answer'})",
                         key=f"--scheduler (or {SCHEDULER_ENV})") from None
    try:
        yield client.get_executor(pure=False)
    finally:
        client.close()


def _probe(address, timeout):
    """Ask the server at ``address`` who it is; raise unless a dask scheduler answers within ``timeout`` s.

    (A failed :class:`distributed.Client` start leaves a client behind that takes another 20 s to
    close; this probe fails fast and clean.)  It runs its own event loop in a thread of its own, so
    that it works where a loop already runs (a notebook).
    """
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from distributed.core import rpc

    async def identity():
        async with rpc(address, timeout=timeout) as server:
            return await asyncio.wait_for(server.identity(), timeout)

    with ThreadPoolExecutor(1) as thread:
        kind = thread.submit(asyncio.run, identity()).result().get("type")
    if kind != "Scheduler":
        raise ValueError(f"a dask {kind} answers there, not a scheduler")


def executor_for(scheduler=None, timeout=None):
    """The executor the command line asks for, as a context manager.

    ``scheduler`` (else ``$FLEXDYN_SCHEDULER``): :func:`dask_executor` on that address; neither: None,
    which leaves each analysis its own default (local worker processes).
    """
    address = scheduler or os.environ.get(SCHEDULER_ENV)
    return dask_executor(address, timeout) if address else nullcontext()


@contextmanager
def owned_executor(executor, workers=None):
    """``executor`` as given (the caller shuts it down), or :func:`local_executor` for the block."""
    if executor is not None:
        yield executor
        return
    with local_executor(workers) as pool:
        yield pool


class _OneBlasThread:
    """``function(job)`` with one BLAS thread: the wrapper every job runs in, wherever it runs
    (in this process too, so that an in-process run computes what a worker computes).

    A class, not a closure, so that the standard pickle of a process pool carries it; it keeps the
    function's name, which dask shows as the task's.
    """

    def __init__(self, function):
        self.function, self.__name__ = function, function.__name__

    def __call__(self, job):
        with one_blas_thread():
            return self.function(job)


def _lost_worker_errors():
    """The exception types that say a job's worker died: a local worker process, or a dask worker
    more often than the scheduler allows."""
    try:
        from distributed.scheduler import KilledWorker
    except ImportError:
        return (BrokenProcessPool,)
    return (BrokenProcessPool, KilledWorker)


def completed_jobs(executor, function, jobs, label="jobs", progress=None):
    """Run ``function(job)`` for every job on ``executor``; yield ``(index, result)`` as each finishes.

    Parameters
    ----------
    executor : concurrent.futures.Executor
    function : callable
        A module-level function (worker processes import it by name).
    jobs : sequence
        Its arguments, one per job.
    label : str
        What the progress counter calls the jobs.
    progress : bool, optional
        A counter ``label: k/n done`` on stderr as jobs finish; default: when stderr is a terminal.

    Raises
    ------
    SolverError
        When a job's local worker process died, or its dask worker more often than the scheduler allows.  Any other exception
        of a job is raised as it is, after the jobs not yet started are cancelled.
    """
    show = sys.stderr.isatty() if progress is None else progress
    wrapped = _OneBlasThread(function)
    futures = {executor.submit(wrapped, job): i for i, job in enumerate(jobs)}
    try:
        for done, future in enumerate(as_completed(futures), 1):
            try:
                result = future.result()
            except _lost_worker_errors() as exc:
                raise SolverError(f"{label}: job {futures[future] + 1} of {len(jobs)} lost its worker (killed, "
                                  f"out of memory?): {exc}") from exc
            if show:
                print(f"\r{label}: {done}/{len(jobs)} done", end="", file=sys.stderr, flush=True)
            yield futures[future], result
    finally:
        for future in futures:
            future.cancel()
        if show and futures:
            print(file=sys.stderr)


def run_jobs(executor, function, jobs, label="jobs", progress=None):
    """The results of ``function(job)`` for every job, in the jobs' order (:func:`completed_jobs`)."""
    results = [None] * len(jobs)
    for index, result in completed_jobs(executor, function, jobs, label, progress):
        results[index] = result
    return results
