"""The 3D beam (--model beam3d) against Exudyn's 3D geometrically exact beam on Example 1, and a blade's spin-up.

    python benchmarks/bench_beam3d.py [--repeat 1] [--quick] [--blade SCENE]

1. Example 1 (Table 1's cantilever, the isotropic rectangle section of body.area and body.inertia that
   beam3d builds, flexdyn.models.beam3d.BeamSection.from_scene), clamped to a base that spins up by
   Eq. (68), 0-20 s, on the trapezoidal rule with a kept tangent (the scene's integrator), on the compiled
   loop.  The reference is beam3d at 6 elements of degree 5 with Richardson extrapolation of dt 2 and
   1 ms (second order).  Errors are the largest difference in tip v over the output times (every 10 ms);
   wall times are ``summary.json``'s ``wall_s`` (set-up plus stepping), best of ``--repeat``.
2. The peer, run here side by side: Exudyn's ObjectBeamGeometricallyExact (two-node elements interpolated
   on SE(3)) with the same section (:func:`exudyn_3d`), timed from building the model to the end of
   SolveDynamic; the table gives, for each Exudyn run, the fastest beam3d run at or below its error and
   the ratio of the wall times.
3. A 0-20 s spin-up with gravity of a blade of the NREL 5MW's size (61.5 m, from a 1.5 m hub radius to
   12.1 rpm in 10 s, gravity in the plane of rotation), 4 elements of degree 5 on 20 ms steps, on both
   loops: the stepping time (``wall_s - setup_s``).  Without ``--blade`` a constant section of the 5MW's
   rough mean values (288 kg/m, EI flap 5.9e9 and lag 1.5e10 N m^2: first flap and lag frequencies of
   0.67 and 1.08 Hz as the 5MW blade's); ``--blade SCENE`` runs that scene as it is (examples/nrel5mw_blade.toml:
   its own spin-up, gravity, time step, integrator and discretization, the goal's run).
"""

import argparse
import math
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.kinematics.motion import spinup_angle
from flexdyn.models.beam3d import BeamSection

SCENE = "examples/weng1992_ex1.toml"
OUTPUT = 0.01  # s between compared outputs
#: Exudyn runs: (two-node elements, time step (s)).  Their error stalls at 3.5e-4 m from 16 elements on
#: (32 elements: 3.5e-4 m in 72 s, the time step's and the numerical damping's), so no finer run is made.
EXUDYN_RUNS = ((8, 0.008), (16, 0.008))
#: The blade's run: spin-up to 12.1 rpm in 10 s, gravity in the plane of rotation, 0-20 s on 20 ms steps.
BLADE_RUN = ['motion.kind="spinup"', f"motion.omega={12.1 * 2 * math.pi / 60:.6f}", "motion.spinup_time=10.0",
             "loads.gravity=[0.0, -9.81, 0.0]", "time.end=20.0", "time.step=0.02", 'integrator.kind="newmark"',
             "integrator.beta=0.25", "integrator.gamma=0.5", 'integrator.tangent="kept"', "beam3d.elements=4",
             "beam3d.degree=5"]
BLADE = """title = "A blade of the NREL 5MW's size: 61.5 m, a constant section of its rough mean values"
[material]
density = 1000.0
young = 1.0e10
shear = 4.0e9
[body]
length = 61.5
area = 0.3
inertia = 0.5
root_radius = 1.5
[section]
ea = 2.0e9
ga_lag = 5.0e8
ga_flap = 5.0e8
gj = 5.0e8
ei_lag = 1.5e10
ei_flap = 5.9e9
mass = 288.0
inertia_polar = 60.0
inertia_flap = 20.0
inertia_lag = 40.0
[probes.tip]
s = 61.5
"""


def beam3d(elements, degree, dt, end=20.0):
    """``(t, tip v, wall_s, dofs, Newton iterations)`` of Example 1 on beam3d (trapezoidal rule, kept tangent)."""
    every = max(1, int(round(OUTPUT / dt)))
    scene = flexdyn.load_scene(SCENE, overrides=["output.plot=false", f"beam3d.elements={elements}",
                                                 f"beam3d.degree={degree}", f"time.step={dt}", f"time.end={end}",
                                                 f"output.every={every}"])
    r = flexdyn.run(scene, model="beam3d", progress=False)
    assert r.summary["loop"] == "compiled", r.summary["loop"]
    return r.t, r.probes["tip"][:, 1], r.summary["wall_s"], r.summary["dofs"], r.summary["newton_iterations"]


