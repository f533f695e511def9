"""The bodies and joints of a system scene (:class:`flexdyn.scene.system.SystemScene`).

Each body is built from its scene as the single-body path builds it, in a frame at rest that the
system moves (every frame term on, gravity left to the system, which folds it into the frames'
acceleration): ``beam`` (:class:`flexdyn.models.beam.BeamModel`), ``reduced``
(:class:`flexdyn.models.reduced.ReducedModel`), ``solid`` (:class:`flexdyn.models.solid.SolidModel`) and
``beam3d`` (:class:`flexdyn.models.beam3d.Beam3DModel`, the geometrically exact 3D beam, on the rotation
group: the system's accept moves its sections), on which a joint sits at a material point or a named
boundary's section (their ``attachment``; the 3D beam's point is on its reference line, its boundaries
``root`` and ``tip``), and ``rigid`` (:class:`flexdyn.models.rigid.RigidPart`, from ``mass``, ``center``,
``inertia`` or the mass properties of the body's solid mesh).  The planar beam turns about ``z`` only: every
joint above a beam turns about ``z`` (a fixed joint's orientation, a revolute joint's axis), no free joint is
above it nor a joint on a 3D flexible body (a solid's, a reduced body's or a 3D beam's section turns about any
axis), the ground turns about ``z`` and gravity lies in the plane.
"""

import json
import os

import numpy as np

from ...errors import SceneError
from ...kinematics import motion as motions
from ...scene import ledger
from ...scene.schema import BY_KEY
from ..protocol import FRAME_TERMS, Attachment
from ..rigid import RigidPart
from ..torque import TorqueLaw
from .joints import Fixed, Free, Revolute, Spring

__all__ = ["system_members"]

_BUILT = ("beam", "rigid", "reduced", "solid", "beam3d")
#: The bodies that keep a state of the run (the 3D beam's accepted section attitudes): one object per body.
_STATEFUL = ("beam3d",)
#: What a body's scene has that the system replaces: the run's tables, and the motion its joints give it.
_SKIPPED = ledger.BODY_RUN_TABLES + ("motion", "base")


def _orientation(turns):
    R = np.eye(3)
    for axis, angle in turns:
        R = R @ motions.axis_rotation(motions.unit(axis), angle)
    return R


def _about_z(R):
    return abs(R[2, 2] - 1.0) < 1e-12


def _law(drive):
    """The AxisSpin of an angle law ``{kind = "spinup" | "constant", omega, spinup_time}``."""
    if drive["kind"] == "spinup":
        return motions.SpinUp(drive["omega"], drive["spinup_time"])
    return motions.ConstantSpin(drive["omega"])


def _checked(spec, source):
    """The warnings about a body's scene, after its checks: the ledger on the body's kind (a key its model
    does not read: exit 2 naming the body and the key), its ``[hub]`` and ``loads.gravity`` refused."""
    scene, key = spec.scene, spec.key
    if spec.model not in _BUILT:
        raise SceneError(f"a {spec.model} body is not available in a system yet (bodies: {', '.join(_BUILT)})",
                         source=source, key=f"{key}.model")
    if scene is None:
        return []
    if scene.hub.torque != "prescribed":
        raise SceneError("a body's hub is a joint in a system: declare a revolute joint with a torque drive",
                         source=source, key=f"{key}.scene")
    if any(scene.loads.gravity):
        raise SceneError("gravity is the system's: give loads.gravity in the system scene, not the body's",
                         source=source, key=f"{key}.scene")
    for name in ("damping.alpha", "damping.beta", "damping.ratios", "initial.state"):  # not in frame_rows
        if scene.value(name) != BY_KEY[name].default:
            raise SceneError(f"{name} of a body's scene: a body of a system takes no structural damping or "
                             "quiet start yet", source=source, key=f"{key}.scene")
    _from_scene(lambda: ledger.check(scene, spec.model, skip=_SKIPPED), spec, source)
    tables = {k.partition(".")[0] for k in scene.given}
    unread = [t for t in ("motion", "base", *ledger.BODY_RUN_TABLES) if t in tables]
    if not unread:
        return []
    return [f"body {spec.name!r}: its scene's {', '.join(f'[{t}]' for t in unread)} "
            f"{'is' if len(unread) == 1 else 'are'} not read (the system's joints and ground move it, its run "
            "tables are the system's; summary.json lists the run tables' keys under unused)"]


