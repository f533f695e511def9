"""The system of bodies (flexdyn.models.system) side by side with its references, in one run (issue 21).

    python benchmarks/bench_system.py [--python] [--beam3d] [--user] [--long]

1. The general assembly's overhead on the hub scene (examples/hub_torque_spinup.toml, 0-20 s): today's hub
   model (HubBeamModel) and the same hub as a system (a rigid hub of J_zz = 10 kg m^2 on a revolute joint
   with the hub's PD law and its feed-forward inertia J_hub + J_0 = 410.006 kg m^2, the beam fixed to it),
   each on the compiled loop (goal: the system at most 1.5x the hub model); with ``--python`` also both on
   the Python loop (each model's evaluate there runs its compiled kernels: the beam's in the hub model, the
   system's whole kernel in the system).
2. examples/rotor3.toml, 0-20 s, on the compiled loop (goal: at most 1 s of steps), with fresh and with kept
   tangents (``integrator.tangent``).
3. The same rotor at a slow spin-up (the PD reference to 0.3 rad/s in 15 s), where Exudyn's linear
   floating frame holds: flexdyn at h = 0.01 s, and Exudyn 1.13 with three ObjectFFRFreducedOrder blades
   on the same basis (each blade's 23 vectors of flexdyn's reduced body, the same mass matrix and linear
   stiffness) fixed to a rigid hub turning on a revolute joint with the same PD torque, at h = 0.01 s
   (goal: flexdyn at least 10x faster at equal accuracy).  Both against flexdyn at h = 0.0025 s (the
   converged run): the largest tip deflection error of each blade over 0-20 s.
4. "As a user runs it" (``--user``: this table alone): ``python -m flexdyn run SCENE --out DIR`` in a fresh
   process with its default outputs (history.csv, joints.csv, system.csv, summary.json, history.png) for
   examples/rotor3.toml and flexible_arm.toml (``--long``: and spacecraft_panels.toml, whose Python loop
   takes minutes), with numba's cache warm (this tree's) and for the rotor also fresh (an empty
   ``NUMBA_CACHE_DIR``: every kernel compiled).  Columns:
   the process's wall and CPU time; its run's set-up and its stepping with the outputs (summary.json's
   ``setup_s``, ``wall_s - setup_s``); the stepping alone (the same run through flexdyn.run without an
   output folder, in this process, the fastest of REPEAT; the spacecraft's once); the outputs (the
   difference); the rest of the process (imports, numba's cache loads, the scene, the plot).  Goal on the
   rotor: the process within ~2x of its stepping, the outputs at most ~1.5 s.
5. examples/rotor3_beam3d.toml (three 3D beam blades of 48 coordinates on the same motor), 0-2 s: on the
   Python loop, the only one a 3D beam body has in a system; against rotor3.toml over the same 2 s on both
   loops.  ``--beam3d`` runs this section alone.

Each row prints its wall time of steps (the run's wall time less its set-up: building the bodies, the
reduced bases and the kernels) and the set-up, its steps and Newton iterations, and the ratio to the
row it is measured against.  Runs go through flexdyn.run without an output folder (no files written).
"""

import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.analysis.simulate import run
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.scene.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
HUB = ROOT / "examples" / "hub_torque_spinup.toml"
ROTOR = ROOT / "examples" / "rotor3.toml"
ROTOR_BEAM3D = ROOT / "examples" / "rotor3_beam3d.toml"
SLOW = 0.3  #: the slow spin-up's final rate (rad/s)
COARSE = 0.1  #: flexdyn's coarse step on the slow rotor (s): its error still below Exudyn's
REPEAT = 3  #: runs of each compiled row (the fastest counts)