def reference(end):
    """beam3d 6 x p5, Richardson of dt 2 and 1 ms: ``(t, tip v, estimated error of the fine run)``."""
    t, coarse = beam3d(6, 5, 0.002, end)[:2]
    _, fine = beam3d(6, 5, 0.001, end)[:2]
    return t, fine + (fine - coarse) / 3.0, float(np.abs(fine - coarse).max() / 3.0)


def error(t, v, t_ref, v_ref):
    return float(np.abs(np.interp(t_ref, t, v) - v_ref).max())


def exudyn_3d(elements, dt, end=20.0):
    """``(t, tip v, wall s)`` of Example 1 on Exudyn's ObjectBeamGeometricallyExact.

    The section is beam3d's (:meth:`BeamSection.from_scene`: Exudyn's ``stiffnessMatrix`` has the same
    order, extension, two shears, torsion, bending about y then z).  What makes it run, in Exudyn 1.13.6:

    - nodes NodeRigidBodyEP (Euler parameters).  With NodeRigidBodyRotVecLG the implicit solver fails at
      the first step even on the clamped cantilever under a tip force, without any drive;
    - the root held by CoordinateConstraints on its position and Euler parameters 1-3, the third following
      ``sin(theta(t) / 2)`` of Eq. (68) (the normalization gives the zeroth).  Through ObjectJointGeneric
      with a rotation offset the run goes, but to a tip v of 5 m (ten times the planar beam's);
    - Newton's absolute tolerance 1e-6 (default 1e-10, below the round-off of the section forces at
      EA = 2.8e7 N: the steps fail from t = 0.06 s on, which is why the earlier attempt stopped);
    - spectral radius 0.9 (at 1, the trapezoidal rule, Newton fails near t = 14-16 s on these
      constraints; at 0.9 the numerical damping of the 0.6 Hz lag mode at 8 ms is negligible).

    The tip v is the tip's position in the root section's frame (the frame of Example 1).
    """
    import exudyn as exu
    from exudyn.itemInterface import (CoordinateConstraint, MarkerNodeCoordinate, NodePointGround,
                                      NodeRigidBodyEP, ObjectBeamGeometricallyExact, SensorNode)

    start = time.perf_counter()
    scene = flexdyn.load_scene(SCENE)
    length = scene.body.length
    stiffness, mass, inertia = BeamSection.from_scene(scene, length).at(0.0)  # Example 1's uniform section
    omega_s, spinup = scene.motion.omega, scene.motion.spinup_time
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    data = exu.BeamSection()
    data.stiffnessMatrix = stiffness
    data.massPerLength, data.inertia = float(mass), inertia
    nodes = [mbs.AddNode(NodeRigidBodyEP(referenceCoordinates=[length * k / elements, 0, 0, 1, 0, 0, 0]))
             for k in range(elements + 1)]
    for k in range(elements):
        mbs.AddObject(ObjectBeamGeometricallyExact(nodeNumbers=[nodes[k], nodes[k + 1]], length=length / elements,
                                                   sectionData=data))
    ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    for coordinate in (0, 1, 2, 4, 5, 6):  # x, y, z and Euler parameters 1-3 of the root
        drive = {"offsetUserFunction": lambda mbs, t, item, offset: math.sin(0.5 * spinup_angle(omega_s, spinup, t))
                 } if coordinate == 6 else {}
        marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=coordinate))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[ground, marker], **drive))
    tip = mbs.AddSensor(SensorNode(nodeNumber=nodes[-1], storeInternal=True,
                                   outputVariableType=exu.OutputVariableType.Position))
    root = mbs.AddSensor(SensorNode(nodeNumber=nodes[0], storeInternal=True,
                                    outputVariableType=exu.OutputVariableType.RotationMatrix))
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.timeIntegration.numberOfSteps, s.timeIntegration.endTime = int(round(end / dt)), end
    s.timeIntegration.generalizedAlpha.spectralRadius = 0.9
    s.timeIntegration.newton.absoluteTolerance = 1e-6
    s.timeIntegration.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = OUTPUT
    exu.SolveDynamic(mbs, s)
    wall = time.perf_counter() - start
    position = mbs.GetSensorStoredData(tip)
    rotation = mbs.GetSensorStoredData(root)[:, 1:].reshape(-1, 3, 3)
    v = np.einsum("kji,kj->ki", rotation, position[:, 1:4])[:, 1]
    return position[:, 0], v, wall