def _body(spec, source):
    scene = spec.scene
    if spec.model == "beam":
        return _from_scene(lambda: _beam(scene), spec, source)
    if spec.model == "reduced":
        return _from_scene(lambda: _reduced(scene), spec, source)
    if spec.model == "solid":
        return _from_scene(lambda: _solid(scene), spec, source)
    if spec.model == "beam3d":
        return _from_scene(lambda: _beam3d(scene), spec, source)
    if spec.mass is not None:
        inertia = np.asarray(spec.inertia, dtype=float)
        return RigidPart(spec.mass, np.diag(inertia) if inertia.ndim == 1 else inertia, spec.center,
                         torque=spec.torque)

    def rigid():
        from ..solid import SolidModel

        solid = SolidModel.from_scene(scene, motions.NoMotion())
        mass, center, inertia = solid.mass_properties()
        x0 = scene.root_x
        probes = {k: (at if isinstance(at, tuple) else (x0 + at, 0.0, 0.0)) for k, at in scene.probes.items()}
        return RigidPart(mass, inertia, center, size=solid.size, probes=probes, geometry=solid.vtk_geometry())

    return _from_scene(rigid, spec, source)


def _beam(scene):
    from ..beam import BeamModel

    return BeamModel.from_scene(scene, motions.NoMotion(), frame_terms=FRAME_TERMS)


def _solid(scene):
    from ..solid import SolidModel

    return SolidModel.from_scene(scene, motions.NoMotion(), FRAME_TERMS)


def _beam3d(scene):
    from ..beam3d import Beam3DModel

    return Beam3DModel.from_scene(scene, motions.NoMotion(), frame_terms=FRAME_TERMS)


def _reduced(scene):
    from ..reduced import ReducedModel

    return ReducedModel.from_scene(scene, motions.NoMotion(), frame_terms=FRAME_TERMS)


def _from_scene(make, spec, source):
    try:
        return make()
    except SceneError as exc:
        where = f" ({exc.source}: {exc.key})" if exc.key else f" ({exc.source})"
        raise SceneError(f"body {spec.name!r}: {exc.message}{where}", source=source, key=f"{spec.key}.scene") from None


def _joint(spec, scene):
    source = scene.source
    R = _orientation(spec.turns)
    drive, initial = spec.drive, spec.initial
    if spec.kind == "fixed":
        return Fixed(R)
    if spec.kind == "free":
        return Free(R, spec.name, initial.get("position", (0.0, 0.0, 0.0)), initial.get("velocity", (0.0, 0.0, 0.0)),
                    initial.get("angular_velocity", (0.0, 0.0, 0.0)))
    axis = motions.unit(spec.axis)
    kind = drive["kind"]
    if kind in ("spinup", "constant"):
        return Revolute(axis, R, spec.name, law=_law(drive))
    torque = None
    if kind == "spring":
        torque = Spring(drive.get("stiffness", 0.0), drive.get("damping", 0.0), drive.get("angle0", 0.0))
    elif kind == "torque":
        law = drive["law"]
        if law == "constant":
            torque = TorqueLaw("constant", value=float(drive.get("value", 0.0)))
        elif law == "table":
            path = os.path.join(scene.base_dir, drive["table"])
            try:
                data = np.genfromtxt(path, delimiter=",", names=True)
                torque = TorqueLaw("table", times=np.atleast_1d(data["t"]), torques=np.atleast_1d(data["torque"]))
            except (OSError, ValueError, TypeError) as exc:
                raise SceneError(f"cannot read the torque table (columns t,torque): {exc}", source=source,
                                 key=f"{spec.key}.drive.table") from None
        else:
            feedforward = drive.get("feedforward", 0.0)
            if isinstance(feedforward, bool) or not isinstance(feedforward, (int, float)):
                raise SceneError("expected the feed-forward inertia (kg m^2, a number)", source=source,
                                 key=f"{spec.key}.drive.feedforward")
            torque = TorqueLaw("pd", reference=_law(drive["reference"]), kp=float(drive.get("kp", 0.0)),
                               kd=float(drive.get("kd", 0.0)), feedforward=float(feedforward))
    return Revolute(axis, R, spec.name, torque=torque, angle=initial.get("angle", 0.0), rate=initial.get("rate", 0.0))