SYSTEM = """
[motion]
kind = "none"

[time]
end = 20.0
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
set = ["motion.kind='none'"]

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


def timed(scene, model, compiled=True, repeat=1):
    """``(result, steps' wall time, set-up)`` of a run (s): the fastest steps of ``repeat`` runs (the machine
    is shared; the set-up is the first run's, which builds the bodies)."""
    best = None
    for _ in range(repeat):
        result = run(scene, model=model, progress=False, compiled=compiled)
        s = result.summary
        steps = s["wall_s"] - s["setup_s"]
        best = (result, steps, s["setup_s"]) if best is None else (best[0], min(best[1], steps), best[2])
    return best


def row(name, result, steps_s, setup_s, reference=None):
    s = result.summary
    ratio = f"{steps_s / reference:8.2f}" if reference else f"{'':8s}"
    print(f"{name:58s} {steps_s:8.2f} {setup_s:7.2f} {s['steps']:6d} {s['newton_iterations']:7d} {ratio}")


def slow_rotor(folder, step):
    """examples/rotor3.toml with the motor's reference to SLOW rad/s (a file in ``folder``) at time step ``step``."""
    blade = (ROOT / "examples" / "rotor_blade.toml").as_posix()
    text = ROTOR.read_text().replace('scene = "rotor_blade.toml"', f'scene = "{blade}"')
    text = re.sub(r"reference = \{ kind = \"spinup\", omega = 6.0", f'reference = {{ kind = "spinup", omega = {SLOW}',
                  text)
    path = Path(folder) / "rotor3_slow.toml"
    path.write_text(text)
    return load_scene(path, [f"time.step={step}"])


def exudyn_rotor(system, end, step):
    """The rotor of ``system`` (the slow scene's flexdyn SystemModel) in Exudyn: ``(seconds, tips)``, the tips
    (n, 3, 3): each blade's tip (flexdyn's probe on Exudyn's modal coordinates, body frame) at t = 0 and each
    step."""
    import warnings

    warnings.filterwarnings("ignore", category=DeprecationWarning)  # Exudyn 1.13's renamed parameters
    import exudyn as exu
    import exudyn.itemInterface as eii
    import scipy.sparse as sparse
    from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface

    hub, blades = system.members[0], system.members[1:]
    blade = blades[0].body  # one body object for the three blades
    solid = blade.solid
    fem = FEMinterface()
    fem.nodes = {"Position": np.asarray(solid.X, dtype=float)}
    fem.massMatrix = sparse.kron(sparse.csr_matrix(solid.scalar_mass), sparse.eye(3), format="csr")
    fem.stiffnessMatrix = fem.massMatrix  # replaced below by the reduced linear stiffness
    fem.modeBasis = {"matrix": blade.fields.reshape(-1, blade.ndof), "type": "NormalModes"}
    cms = ObjectFFRFreducedOrderInterface(fem)
    cms.stiffnessMatrixReduced = np.array(blade.elastic.linear)  # Phi^T K Phi, flexdyn's

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    law = hub.joint.torque
    reference = law.reference
    ground = mbs.AddNode(eii.NodePointGround())
    n_hub = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6))
    I = hub.body.inertia
    o_hub = mbs.AddObject(eii.ObjectRigidBody(physicsMass=hub.body.mass, nodeNumber=n_hub,
                                              physicsInertia=[I[0, 0], I[1, 1], I[2, 2], I[1, 2], I[0, 2], I[0, 1]]))
    m_ground = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    for k in range(5):  # the revolute joint about z: x, y, z, rx, ry held
        m = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=n_hub, coordinate=k))
        mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[m_ground, m]))
    m_angle = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=n_hub, coordinate=5))

    # the PD law tau = J_ff w_ref' + kd (w_ref - w) + kp (theta_ref - theta): a spring and damper on the angle
    # (its Jacobian Exudyn's own) and a load of time alone
    mbs.AddObject(eii.CoordinateSpringDamper(markerNumbers=[m_ground, m_angle], stiffness=law.kp, damping=law.kd))

    def motor(mbs, t, load):
        return float(law.feedforward * reference.acceleration(t) + law.kd * reference.rate(t)
                     + law.kp * reference.angle(t))

    mbs.AddLoad(eii.LoadCoordinate(markerNumber=m_angle, load=0.0, loadUserFunction=motor))
    sensors = []
    for member in blades:
        at, R = member.attachment.x0, member.joint.orientation
        added = cms.AddObjectFFRFreducedOrder(mbs, positionRef=at, rotationMatrixRef=R)
        m_hub = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=o_hub, localPosition=list(at)))
        m_blade = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=added["nRigidBody"]))
        mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[m_hub, m_blade], constrainedAxes=[1] * 6,
                                             rotationMarker0=R.tolist(), rotationMarker1=np.eye(3).tolist()))
        sensors.append(mbs.AddSensor(eii.SensorNode(nodeNumber=added["nGenericODE2"], storeInternal=True,
                                                    outputVariableType=exu.OutputVariableType.Coordinates)))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = int(round(end / step))
    settings.timeIntegration.endTime = end
    settings.timeIntegration.generalizedAlpha.useNewmark = True  # beta = 1/4, gamma = 1/2: the trapezoidal rule
    settings.timeIntegration.generalizedAlpha.useIndex2Constraints = True
    settings.timeIntegration.verboseMode = 0
    settings.solutionSettings.writeSolutionToFile = False
    settings.solutionSettings.sensorsWritePeriod = step
    settings.displayComputationTime = settings.displayStatistics = False
    start = time.perf_counter()
    mbs.SolveDynamic(settings)
    seconds = time.perf_counter() - start
    modal = [mbs.GetSensorStoredData(s)[:, 1:] for s in sensors]  # t = 0, h, 2 h, ...
    return seconds, np.stack([blade.probe_history(x)[:, 0] for x in modal], axis=1)


