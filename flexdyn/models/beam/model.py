"""Planar Timoshenko beam on a spinning base: the generalized forces of Eq. (67).

The beam lies along the body ``x`` axis from its root, in the plane of
rotation; ``y = z x x`` is lateral in that plane and ``z`` the rotation axis.
A point of the centre line at arc length ``s`` from the root sits at
``X(s) = c R + s`` from the rotation axis along ``x`` (``R`` the root radius,
``c = +1`` for a beam pointing outward, ``-1`` inward), so the inertia bracket
of Eq. (67) reads, with ``X + u`` in place of the paper's ``x + u``
(ERRATA: root off the axis),

    a_x = u'' - w' v - w^2 (X + u) - 2 w v'
    a_y = v'' + w' (X + u) - w^2 v + 2 w u'

(time derivatives), and the residual is ``-(Q* + Q^E)`` of Eq. (50):

    R_j = int rho A (a_x du/dq_j + a_y dv/dq_j) ds
        + int I_m (v_b'' + w') dv_b'/dq_j ds                   (rotary inertia)
        + int EA eps (1 + u') du'/dq_j + EA eps v' dv'/dq_j ds   (Green strain)
        + int EI v_b'' dv_b''/dq_j + kGA v_s' dv_s'/dq_j ds

with ``eps = u' + u'^2/2 + v'^2/2`` and ``v = v_b + v_s``; the two axial
brackets are the corrected ones of ERRATA, Eq. (67).  The linear theory
(``strain = "linear"``) keeps ``eps = u'`` and the inertia terms.

All terms but the axial one are linear in the coordinates; their matrices are
assembled once and scaled by ``w(t)``, ``w'(t)`` and ``w(t)^2`` each step.
"""

import math

import numpy as np

from ...solvers.equilibrium import deflected_equilibrium
from ...solvers.linalg import serial_blas
from ...errors import SceneError
from ..damping import structural_damping
from ..protocol import FRAME_TERMS, Attachment, DisplacementCoordinates, FrameRows, driven_terms
from ...kinematics.translation import ConstantAcceleration
from . import kernels
from .span import FiniteElementSpan, ModalSpan, support_constraints

__all__ = ["Section", "BeamModel", "TERMS"]

#: Names of the generalized-force terms a beam model can assemble.
TERMS = (
    "relative_inertia",
    "rotary_inertia",
    "coriolis",
    "centrifugal_r0",
    "centrifugal_d",
    "euler_r0",
    "euler_d",
    "elastic_axial",
    "elastic_bending",
    "shear",
    "applied_load",
    "base_translation",
    "gravity",
)


class Section:
    """Cross-section and material constants of a uniform beam.

    Parameters
    ----------
    density, young, shear_modulus : float
        rho (kg/m^3), E (Pa), G (Pa).
    area, inertia : float
        A (m^2) and I_z (m^4), Table 1.
    shear_coefficient : float
        Timoshenko k (5/6 for a rectangle).
    depth : float, optional
        Depth of the section in the plane of rotation (m): the extreme fibres lie at ``y = +-depth/2``.
    depth_from : str
        Where ``depth`` comes from (it goes into a run's summary beside the stresses).
    """

    def __init__(self, density, young, shear_modulus, area, inertia, shear_coefficient=5 / 6, depth=None,
                 depth_from="given"):
        self.young, self.shear_modulus = young, shear_modulus
        self.shear_coefficient, self.depth, self.depth_from = shear_coefficient, depth, depth_from
        self.rhoA = density * area
        self.rhoI = density * inertia  # I_m of Eq. (67)
        self.EA = young * area
        self.EI = young * inertia
        self.kGA = shear_coefficient * shear_modulus * area


