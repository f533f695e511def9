"""Does assembling on two threads pay?  One tangent's element kernels serially, or two chunks at a
time on a two-thread pool (numpy releases the GIL in the kernel's einsums), the scatter in order.

    python benchmarks/bench_assembly_threads.py [LEVEL]      # default 160x4x4 (77,760 unknowns)

Prints three timings of each, alternating, and the largest difference of the entries.
"""

import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from bench_scale import load
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.solid.assembly import scatter_add


def main():
    level = sys.argv[1] if len(sys.argv) > 1 else "160x4x4"
    scene = load(level)
    model = build_model(scene, "solid", build_motion(scene))
    U = model.field(np.random.default_rng(0).normal(scale=1e-4, size=model.ndof))
    n, pairs = model._element_size, list(zip(model._chunks, model._kernels))

    def add(data, r, chunk, f_e, K_e):
        dofs = model._element_dofs[chunk.start * n:chunk.stop * n]
        r += np.bincount(dofs, weights=f_e.ravel(), minlength=r.size).reshape(-1, 3)
        scatter_add(data, model._el_positions[chunk.start * n * n:chunk.stop * n * n], K_e, 1.0)

    def assemble(pool):
        data, r = np.zeros(model._nnz), np.zeros((model.nodes, 3))
        for i in range(0, len(pairs), 2):
            if pool is None:
                results = [(c, k.force(U, True)) for c, k in pairs[i:i + 2]]
            else:
                futures = [(c, pool.submit(k.force, U, True)) for c, k in pairs[i:i + 2]]
                results = [(c, f.result()) for c, f in futures]
            for c, (f_e, K_e) in results:
                add(data, r, c, f_e, K_e)
        return data, r

    with ThreadPoolExecutor(2) as pool:
        assemble(None), assemble(pool)  # warm the caches
        for _ in range(3):
            for label, p in (("serial", None), ("two threads", pool)):
                start = time.perf_counter()
                assemble(p)
                print(f"{level} {label}: {time.perf_counter() - start:.2f} s", flush=True)
        (d1, r1), (d2, r2) = assemble(None), assemble(pool)
    print(f"largest difference: entries {np.abs(d1 - d2).max():.1e}, forces {np.abs(r1 - r2).max():.1e}")


if __name__ == "__main__":
    main()