def beam3d_rotor():
    """Section 5: the rotor of 3D beams on the Python loop, and rotor3 over the same 2 s on both loops."""
    two = ["time.end=2.0"]
    reduced_c = timed(load_scene(ROTOR, two), "system", repeat=REPEAT)
    reduced_p = timed(load_scene(ROTOR, two), "system", compiled=False)
    beam3d = timed(load_scene(ROTOR_BEAM3D, two), "system")  # the Python loop, and summary.json says why
    print("5. examples/rotor3_beam3d.toml, 0-2 s, h = 0.01 s (three 3D beams of 48 coordinates, 145 unknowns)")
    row("rotor3 (reduced blades), compiled loop", *reduced_c)
    row("rotor3 (reduced blades), Python loop  (x compiled)", *reduced_p, reference=reduced_c[1])
    row("rotor3_beam3d, Python loop  (x rotor3 compiled)", *beam3d, reference=reduced_c[1])
    print(f"   rotor3_beam3d's loop: {beam3d[0].summary['loop']}")


USER_SCENES = ("rotor3", "flexible_arm")  #: and with --long the spacecraft (its Python loop takes minutes)


def as_a_user_runs_it(folder, scene, fresh=False):
    """``(process wall, process CPU, set-up, run less set-up)`` (s) of ``python -m flexdyn run`` in a fresh
    process (``fresh``: on an empty numba cache); the CPU time (user and system) stands when the machine is
    shared."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    if fresh:
        env["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(dir=folder)
    out = Path(folder) / f"{scene}-{'fresh' if fresh else 'warm'}"
    before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    subprocess.run([sys.executable, "-m", "flexdyn", "run", str(ROOT / "examples" / f"{scene}.toml"), "--out",
                    str(out)], check=True, env=env, capture_output=True)
    wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    s = json.loads((out / "summary.json").read_text())
    return wall, cpu, s["setup_s"], s["wall_s"] - s["setup_s"]


def user_table(folder, long=False):
    print("4. as a user runs it: python -m flexdyn run SCENE --out DIR, default outputs, a fresh process (s)")
    print(f"{'scene':36s} {'process':>8s} {'cpu':>7s} {'setup':>7s} {'run':>7s} {'steps':>7s} {'outputs':>8s} "
          f"{'rest':>7s} {'x steps':>8s}")
    for scene in USER_SCENES + (("spacecraft_panels",) if long else ()):
        steps = timed(load_scene(ROOT / "examples" / f"{scene}.toml"), "system",
                      repeat=1 if scene == "spacecraft_panels" else REPEAT)[1]
        for fresh in ((False, True) if scene == "rotor3" else (False,)):
            wall, cpu, setup, ran = as_a_user_runs_it(folder, scene, fresh)
            name = f"{scene}, numba cache {'fresh' if fresh else 'warm'}"
            print(f"{name:36s} {wall:8.2f} {cpu:7.2f} {setup:7.2f} {ran:7.2f} {steps:7.2f} {ran - steps:8.2f} "
                  f"{wall - setup - ran:7.2f} {wall / steps:8.1f}")


def main():
    python = "--python" in sys.argv[1:]
    long = "--long" in sys.argv[1:]
    if "--user" in sys.argv[1:]:
        with tempfile.TemporaryDirectory() as folder:
            user_table(folder, long)
        return
    print(f"flexdyn {flexdyn.__version__}; wall times of steps (s), set-up (s) apart")
    print(f"{'run':58s} {'steps_s':>8s} {'setup_s':>7s} {'steps':>6s} {'newton':>7s} {'ratio':>8s}")
    if "--beam3d" in sys.argv[1:]:
        beam3d_rotor()
        return
    with tempfile.TemporaryDirectory() as folder:
        # 1. the hub scene
        beam = Path(folder) / "hub_beam.toml"  # the hub scene's beam, its [hub] table left to the joint
        beam.write_text(re.sub(r"\n\[hub\]\n.*?\n\n", "\n\n", HUB.read_text(), flags=re.S))
        path = Path(folder) / "hub_system.toml"
        path.write_text(SYSTEM.format(scene=beam.as_posix()))
        hub, system = load_scene(HUB), load_scene(path)
        hub_c = timed(hub, "beam", repeat=REPEAT)
        sys_c = timed(system, "system", repeat=REPEAT)
        print("1. examples/hub_torque_spinup.toml, 0-20 s, h = 0.01 s")
        row("hub model, compiled loop", *hub_c)
        row("system (rigid hub + beam), compiled loop  (x hub model)", *sys_c, reference=hub_c[1])
        gap = np.abs(hub_c[0].probes["tip"] - sys_c[0].probes["beam.tip"]).max()
        if python:
            hub_p = timed(hub, "beam", compiled=False)
            sys_p = timed(system, "system", compiled=False)
            row("hub model, Python loop", *hub_p)
            row("system, Python loop  (x hub model, Python loop)", *sys_p, reference=hub_p[1])
        print(f"   largest gap of the tip, system - hub model: {gap:.1e} m on a largest deflection of "
              f"{np.abs(hub_c[0].probes['tip']).max():.3f} m")
        # 2. the rotor
        rotor = timed(load_scene(ROTOR), "system", repeat=REPEAT)
        kept = timed(load_scene(ROTOR, ["integrator.tangent='kept'"]), "system", repeat=REPEAT)
        print("2. examples/rotor3.toml, 0-20 s, h = 0.01 s (three reduced blades of 23 coordinates, 70 unknowns)")
        row("rotor3, compiled loop  (x the goal, 1 s)", *rotor, reference=1.0)
        row("rotor3, compiled loop, integrator.tangent = 'kept'  (x 1 s)", *kept, reference=1.0)
        gap = max(np.abs(rotor[0].probes[n] - kept[0].probes[n]).max() for n in rotor[0].probes)
        print(f"   largest gap of the tips, kept - fresh tangent: {gap:.1e} m")
        # 3. the slow rotor against Exudyn
        converged = timed(slow_rotor(folder, 0.0025), "system")
        flex = {h: timed(slow_rotor(folder, h), "system", repeat=REPEAT) for h in (0.01, COARSE)}
        slow = slow_rotor(folder, 0.01)
        model = build_model(slow, "system", build_motion(slow))
        exu_s, exu_tips = exudyn_rotor(model, 20.0, 0.01)
        names = [f"blade{k}.tip" for k in (1, 2, 3)]
        reference = np.stack([converged[0].probes[n] for n in names], axis=1)  # every 0.0025 s
        print(f"3. the rotor spun up to {SLOW} rad/s in 15 s, 0-20 s")
        row("flexdyn, h = 0.0025 s (the converged run), compiled loop", *converged)
        row("flexdyn, h = 0.01 s, compiled loop", *flex[0.01])
        row(f"flexdyn, h = {COARSE} s, compiled loop", *flex[COARSE])
        print(f"{'Exudyn 1.13, ObjectFFRFreducedOrder, h = 0.01 s  (x flexdyn)':58s} {exu_s:8.2f} {'':7s} "
              f"{2000:6d} {'':7s} " + ", ".join(f"{exu_s / flex[h][1]:.1f} (h = {h})" for h in (0.01, COARSE)))
        size = np.abs(reference).max(axis=(0, 2))
        errors = [(f"flexdyn, h = {h}", np.stack([flex[h][0].probes[n] for n in names], axis=1), round(h / 0.0025))
                  for h in (0.01, COARSE)] + [("Exudyn, h = 0.01", exu_tips, 4)]
        for name, tips, every in errors:
            error = np.abs(tips - reference[::every][:len(tips)]).max(axis=(0, 2))
            print(f"   {name:17s} largest tip error per blade (m): " + ", ".join(f"{e:.2e}" for e in error)
                  + " on largest deflections of " + ", ".join(f"{s:.2e}" for s in size))
        user_table(folder, long)
    beam3d_rotor()
    print("goals: system <= 1.5x the hub model; rotor3 <= 1 s; flexdyn >= 10x faster than Exudyn at equal accuracy")


if __name__ == "__main__":
    main()
