"""The general assembly's overhead (flexdyn.models.system) against today's hub model on the hub scene.

    python benchmarks/bench_system.py [END]      # examples/hub_torque_spinup.toml, 0-END s (default 20)

Runs, in one process and through flexdyn.run, the hub model (HubBeamModel) on its compiled loop and on
the Python loop, and the same hub as a system (a rigid hub of J_zz = 10 kg m^2 on a revolute joint with
the hub's PD law and its feed-forward inertia J_hub + J_0 = 410.006 kg m^2, the beam fixed to it; the
system steps on the Python loop).  Prints each run's wall
time, steps, Newton iterations and ratio to the hub model on the Python loop, and the largest gaps of
the tip history and the hub angle between the system and the hub model.
"""

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.analysis.simulate import run
from flexdyn.scene.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
HUB = ROOT / "examples" / "hub_torque_spinup.toml"

SYSTEM = """
[motion]
kind = "none"

[time]
end = {end}
step = 0.01

[integrator]
kind = "newmark"
beta = 0.25
gamma = 0.5

[[bodies]]
name = "hub"
model = "rigid"
mass = 1.0
inertia = [5.0, 5.0, 10.0]

[[bodies]]
name = "beam"
model = "beam"
scene = "{scene}"
set = ["hub.torque='prescribed'", "motion.kind='none'"]

[[joints]]
name = "spin"
kind = "revolute"
parent = "ground"
child = "hub"
drive = {{ kind = "torque", law = "pd", kp = 1.6e4, kd = 5.0e3, feedforward = 410.006, reference = {{ kind = "spinup", omega = 6.0, spinup_time = 15.0 }} }}

[[joints]]
name = "clamp"
kind = "fixed"
parent = "hub"
child = "beam"
"""


def timed(scene, model, compiled=True):
    start = time.perf_counter()
    result = run(scene, model=model, progress=False, compiled=compiled)
    return result, time.perf_counter() - start


def main():
    end = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
    hub = load_scene(HUB, [f"time.end={end}"])
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "hub_system.toml"
        path.write_text(SYSTEM.format(end=end, scene=HUB.as_posix()))
        system = load_scene(path)
        runs = [("hub model, compiled loop", *timed(hub, "beam")),
                ("hub model, Python loop", *timed(hub, "beam", compiled=False)),
                ("system (rigid hub + beam), Python loop", *timed(system, "system"))]
    reference = runs[1][2]
    print(f"examples/hub_torque_spinup.toml, 0-{end:g} s, h = 0.01 s (flexdyn {flexdyn.__version__})")
    print(f"{'run':42s} {'wall_s':>8s} {'steps':>6s} {'newton':>7s} {'x hub (Python loop)':>20s}")
    for name, result, wall in runs:
        s = result.summary
        print(f"{name:42s} {s['wall_s']:8.2f} {s['steps']:6d} {s['newton_iterations']:7d} {s['wall_s'] / runs[1][1].summary['wall_s']:20.2f}")
    tip_hub, tip_system = runs[1][1].probes["tip"], runs[2][1].probes["beam.tip"]
    print(f"largest gap of the tip (system - hub model, Python loop): {np.abs(tip_hub - tip_system).max():.2e} m "
          f"on a largest deflection of {np.abs(tip_hub).max():.3f} m")


if __name__ == "__main__":
    main()