def system_members(scene, motion):
    """``(members, warnings)`` of :class:`flexdyn.models.system.SystemModel` for a
    :class:`flexdyn.scene.system.SystemScene`; ``motion`` is the ground's.
    Bodies of one model on equal scenes (three identical blades) share one body object, built once, unless
    the body keeps a state of the run (:data:`_STATEFUL`: the 3D beam's accepted section attitudes)."""
    source = scene.source
    bodies, warnings, built = {}, [], {}
    for spec in scene.bodies:
        same = None if spec.scene is None or spec.model in _STATEFUL else (
            spec.model, json.dumps(spec.scene.to_dict(), sort_keys=True, default=str))
        warnings += _checked(spec, source)
        if same not in built or same is None:
            built[same] = _body(spec, source)
        bodies[spec.name] = built[same]
    index = {spec.name: i for i, spec in enumerate(scene.bodies)}
    members = []
    for spec, joint in zip(scene.bodies, scene.joints):
        body = bodies[spec.name]
        if joint.parent == "ground":
            if isinstance(joint.at, dict):
                raise SceneError("the ground has no named boundaries; give a point [x, y, z]", source=source,
                                 key=f"{joint.key}.at")
            attachment = Attachment(np.asarray(joint.at, dtype=float), *(np.zeros((3, 0)),) * 3)
        else:
            attachment = bodies[joint.parent].attachment(joint.at, source=source, key=f"{joint.key}.at")
        members.append((spec.name, body, _joint(joint, scene), index.get(joint.parent, -1), attachment))
    _planar(scene, motion, members)
    return members, tuple(warnings)


def _planar(scene, motion, members):
    """Refuse a beam whose frame could turn about another axis than ``z`` (the planar beam reads ``omega_z``)."""
    for k, spec in enumerate(scene.bodies):
        if spec.model != "beam":
            continue
        up = k
        while up >= 0:
            _, _, joint, parent, _ = members[up]
            js = scene.joints[up]
            if joint.kind == "free":
                raise SceneError(f"the planar beam {spec.name!r} turns about z only: joint {js.name!r} above it is "
                                 "free", source=scene.source, key=f"{js.key}.kind")
            if parent >= 0 and members[up][4].G[:2].any():
                raise SceneError(f"the planar beam {spec.name!r} turns about z only: joint {js.name!r} above it sits "
                                 f"on the 3D body {js.parent!r}, whose section turns about any axis",
                                 source=scene.source, key=f"{js.key}.parent")
            if not _about_z(joint.orientation) or joint.kind == "revolute" and abs(abs(joint.axis[2]) - 1.0) > 1e-12:
                raise SceneError(f"the planar beam {spec.name!r} turns about z only: joint {js.name!r} above it must "
                                 "turn about z (its axis and orientation)", source=scene.source,
                                 key=f"{js.key}.orientation")
            up = parent
        if not isinstance(motion, motions.AxisSpin) or abs(abs(motion.axis[2]) - 1.0) > 1e-12:
            raise SceneError(f"the planar beam {spec.name!r} needs the ground to turn about z", source=scene.source,
                             key="motion.axis")
        if scene.loads.gravity[2]:
            raise SceneError(f"the planar beam {spec.name!r} takes gravity in its plane (X, Y)", source=scene.source,
                             key="loads.gravity")
