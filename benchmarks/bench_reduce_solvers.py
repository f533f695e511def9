"""`flexdyn reduce` on Example 1's refined solid with the basis' stiffness factored or solved iteratively
(``reduced.solver = "direct" | "iterative"``, issue 23 item 4): wall and processor seconds, peak RSS and
the lowest frequency of each, side by side in one run (each build in its own process, so that its peak
RSS is its own).

    python benchmarks/bench_reduce_solvers.py [LEVEL ...]    # LEVEL: elements x section elements, e.g. 80x4

Default levels: 40x2 and 80x4 (a minute on two shared cores).  The 10^6-unknown level is 400x10
(``--set`` as in the issue: reduced.modes = 4, the static derivatives, speed 0); its factors do not fit
in 16 GB, so only ``iterative`` runs there (``--iterative-only``).
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "weng1992_ex1.toml"


def build(level, solver, folder):
    """One reduction in a child process under /usr/bin/time: (wall s, cpu s, peak RSS GB, frequencies)."""
    n, a = level.split("x")
    out = Path(folder) / f"{level}-{solver}.npz"
    timing = Path(folder) / f"{level}-{solver}.time"
    command = ["/usr/bin/time", "-f", "%e %U %S %M", "-o", str(timing), sys.executable, "-m", "flexdyn", "reduce",
               str(SCENE), "--quiet", "--out", str(out), "--set", f"solid.elements={n}",
               "--set", f"solid.section_elements={a}", "--set", "reduced.modes=4", "--set", "reduced.speed=0",
               "--set", f'reduced.solver="{solver}"', "--set", "output.plot=false"]
    subprocess.run(command, check=True, cwd=ROOT, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    wall, user, system, rss_kb = timing.read_text().split()[-4:]
    with np.load(out) as data:
        frequencies = data["frequencies"]
        meta = json.loads(str(data["meta"]))
    return float(wall), float(user) + float(system), float(rss_kb) / 1e6, frequencies, len(meta["kinds"])


def main(argv):
    only = "--iterative-only" in argv
    levels = [a for a in argv if not a.startswith("--")] or ["40x2", "80x4"]
    print(f"{'level':>8} {'solver':>10} {'N':>3} {'wall s':>8} {'cpu s':>8} {'RSS GB':>7} {'w1 rad/s':>12} "
          f"{'w1 / direct - 1':>16}")
    with tempfile.TemporaryDirectory() as folder:
        for level in levels:
            direct = None
            for solver in (("iterative",) if only else ("direct", "iterative")):
                wall, cpu, rss, w, count = build(level, solver, folder)
                direct = w[0] if solver == "direct" else direct
                ratio = f"{w[0] / direct - 1:16.2e}" if direct is not None and solver != "direct" else " " * 16
                print(f"{level:>8} {solver:>10} {count:3d} {wall:8.1f} {cpu:8.1f} {rss:7.2f} {w[0]:12.6f} {ratio}",
                      flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