def blade(scene_path, compiled, overrides=()):
    """``(stepping s, set-up s, dofs, steps, Newton iterations, factorizations, peak |tip| (u, v, w))`` of the
    blade's spin-up (the scene with ``overrides``) on the compiled loop or the Python loop."""
    scene = flexdyn.load_scene(scene_path, overrides=[*overrides, "output.plot=false"])
    r = flexdyn.run(scene, model="beam3d", progress=False, compiled=compiled)
    s = r.summary
    assert s["status"] == "ok", s["message"]
    assert (s["loop"] == "compiled") == compiled, s["loop"]
    return (s["wall_s"] - s["setup_s"], s["setup_s"], s["dofs"], s["steps"], s["newton_iterations"],
            s["factorizations"], np.abs(r.probes["tip"]).max(axis=0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="0-8 s (the peak of tip v is at 6.8 s; no peer)")
    parser.add_argument("--blade", help="the blade scene of the spin-up (default: the 5MW-sized constant section)")
    args = parser.parse_args()
    end = 8.0 if args.quick else 20.0
    print(f"# {time.strftime('%Y-%m-%d')}, {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}; Example 1, 0-{end:g} s")
    beam3d(2, 4, 0.01, 0.1)  # warm-up: imports, numba cache
    t_ref, v_ref, ref_error = reference(end)
    print(f"reference: beam3d 6 elements p5, Richardson of dt 2/1 ms, estimated error {ref_error:.1e} m; "
          f"peak |tip v| {np.abs(v_ref).max():.6f} m\n")
    ours = []
    print("| flexdyn beam3d (compiled loop) | dt (s) | dofs | Newton its | wall_s | max tip-v error (m) |\n"
          "|---|---|---|---|---|---|")
    for elements, degree in ((2, 4), (4, 4)):
        for dt in ((0.02, 0.01, 0.008, 0.004) if not args.quick else (0.008, 0.004)):
            runs = [beam3d(elements, degree, dt, end) for _ in range(args.repeat)]
            t, v, _, dofs, its = runs[0]
            wall = min(r[2] for r in runs)
            e = error(t, v, t_ref, v_ref)
            ours.append((e, wall, f"{elements} x p{degree}, dt {dt}"))
            print(f"| {elements} x p{degree} | {dt} | {dofs} | {its} | {wall:.3f} | {e:.2e} |")
    if not args.quick:
        print("\n| Exudyn ObjectBeamGeometricallyExact (0-20 s) | its error (m) | wall s | fastest beam3d run at "
              "or below it | wall_s | ratio (Exudyn / beam3d) |\n|---|---|---|---|---|---|")
        for elements, dt in EXUDYN_RUNS:
            t, v, wall = min((exudyn_3d(elements, dt) for _ in range(args.repeat)), key=lambda r: r[2])
            e = error(t, v, t_ref, v_ref)
            label = f"{elements} elements, dt {dt}, peak |tip v| {np.abs(v).max():.5f} m"
            ok = [o for o in ours if o[0] <= e]
            if not ok:
                print(f"| {label} | {e:.2e} | {wall:.2f} | none reached it | | |")
                continue
            oe, ow, olabel = min(ok, key=lambda o: o[1])
            print(f"| {label} | {e:.2e} | {wall:.2f} | {olabel}, error {oe:.2e} | {ow:.3f} | {wall / ow:.0f} |")
    with tempfile.TemporaryDirectory() as folder:
        path, overrides = args.blade, ()
        if path is None:
            path, overrides = Path(folder) / "blade.toml", BLADE_RUN
            path.write_text(BLADE)
        print(f"\nblade spin-up 0-20 s with gravity: "
              f"{f'{path} as it is' if args.blade else 'the 5MW-sized constant section; ' + ' '.join(BLADE_RUN)}"
              f"\n\n| loop | dofs | steps | Newton its | factorizations | set-up s | "
              f"stepping s | peak tip u, v, w (m) |\n|---|---|---|---|---|---|---|---|")
        blade(path, True, overrides)  # warm-up
        times = {}
        for compiled in (True, False):
            runs = [blade(path, compiled, overrides) for _ in range(args.repeat)]
            stepping, setup, dofs, steps, its, factorizations, peak = min(runs, key=lambda r: r[0])
            times[compiled] = stepping
            print(f"| {'compiled' if compiled else 'python'} | {dofs} | {steps} | {its} | {factorizations} | "
                  f"{setup:.3f} | {stepping:.3f} | {', '.join(f'{x:.4f}' for x in peak)} |")
        print(f"\ncompiled loop: {times[True]:.3f} s of stepping (goal <= 1 s), {times[False] / times[True]:.1f}x "
              f"faster than the Python loop")


if __name__ == "__main__":
    main()
