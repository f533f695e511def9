"""A sweep and a study in this process, on two local worker processes and on a two-worker dask cluster.

    PYTHONPATH=. python benchmarks/bench_executors.py [--speeds 16] [--elements 20] [--end 2] [--scheduler ADDRESS]

Cases: ``flexdyn.modes`` on Example 1's solid (``--elements`` hex2 elements along the span, sliding
clamp), ``--speeds`` speeds from 0 to 6 rad/s, in two chunks; ``flexdyn.study`` of Example 1's
solid, space ladder of 5, 10 and 20 elements, ``time.end = --end``.  Each runs

- ``in process``: the jobs one after the other here (:class:`InProcessExecutor`);
- ``2 local workers``: :func:`local_executor` with two processes;
- ``dask, 2 workers``: a ``distributed.LocalCluster`` on 127.0.0.1 (two worker processes, one thread
  each) started by this script, or the scheduler at ``--scheduler``.

The modes sweep also runs unchunked in this process (today's default, one continuation), and on
the cluster twice (its first use includes the workers' imports and kernel loading).  Prints
the wall time of each (the cluster's start-up not included) and whether its numbers equal the
in-process run's bit for bit (frequencies, growth rates, indicator and critical speed; the
study's histories and errors), else their largest relative difference.
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

import flexdyn  # noqa: E402
from flexdyn.analysis.executors import InProcessExecutor, dask_executor, local_executor  # noqa: E402
from flexdyn.analysis.study import study  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _numbers(result):
    """The arrays a result is judged by."""
    if hasattr(result, "frequencies"):
        return [result.frequencies, result.growth, result.indicator,
                np.array([result.critical["critical_omega"] or np.nan])]
    return [*result.histories, np.array([np.nan if r["error"] is None else r["error"] for r in result.rows])]


def _difference(a, b):
    """"identical", or the largest relative difference of the numbers of two results."""
    pairs = list(zip(_numbers(a), _numbers(b)))
    if all(np.array_equal(x, y, equal_nan=True) for x, y in pairs):
        return "identical"
    gaps = [np.abs(x - y) / np.maximum(np.abs(x), 1e-300) for x, y in pairs]
    return f"max rel diff {max(float(np.nanmax(g)) for g in gaps if not np.isnan(g).all()):.1e}"


def _row(case, where, work, reference=None):
    start = time.perf_counter()
    result = work()
    wall = time.perf_counter() - start
    same = "reference" if reference is None else _difference(reference, result)
    print(f"| {case} | {where} | {wall:.1f} | {same} |", flush=True)
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=16)
    parser.add_argument("--elements", type=int, default=20)
    parser.add_argument("--end", type=float, default=2.0)
    parser.add_argument("--scheduler", help="a running dask scheduler (default: start a local cluster)")
    args = parser.parse_args(argv)
    ex1 = flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml", overrides=["output.plot=false"])
    solid = ex1.replace(**{"solid.elements": args.elements, "solid.clamp": "sliding"})
    ladder = ex1.replace(f"time.end={args.end}", "time.step=0.02", "solid.clamp=sliding",
                         "study.counts=[5, 10, 20]")
    omegas = f"0:6:{args.speeds}"
    flexdyn.modes(solid, "solid", "0:6:2", count=2)  # imports and compiles before the clock starts

    def sweep(executor, chunks=2):
        return lambda: flexdyn.modes(solid, "solid", omegas, count=6, chunks=chunks, executor=executor,
                                     progress=False)

    def levels(executor):
        return lambda: study(ladder, "solid", "space", executor=executor, progress=False)

    cluster = None
    if args.scheduler is None:
        from distributed import LocalCluster

        cluster = LocalCluster(host="127.0.0.1", n_workers=2, threads_per_worker=1, processes=True,
                               dashboard_address=None)
    address = args.scheduler or cluster.scheduler_address
    print(f"modes: solid Example 1, {args.elements} elements, {args.speeds} speeds 0-6 rad/s, 2 chunks; "
          f"study: solid Example 1, space ladder 5/10/20 elements, 0-{args.end:g} s\n")
    print("| case | where | wall s | numbers against the in-process run |\n|---|---|---|---|")
    try:
        reference = _row("modes, 2 chunks", "in process", sweep(InProcessExecutor()))
        _row("modes, 1 continuation", "in process", sweep(None, chunks=1), reference)
        with local_executor(2) as pool:
            _row("modes, 2 chunks", "2 local workers", sweep(pool), reference)
        with dask_executor(address) as executor:
            _row("modes, 2 chunks", "dask, 2 workers, first use", sweep(executor), reference)
            _row("modes, 2 chunks", "dask, 2 workers, again", sweep(executor), reference)
        reference = _row("study, 3 levels", "in process", levels(InProcessExecutor()))
        with local_executor(2) as pool:
            _row("study, 3 levels", "2 local workers", levels(pool), reference)
        with dask_executor(address) as executor:
            _row("study, 3 levels", "dask, 2 workers", levels(executor), reference)
    finally:
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main()