class BeamModel(DisplacementCoordinates):
    """Residual and tangents of the planar beam, Eq. (67), on an assumed-mode span.

    Parameters
    ----------
    span : FiniteElementSpan or ModalSpan
        The assumed deflection forms and the quadrature.
    section : Section
        Section constants.
    motion : flexdyn.kinematics.motion.AxisSpin
        Prescribed spin of the base about ``z`` (its axis plus or minus z: the rate about +z is
        ``axis[2] rate(t)``).
    root_offset : float
        ``c R``: signed distance of the root from the rotation axis along the beam (m).
    strain : {"green", "linear"}
        Green strain (geometric stiffening) or the linear theory.
    drop : iterable of str
        Terms to leave out on purpose (names in :data:`TERMS`, or the scene's
        ``shear``, ``euler_r0`` ...).
    probes : dict
        Name -> arc length ``s`` (m) of points whose displacements are reported.
    tip_force, line_load : (2,) array_like
        Applied loads in body components (x, y): a force at the tip (N) and a
        uniform load along the span (N/m), fixed in the body frame; they give the
        generalized applied forces ``Q_j`` of Eqs. (36) and (39).
    gravity : (3,) array_like
        Gravitational acceleration (m/s^2), inertial components, turned into the
        body frame by ``A(t)``; with the base acceleration ``A r_G''`` of the motion
        it loads the beam by ``rho A (A r_G'' - A g)`` (its in-plane part).
    frame_terms : iterable of str, optional
        The frame's inertia terms to assemble (names in
        :data:`flexdyn.models.protocol.FRAME_TERMS`); default: those the motion drives
        (:func:`flexdyn.models.protocol.driven_terms`).  A frame whose motion is an
        unknown (a hub) names them.

    The coordinates are the amplitudes of the assumed forms (kind ``"displacement"``,
    scale 1 m, the finite elements' slope coordinates included).
    """

    #: the structural damping of a run (:mod:`flexdyn.models.damping`; set by ``from_scene``), or None
    damping = None

    def __init__(self, span, section, motion, root_offset=0.0, strain="green", drop=(), probes=None,
                 tip_force=(0.0, 0.0), line_load=(0.0, 0.0), gravity=(0.0, 0.0, 0.0), frame_terms=None):
        self.span, self.section, self.motion = span, section, motion
        self._turn = float(motion.axis[2])  # +1 or -1: the motion's rate about +z per unit of its rate
        self.strain, self.root_offset = strain, float(root_offset)
        drop = set(drop)
        sizes = [span.n[f] if f in span.fields else 0 for f in ("u", "vb", "vs")]
        self.ndof = sum(sizes)
        self.slices = dict(zip(("u", "vb", "vs"), _slices(sizes)))

        def matrix(field, k):
            out = np.zeros((span.s.size, self.ndof))
            if field in span.fields:
                out[:, self.slices[field]] = span.at_quadrature[field, k]
            return out

        w, X = span.w, root_offset + span.s
        Nu, Nv = matrix("u", 0), matrix("vb", 0) + matrix("vs", 0)
        self._Du, self._Dv = matrix("u", 1), matrix("vb", 1) + matrix("vs", 1)
        Tb, Cb, Ds = matrix("vb", 1), matrix("vb", 2), matrix("vs", 1)
        self._Nu, self._Nv, self._w = Nu, Nv, w
        s = section
        mass_d = s.rhoA * (_gram(Nu, w, Nu) + _gram(Nv, w, Nv))
        swirl = s.rhoA * (_gram(Nv, w, Nu) - _gram(Nu, w, Nv))

        frame = driven_terms(motion) if frame_terms is None else {t: t in frame_terms for t in FRAME_TERMS}
        active = {
            **frame,
            "relative_inertia": True,
            "rotary_inertia": s.rhoI > 0 and "vb" in span.fields,
            "elastic_axial": "u" in span.fields or "vb" in span.fields,
            "elastic_bending": "vb" in span.fields,
            "shear": "vs" in span.fields,
            "applied_load": any(tip_force) or any(line_load),
            "gravity": any(gravity),
        }
        self.terms = tuple(t for t in TERMS if active[t] and t not in drop)
        on = set(self.terms)

        n = self.ndof
        zero_m, zero_v = np.zeros((n, n)), np.zeros(n)
        self.mass = (mass_d if "relative_inertia" in on else zero_m) + (
            s.rhoI * _gram(Tb, w, Tb) if "rotary_inertia" in on else zero_m
        )
        self.gyroscopic = 2 * swirl if "coriolis" in on else zero_m  # times w
        self.softening = mass_d if "centrifugal_d" in on else zero_m  # times -w^2
        self.centrifugal_load = s.rhoA * Nu.T @ (w * X) if "centrifugal_r0" in on else zero_v
        self.euler_stiffness = swirl if "euler_d" in on else zero_m  # times w'
        self.euler_load = (s.rhoA * Nv.T @ (w * X) if "euler_r0" in on else zero_v) + (
            s.rhoI * Tb.T @ w if "rotary_inertia" in on else zero_v
        )
        self.linear_stiffness = (s.EI * _gram(Cb, w, Cb) if "elastic_bending" in on else zero_m) + (
            s.kGA * _gram(Ds, w, Ds) if "shear" in on else zero_m
        )
        self._axial = "elastic_axial" in on
        if self._axial and strain == "linear":
            self.linear_stiffness = self.linear_stiffness + s.EA * _gram(self._Du, w, self._Du)
            self._axial = False
        self._wEA = w * s.EA
        self.gravity = np.asarray(gravity, dtype=float)
        self._frame_loads = "base_translation" in on or "gravity" in on
        self._translation = np.stack([s.rhoA * Nu.T @ w, s.rhoA * Nv.T @ w])  # times (a_x, a_y)
        tip = np.array([span.length])
        self.applied_load = zero_v.copy()
        # the loads' resultant (N, body x and y) and moment about z through the frame origin, c + d . q (N m):
        # what a hub or a free frame carries (flexdyn.models.hub)
        self.load_resultant, self.load_moment = np.zeros(2), (0.0, zero_v.copy())
        if "applied_load" in on:
            tip_u, tip_v = self._field_at("u", tip)[0], (self._field_at("vb", tip) + self._field_at("vs", tip))[0]
            self.applied_load = (tip_force[0] * tip_u + tip_force[1] * tip_v
                                 + line_load[0] * Nu.T @ w + line_load[1] * Nv.T @ w)
            self.load_resultant = np.asarray(tip_force, dtype=float) + np.asarray(line_load, dtype=float) * w.sum()
            self.load_moment = (tip_force[1] * (root_offset + span.length) + line_load[1] * w @ X,
                                tip_force[1] * tip_u - tip_force[0] * tip_v
                                + line_load[1] * Nu.T @ w - line_load[0] * Nv.T @ w)

        self.compiled = kernels.available
        nu = self.slices["u"].stop
        Du, Dv = self._Du[:, :nu].copy(), self._Dv[:, nu:].copy()
        self._packed = (np.stack([self.linear_stiffness, self.softening, self.euler_stiffness,
                                  self.mass, self.gyroscopic]),
                        np.stack([self.euler_load, self.centrifugal_load, self.applied_load]),
                        nu if self._axial else -1, Du, Dv, self._wEA)
        self._run_packed = self._packed  # with the run's damping, if any (damp)

        names = list((probes or {}).keys())
        at = np.array([probes[k] for k in names], dtype=float)
        self.probe_names = names
        self._probes = np.vstack([self._field_at("u", at), self._field_at("vb", at) + self._field_at("vs", at)])
        self._displacements = np.vstack([Nu, Nv])

    @classmethod
    def from_scene(cls, scene, motion, frame_terms=None):
        """Build the model a scene describes (``[body]``, ``[material]``, ``[beam]``, ``[terms]``);
        ``frame_terms`` as in the constructor."""
        b = scene.body
        missing = [f"body.{name}" for name in ("length", "area", "inertia") if getattr(b, name) is None]
        if missing:
            raise SceneError(f"the beam path needs {', '.join(missing)} (this scene gives only a solid.mesh: "
                             "run it with --model solid)", source=scene.source, key=missing[0])
        drop = set(scene.terms.drop)
        fields = ("u", "vb") if "shear" in drop else ("u", "vb", "vs")
        constraints = support_constraints(scene.supports.root, scene.supports.tip, b.length)
        if scene.beam.basis == "fe":
            kw = {"intorder": 2 * scene.beam.quadrature - 1} if scene.beam.quadrature else {}
            span = FiniteElementSpan(b.length, scene.beam.elements, constraints, fields,
                                     axial_degree=scene.beam.axial_degree, **kw)
        else:
            kw = {"points": scene.beam.quadrature} if scene.beam.quadrature else {}
            span = ModalSpan(b.length, scene.beam.modes, constraints, fields, **kw)
        # the one section consistent with both A and I of the beam (the solid's default square of the
        # same EI is another body, of another area): a rectangle of depth sqrt(12 I/A) in the plane of rotation
        depth = math.sqrt(12.0 * b.inertia / b.area)
        section_ = Section(
            scene.material.density,
            scene.material.young,
            scene.shear_modulus,
            b.area,
            b.inertia,
            b.shear_coefficient,
            depth,
            "the rectangle of body.area and body.inertia, depth sqrt(12 I/A) (the scene names no section shape)",
        )
        for name, at in scene.probes.items():
            if isinstance(at, tuple):
                raise SceneError("a point probe needs the solid path; the beam path has probes at s",
                                 source=scene.source, key=f"probes.{name}.point")
        model = cls(span, section_, motion, scene.root_x, scene.terms.strain, drop, scene.probes,
                    scene.loads.tip_force[:2], scene.loads.line_load[:2], scene.loads.gravity, frame_terms)
        model.damp(structural_damping(model, scene.damping, scene.source))
        return model

    def _field_at(self, field, s, derivative=0):
        out = np.zeros((len(s), self.ndof))
        if field in self.span.fields and len(s):
            out[:, self.slices[field]] = self.span.evaluate(field, s, derivative)
        return out

    # -- the model interface used by the integrators ---------------------------------

    def residual(self, t, q, v, a):
        """Residual ``-(Q* + Q^E)`` of Eq. (50) at time t (N per coordinate), with the structural damping."""
        return self._evaluate(q, v, a, None, *self._prescribed(t), damped=True)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual and ``cq dR/dq + cv dR/dv + ca dR/da`` (a dense matrix; None when ``tangent`` is False).

        Runs the compiled kernel when numba is present, else :meth:`evaluate_reference`.
        """
        r, J = self._evaluate_at(*self._prescribed(t), q, v, a, cq, cv, ca, damped=True)
        return r, (J if tangent else None)

    def evaluate_in_frame(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """:meth:`evaluate` in a frame state given rather than prescribed (a
        :class:`flexdyn.kinematics.motion.FrameState`): a frozen speed for the modes, or a hub
        whose speed is an unknown. The planar beam turns about ``z``: it reads ``omega[2]`` and
        ``omega_dot[2]``."""
        load = self._frame_load(frame.base_acceleration, frame.attitude) if self._frame_loads else None
        r, J = self._evaluate_at(frame.omega[2], frame.omega_dot[2], load, q, v, a, cq, cv, ca)
        return r, (J if tangent else None)

    def frame_rows(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """The beam as a body of a system (:class:`flexdyn.models.protocol.FrameRows`), built with every
        frame term (``frame_terms=FRAME_TERMS``) and no gravity of its own (the system folds gravity
        into ``frame.base_acceleration``).  The frame turns about ``z`` (the system refuses others).

        With the first moment ``s = s0 + B q`` (``B`` the translation rows), ``J(q) = J_0 + 2 c.q + q.S q``
        the inertia about ``z``, ``p = c + S q`` and ``g = e + E q`` (the hub's pieces,
        :mod:`flexdyn.models.hub`), Eq. (51) on the frame's partial velocities gives

            F_xy = m a0_xy + B q'' + 2 w k x B q' + w' k x s - w^2 s - F_load,   F_z = m a0_z,
            M_z  = w' J(q) + 2 w p.q' + g.q'' + (s x a0)_z - M_load(q),          M_xy = (s_y, -s_x) a0_z,

        the free beam's rows (:mod:`flexdyn.models.free_beam`) in body components.
        """
        if not self._frame_loads or self.gravity.any() and "gravity" in self.terms:
            raise ValueError("a system's beam is built with base_translation and without gravity")
        r, J = self.evaluate_in_frame(frame, q, v, a, cq, cv, ca, tangent)
        w, wd, e = frame.omega[2], frame.omega_dot[2], frame.base_acceleration
        B, S = self._translation, _TURN
        m, s0, J0 = self._frame_constants
        s, Bv, Ba = s0 + B @ q, B @ v, B @ a
        p = self.centrifugal_load + self.softening @ q
        g = self.euler_load + self.euler_stiffness @ q
        inertia = J0 + 2.0 * self.centrifugal_load @ q + q @ self.softening @ q
        moment, arm = self.load_moment
        F = m * e[:2] + Ba + 2.0 * w * (S @ Bv) + wd * (S @ s) - w * w * s - self.load_resultant
        W = np.array([F[0], F[1], m * e[2], s[1] * e[2], -s[0] * e[2],
                      wd * inertia + 2.0 * w * (p @ v) + g @ a + s[0] * e[1] - s[1] * e[0] - moment - arm @ q])
        if not tangent:
            return FrameRows(r, None, W, None, None, None)
        n = self.ndof
        WJ = np.zeros((6, n))
        WJ[:2] = cq * (wd * S @ B - w * w * B) + cv * 2.0 * w * S @ B + ca * B
        WJ[3] = cq * e[2] * B[1]
        WJ[4] = -cq * e[2] * B[0]
        WJ[5] = (cq * (2.0 * wd * p + 2.0 * w * (self.softening @ v) + self.euler_stiffness.T @ a - arm
                       + e[1] * B[0] - e[0] * B[1]) + cv * 2.0 * w * p + ca * g)
        rs = np.zeros((n, 9))
        rs[:, 2] = self.gyroscopic @ v - 2.0 * w * p
        rs[:, 5] = g
        rs[:, 6:8] = B.T
        Ws = np.zeros((6, 9))
        Ws[:2, 2] = 2.0 * (S @ Bv) - 2.0 * w * s
        Ws[:2, 5] = S @ s
        Ws[:2, 6:8] = m * np.eye(2)
        Ws[2, 8] = m
        Ws[3, 8], Ws[4, 8] = s[1], -s[0]
        Ws[5, 2] = 2.0 * (p @ v)
        Ws[5, 5] = inertia
        Ws[5, 6], Ws[5, 7] = -s[1], s[0]
        return FrameRows(r, J, W, WJ, rs, Ws)

    def frame_kernel(self):
        """:meth:`frame_rows` compiled: ``(kind, data, header)`` of
        :func:`flexdyn.models.beam.kernels.beam_arrays`, or why not."""
        if not kernels.available:
            return "numba is not installed"
        if not self._frame_loads or self.gravity.any() and "gravity" in self.terms:
            return "a system's beam is built with base_translation and without gravity"
        m, s0, J0 = self._frame_constants
        return kernels.beam_arrays(self._packed, self._translation, m, s0, J0, self.load_resultant,
                                          self.load_moment)

    @property
    def _frame_constants(self):
        """``(m, s0, J_0)``: the mass (kg), the undeformed first moment (kg m, body x and y) and the
        moment of inertia about ``z`` (kg m^2, rotary inertia included) of the undeformed beam."""
        span, section = self.span, self.section
        X = self.root_offset + span.s
        rotary = section.rhoI * span.w.sum() if "rotary_inertia" in self.terms else 0.0
        return (section.rhoA * span.w.sum(), np.array([section.rhoA * span.w @ X, 0.0]),
                float(section.rhoA * span.w @ (X * X) + rotary))

    def attachment(self, at, source=None, key=None):
        """A joint on the centre line (:class:`flexdyn.models.protocol.Attachment`): at a point
        ``[x, 0, 0]`` with ``x`` between root and tip, or ``{"boundary": "root" | "tip"}``; the point
        moves with ``(u, v)`` there and turns with the section's rotation ``v_b'`` about ``z``."""
        x0 = self.root_offset
        if isinstance(at, dict):
            names = {"root": 0.0, "tip": self.span.length}
            if at.get("boundary") not in names:
                raise SceneError(f"a beam's boundaries are 'root' and 'tip', got {at!r}", source=source, key=key)
            s = names[at["boundary"]]
        else:
            x, y, z = (float(c) for c in at)
            s = x - x0
            if y or z or not -1e-12 <= s <= self.span.length + 1e-12:
                raise SceneError(f"the point {list(at)} is off the beam's centre line (x from {x0:g} to "
                                 f"{x0 + self.span.length:g} m, y = z = 0)", source=source, key=key)
            s = min(max(s, 0.0), self.span.length)
        point = np.array([s])
        N = np.zeros((3, self.ndof))
        N[0] = self._field_at("u", point)[0]
        N[1] = (self._field_at("vb", point) + self._field_at("vs", point))[0]
        G, S = np.zeros((3, self.ndof)), np.zeros((3, self.ndof))
        G[2] = self._field_at("vb", point, 1)[0]
        S[0] = self._field_at("u", point, 1)[0]
        return Attachment(np.array([x0 + s, 0.0, 0.0]), N, G, S)

    def _prescribed(self, t):
        """``(w, wd, load)`` of the prescribed motion at ``t``: the rate about ``+z`` (rad/s), its rate
        (rad/s^2) and the in-plane frame load (:meth:`frame_acceleration`, None when the scene has none)."""
        m, c = self.motion, self._turn
        load = self.frame_acceleration(t) if self._frame_loads else None
        return c * m.rate(t), c * m.acceleration(t), load

    def _evaluate_at(self, w, wd, load, q, v, a, cq, cv, ca, damped=False):
        """Residual and tangent at spin rate ``w``, its rate ``wd`` and the in-plane frame load
        ``load`` (:meth:`frame_acceleration`, None when the scene has none); ``damped``: with the run's
        structural damping (:meth:`damp`)."""
        if not self.compiled:
            return self._evaluate(q, v, a, (cq, cv, ca), w, wd, load, damped)
        n = self.ndof  # the kernel leaves J unwritten when its coefficients are zero, which is J = 0
        r, J = np.empty(n), (np.empty if cq or cv or ca else np.zeros)((n, n))
        contiguous = np.ascontiguousarray
        kernels.evaluate(contiguous(q, float), contiguous(v, float), contiguous(a, float),
                         w, wd, cq, cv, ca, *(self._run_packed if damped else self._packed), r, J)
        if load is not None:
            r += load @ self._translation
        return r, J

    def compiled_kernel(self):
        """``(kernel, data, header)`` for the compiled time loop (:mod:`flexdyn.solvers.compiled`),
        or a sentence saying why this model has none: spin laws without a compiled form (tables,
        callables) run on the Python loop."""
        parameters = self.motion.spin_parameters()
        if kernels.evaluate_packed is None:
            return "numba is not installed"
        if parameters is None:
            return f"the motion {type(self.motion).__name__} has no compiled form"
        if self._turn != 1.0:
            return "a spin about -z has no compiled form"
        translating = "base_translation" in self.terms
        if translating and not isinstance(self.motion.path, ConstantAcceleration):
            return f"the base motion {type(self.motion.path).__name__} has no compiled form"
        frame = None
        if self._frame_loads:  # the origin's acceleration and gravity, inertial, as frame_acceleration uses them
            origin = self.motion.path.acceleration(0.0) if translating else np.zeros(3)
            gravity = self.gravity if "gravity" in self.terms else np.zeros(3)
            frame = np.concatenate([self.motion.axis, origin, gravity, self._translation.ravel()])
        return (kernels.evaluate_packed, *kernels.pack(self._run_packed, parameters, frame))

    def damp(self, damping):
        """Take the structural damping of a run (a :class:`flexdyn.models.damping.StructuralDamping` or None):
        :meth:`evaluate` (the prescribed motion's residual, compiled kernel included) adds ``C v``; the frame
        states handed in (:meth:`evaluate_in_frame`: modes, a hub) stay undamped."""
        self.damping = damping
        self._run_packed = self._packed if damping is None else (
            np.concatenate([self._packed[0], np.asarray(damping.C, float)[None]]), *self._packed[1:])

    def frame_acceleration(self, t):
        """In-plane body components of ``A r_G'' - A g`` (m/s^2): the base's translation and gravity."""
        return self._frame_load(self.motion.base_acceleration(t), self.motion.attitude(t))

    def _frame_load(self, base_acceleration, attitude):
        e = base_acceleration if "base_translation" in self.terms else np.zeros(3)
        if "gravity" in self.terms:
            e = e - attitude @ self.gravity
        return e[:2]

    def evaluate_reference(self, t, q, v, a, cq, cv, ca):
        """The numpy form of :meth:`evaluate`: the readable oracle of the compiled kernel."""
        return self._evaluate(q, v, a, (cq, cv, ca), *self._prescribed(t), damped=True)

    def _evaluate(self, q, v, a, coefficients, w, wd, load, damped=False):
        stiffness = self.linear_stiffness - (w * w) * self.softening + wd * self.euler_stiffness
        r = (
            self.mass @ a
            + w * (self.gyroscopic @ v)
            + stiffness @ q
            + wd * self.euler_load
            - (w * w) * self.centrifugal_load
            - self.applied_load
        )
        if load is not None:
            r += load @ self._translation
        damping = self.damping if damped else None
        if damping is not None:
            r += damping.C @ v
        if self._axial:
            du, dv = self._Du @ q, self._Dv @ q
            stretch = 1.0 + du
            force = self._wEA * (du + 0.5 * du * du + 0.5 * dv * dv)  # w EA eps
            r += self._Du.T @ (force * stretch) + self._Dv.T @ (force * dv)
        if coefficients is None:
            return r, None
        cq, cv, ca = coefficients
        J = cq * stiffness + (cv * w) * self.gyroscopic + ca * self.mass
        if damping is not None:
            J += cv * damping.C
        if self._axial:
            g = stretch[:, None] * self._Du + dv[:, None] * self._Dv
            J += cq * (g.T @ (self._wEA[:, None] * g)
                       + self._Du.T @ (force[:, None] * self._Du)
                       + self._Dv.T @ (force[:, None] * self._Dv))
        return r, J

    # -- what runs report --------------------------------------------------------------

    def probe(self, q):
        """Body-frame displacements ``(u, v, w)`` of each probe, shape (n_probes, 3), m."""
        out = np.zeros((len(self.probe_names), 3))
        out[:, :2] = (self._probes @ q).reshape(2, -1).T
        return out

    def probe_history(self, Q):
        """:meth:`probe` of each row of ``Q`` (m, ndof): shape (m, n_probes, 3)."""
        out = np.zeros((len(Q), len(self.probe_names), 3))
        out[:, :, :2] = (Q @ self._probes.T).reshape(len(Q), 2, len(self.probe_names)).transpose(0, 2, 1)
        return out

    def max_displacement_history(self, Q):
        """:meth:`max_displacement` of each row of ``Q`` (m, ndof), shape (m,)."""
        if kernels.largest_displacements is None:
            return np.array([self.max_displacement(q) for q in Q])
        out = np.empty(len(Q))
        kernels.largest_displacements(Q, self._displacements, out)
        return out

    @property
    def frame_motion(self):
        """The prescribed motion: the body frame follows it."""
        return self.motion

    @property
    def size(self):
        """The span (m): the default displacement bound."""
        return self.span.length

    def max_displacement(self, q):
        """Largest displacement magnitude over the quadrature points (m)."""
        d = self._displacements @ q
        return math.sqrt((d * d).reshape(2, -1).sum(axis=0).max())

    def strain_energy(self, q):
        """Elastic energy ``U`` (J) whose gradient is the elastic part of the residual."""
        U = 0.5 * q @ self.linear_stiffness @ q
        if self._axial:
            du, dv = self._Du @ q, self._Dv @ q
            U += 0.5 * np.sum(self._wEA * (du + 0.5 * du * du + 0.5 * dv * dv) ** 2)
        return float(U)

    def jacobi_integral(self, q, v, omega):
        """Energy in the frame spinning at constant ``omega``: ``T2 - T0 + U`` (J).

        Conserved by the exact motion at constant spin (the Coriolis forces do no
        work); ``T0`` counts only its part that depends on the coordinates, and the
        body-fixed applied loads add their potential ``-Q q``.
        """
        T2 = 0.5 * v @ self.mass @ v
        T0 = omega * omega * (0.5 * q @ self.softening @ q + self.centrifugal_load @ q)
        return float(T2 + self.strain_energy(q) - self.applied_load @ q - T0)

    def vtk_geometry(self, points=None):
        """Undeformed centre line for VTK: positions (m, axis at the origin) and line cells."""
        n = points or max(41, 4 * getattr(self.span, "elements", 10) + 1)
        s = np.linspace(0.0, self.span.length, n)
        self._vtk = {(f, k): self._field_at(f, s, k) for f, k in
                     (("u", 0), ("u", 1), ("vb", 0), ("vb", 1), ("vb", 2), ("vs", 0), ("vs", 1))}
        self._vtk_x = self.root_offset + s
        xyz = np.column_stack([self._vtk_x, np.zeros(n), np.zeros(n)])
        return xyz, [("line", np.column_stack([np.arange(n - 1), np.arange(1, n)]))]

    def vtk_fields(self, q, v):
        """Point data (and no cell data) on the centre line: displacement, velocity, the section's stresses.

        On the centre line: the Green strain ``E_xx = u' + u'^2/2 + v'^2/2`` (``u'`` alone for the
        linear theory), ``2 E_xy = v_s'``, and its 2nd Piola-Kirchhoff stress ``S_xx = E E_xx``,
        ``S_xy = G v_s'`` (``*_centreline``), and the bending curvature ``v_b''`` (1/m).  The section's
        stresses, from :meth:`section_stresses`: the extreme-fibre axial stresses ``N/A -+ M c/I`` at
        ``y = +c`` (``fibre_stress_top``) and ``y = -c`` (``fibre_stress_bottom``), the shear stress
        ``V/A`` (``shear_stress_mean``) and its parabolic peak ``1.5 V/A`` on the neutral axis of a
        rectangle (``shear_stress_peak``), and ``von_mises``, the largest over the section's depth (for a
        section of no known depth, none of these).
        """
        if not hasattr(self, "_vtk"):  # on vtk_geometry's points, whether or not it was asked for first
            self.vtk_geometry()
        m = self._vtk
        zeros = np.zeros(m["u", 0].shape[0])
        d = np.column_stack([m["u", 0] @ q, (m["vb", 0] + m["vs", 0]) @ q, zeros])
        vel = np.column_stack([m["u", 0] @ v, (m["vb", 0] + m["vs", 0]) @ v, zeros])
        exx, gamma, curvature = self._centre_line_strains(q, m)
        E, G = self.section.young, self.section.shear_modulus
        strain = np.zeros((zeros.size, 3, 3))
        strain[:, 0, 0] = exx
        strain[:, 0, 1] = strain[:, 1, 0] = 0.5 * gamma
        stress = np.zeros_like(strain)
        stress[:, 0, 0] = E * exx
        stress[:, 0, 1] = stress[:, 1, 0] = G * gamma
        fields = {
            "displacement": d,
            "velocity": vel,
            "green_strain_centreline": strain.reshape(-1, 9),
            "pk2_stress_centreline": stress.reshape(-1, 9),
            "curvature": curvature,
        }
        top, bottom, mean, peak, vm = self.section_stresses(exx, gamma, curvature)
        if top is not None:
            fields.update(fibre_stress_top=top, fibre_stress_bottom=bottom, shear_stress_mean=mean,
                          shear_stress_peak=peak, von_mises=vm.max(axis=1))
        return fields, {}

    def _centre_line_strains(self, q, m):
        """``(E_xx, v_s', v_b'')`` on the centre line at the points of the field matrices ``m``: arrays
        of the points' shape, (n,) for coordinates ``q`` (ndof,), (rows, n) for ``q`` (rows, ndof)."""
        du, dv = q @ m["u", 1].T, q @ (m["vb", 1] + m["vs", 1]).T
        exx = du + 0.5 * du * du + 0.5 * dv * dv if self.strain == "green" else du
        return exx, q @ m["vs", 1].T, q @ m["vb", 2].T

    #: Heights across the depth (in half depths) at which :meth:`section_stresses` takes von Mises.
    _DEPTH = np.linspace(-1.0, 1.0, 21)

    def section_stresses(self, exx, gamma, curvature):
        """The section's stresses (Pa) from the centre line's strain, shear strain and curvature.

        With the axial force ``N = EA E_xx``, the bending moment ``M = EI v_b''`` and the shear force
        ``V = k G A v_s'`` (Timoshenko), the fibre at height ``y`` carries ``S_xx(y) = N/A - M y/I =
        E (E_xx - y v_b'')`` (2nd Piola-Kirchhoff, equal to Cauchy's to the order of the strain) and,
        on a rectangle, the parabolic shear stress ``tau(y) = 1.5 V/A (1 - (y/c)^2)``, ``c`` the half
        depth.

        Returns
        -------
        top, bottom, mean, peak : (n,) arrays or None
            ``S_xx`` at ``y = +c`` and ``y = -c``, ``V/A`` and ``1.5 V/A``; None when the section
            has no depth.
        von_mises : (n, 21) array or None
            ``sqrt(S_xx^2 + 3 tau^2)`` at the heights ``c`` :attr:`_DEPTH` across the depth.
        """
        if self.section.depth is None:
            return None, None, None, None, None
        mean = self.section.shear_coefficient * self.section.shear_modulus * gamma
        y = 0.5 * self.section.depth * self._DEPTH
        S = self.section.young * (exx[:, None] - y * curvature[:, None])
        tau = 1.5 * mean[:, None] * (1 - self._DEPTH**2)
        return S[:, -1], S[:, 0], mean, 1.5 * mean, np.sqrt(S * S + 3 * tau * tau)

    @property
    def stress_measure(self):
        """What :meth:`peak_stress` is (written into a run's summary)."""
        if self.section.depth is None:
            return "none: the section's depth is not known"
        return ("2nd Piola-Kirchhoff S_xx = N/A - M y/I with the Timoshenko shear 1.5 V/A (1 - (y/c)^2) of a "
                f"rectangle, section depth {self.section.depth:g} m from {self.section.depth_from}")

    def peak_stress(self, q):
        """The largest von Mises stress of the section (Pa) over the span and where: ``(value,
        (x, y, 0))``, the undeformed position in the body frame (m), at the VTK points (``s`` from
        the root, which it includes, to the tip) and 21 heights across the depth; None for a section
        of no known depth."""
        peak = self.largest_peak_stress(np.asarray(q)[None], -np.inf)
        return None if peak is None else peak[1:]

    def largest_peak_stress(self, Q, above):
        """:meth:`peak_stress` over the rows of ``Q`` (m, ndof): ``(row, value, position)`` of the
        largest (its first row when several have it) if it exceeds ``above`` (Pa), else None (also
        for a section of no known depth).

        At a point of the centre line the von Mises stress over the depth is at least its extreme
        fibres' ``|S_xx(+-c)|`` (the shear stress is zero there) and at most ``sqrt(S_xx(+-c)^2 +
        3 (1.5 V/A)^2)`` (``S_xx`` is linear in ``y``): only the points whose upper bound reaches
        the largest fibre stress of all rows are evaluated across the depth.
        """
        if self.section.depth is None or len(Q) == 0:
            return None
        if not hasattr(self, "_vtk"):
            self.vtk_geometry()
        with serial_blas():
            exx, gamma, curvature = self._centre_line_strains(np.asarray(Q), self._vtk)
        c, E = 0.5 * self.section.depth, self.section.young
        fibre = np.maximum((E * (exx - c * curvature)) ** 2, (E * (exx + c * curvature)) ** 2)
        shear = 1.5 * self.section.shear_coefficient * self.section.shear_modulus * gamma
        keep = ~((fibre + 3.0 * shear * shear) * (1.0 + 1e-9) < fibre.max())  # all points when nan
        rows, points = np.nonzero(keep)
        vm = self.section_stresses(exx[keep], gamma[keep], curvature[keep])[-1]
        k, j = np.unravel_index(int(np.argmax(vm)), vm.shape)
        if not vm[k, j] > above:
            return None
        position = np.array([self._vtk_x[points[k]], c * self._DEPTH[j], 0.0])
        return int(rows[k]), float(vm[k, j]), position

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: :meth:`initial_displacement` and zero velocities."""
        return self.initial_displacement(shape, amplitude, t), np.zeros(self.ndof)

    def initial_displacement(self, shape, amplitude, t=0.0):
        """Coordinates of an initial lateral deflection: an equilibrium in the frame at time ``t``.

        The beam is held by a lateral load and released: a tip force for
        ``cantilever`` (``amplitude`` the tip ``v``), a uniform line load for
        ``half-sine`` (``amplitude`` the mid-span ``v``).  At speed the state
        includes the centrifugal stretch.
        """
        if shape == "none" or amplitude == 0.0:
            return np.zeros(self.ndof)
        at = np.array([self.span.length if shape == "cantilever" else 0.5 * self.span.length])
        probe = (self._field_at("vb", at) + self._field_at("vs", at))[0]
        load = probe if shape == "cantilever" else self._Nv.T @ self._w
        return deflected_equilibrium(self, load, probe, amplitude, t)


_TURN = np.array([[0.0, -1.0], [1.0, 0.0]])  # k x, in the plane


def _gram(A, w, B):
    """``int A^T B ds`` by the quadrature rule ``w``."""
    return A.T @ (w[:, None] * B)


def _slices(sizes):
    edges = np.concatenate([[0], np.cumsum(sizes)])
    return [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]
