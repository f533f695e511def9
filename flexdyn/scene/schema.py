"""The parameter table: every scene key, declared once.

`PARAMETERS` drives validation (`flexdyn.scene.validation`), the resolved
dictionary (`flexdyn.scene.Scene.to_dict`) and the reference documentation
(`flexdyn.scene.reference`).  Add a key by adding one `Parameter` to the
tuple, in documentation order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["MAX_STEPS", "MESH_GEOMETRY", "PARAMETERS", "REQUIRED", "TIME_SPAN", "Parameter", "Range"]


class _Required:
    """Type of the `REQUIRED` sentinel."""

    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED = _Required()
"""Default of a parameter that every scene must give."""

#: The beam's geometry: required unless the scene meshes the body (solid.mesh; the beam path checks them).
MESH_GEOMETRY = ("body.length", "body.area", "body.inertia")
#: Most steps a run without adaptive steps may take (a smaller time.step is a scene error, not a run that never ends).
MAX_STEPS = 1e9
#: Keys only a time simulation needs: a scene loaded with ``needs_time=False`` (for the modes) may leave them out.
TIME_SPAN = ("time.end", "time.step")


@dataclass(frozen=True)
class Range:
    """Numeric bounds on a value: ``low <(=) value <(=) high``.

    Parameters
    ----------
    low : float
        Lower bound.
    high : float, optional
        Upper bound; unbounded by default.
    low_open, high_open : bool, optional
        Exclude the bound itself (strict inequality).
    """

    low: float
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False

    def __call__(self, value: float) -> bool:
        """Return whether ``value`` lies within the bounds."""
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def __str__(self) -> str:
        if self.high == math.inf:
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        opening = "(" if self.low_open else "["
        closing = ")" if self.high_open else "]"
        return f"in {opening}{self.low:g}, {self.high:g}{closing}"


@dataclass(frozen=True)
class Parameter:
    """Declaration of one scene key.

    Parameters
    ----------
    key : str
        Dotted path, e.g. ``"material.density"``; ``<name>`` stands for a
        table name the user chooses.
    type : str
        ``"float"`` (TOML integers accepted, stored as float), ``"int"``,
        ``"str"``, ``"bool"``, ``"list of str"``, ``"list of float"``,
        ``"list of int"`` (all three stored as tuples) or ``"table"``.
    default : object
        Value when the key is not given: `REQUIRED` if it must be given, None
        if it is optional without a default value.
    unit : str
        SI unit; ``"-"`` for dimensionless numbers, ``""`` for non-numbers.
    meaning : str
        One or two sentences of documentation.
    check : Range, optional
        Bounds a number must satisfy.
    choices : tuple of str, optional
        Allowed values (for a list: allowed entries).
    size : int or tuple of int, optional
        Required number of entries of a ``"list of float"`` (a tuple: the numbers allowed).
    """

    key: str
    type: str
    default: object
    unit: str
    meaning: str
    check: Range | None = None
    choices: tuple[str, ...] | None = None
    size: int | tuple[int, ...] | None = None

    @property
    def required(self) -> bool:
        """Whether every scene must give this key."""
        return self.default is REQUIRED

    @property
    def section(self) -> str:
        """Table the key belongs to; ``""`` for top-level keys."""
        head, dot, _ = self.key.partition(".")
        return head if dot or self.type == "table" else ""


_POSITIVE = Range(0, low_open=True)
_NON_NEGATIVE = Range(0)
_COUNT = Range(1)
_SUPPORTS = ("clamped", "pinned", "free")
_DROPPABLE = ("relative_inertia", "coriolis", "centrifugal_r0", "centrifugal_d",
              "euler_r0", "euler_d", "rotary_inertia", "shear")

PARAMETERS = (
    Parameter("title", "str", "", "", "Free text describing the scene."),
    Parameter("material.density", "float", REQUIRED, "kg/m^3", "Mass density.", _POSITIVE),
    Parameter("material.young", "float", REQUIRED, "Pa", "Young's modulus E.", _POSITIVE),
    Parameter("material.shear", "float", None, "Pa",
              "Shear modulus G. Give exactly one of material.shear and material.poisson (an override of "
              "one replaces the other given in the file); "
              "G must imply a Poisson's ratio E/(2G) - 1 in (-1, 0.5).", _POSITIVE),
    Parameter("material.poisson", "float", None, "-",
              "Poisson's ratio nu, giving G = E/(2(1 + nu)). "
              "Give exactly one of material.shear and material.poisson (an override of one replaces "
              "the other given in the file).",
              Range(-1, 0.5, low_open=True, high_open=True)),
    Parameter("body.length", "float", REQUIRED, "m",
              "Length of the undeformed centre line (a scene with solid.mesh may leave the body.length, "
              "body.area and body.inertia out: then it runs on the solid path only).", _POSITIVE),
    Parameter("body.area", "float", REQUIRED, "m^2", "Cross-section area.", _POSITIVE),
    Parameter("body.inertia", "float", REQUIRED, "m^4",
              "Second moment of area for bending in the plane of rotation.", _POSITIVE),
    Parameter("body.shear_coefficient", "float", 5 / 6, "-",
              "Timoshenko shear coefficient k (5/6 for a rectangle).", Range(0, 1, low_open=True)),
    Parameter("body.root_radius", "float", 0.0, "m",
              "Distance from the rotation axis to the root, at most 1e6 body.length.", _NON_NEGATIVE),
    Parameter("body.pointing", "str", "outward", "",
              "Whether the body points away from or towards the rotation axis.",
              choices=("outward", "inward")),
    Parameter("supports.root", "str", "clamped", "", "Support at the root (s = 0).", choices=_SUPPORTS),
    Parameter("supports.tip", "str", "free", "",
              "Support at the tip (s = body.length); root and tip cannot both be free.", choices=_SUPPORTS),
    Parameter("motion.kind", "str", "spinup", "",
              "Prescribed rotation of the base: spin-up to motion.omega over motion.spinup_time "
              "(Eq. 68), constant rate motion.omega, none, or the rate of motion.table, each about "
              "motion.axis; precession (the spin about motion.axis while that axis turns about "
              "motion.precession_axis); table3 (body-frame angular velocity of motion.table); slew "
              "(rest to rest by motion.slew_angle about motion.slew_axis in motion.slew_time). "
              "The planar beam path takes only rotations about body z.",
              choices=("spinup", "constant", "none", "table", "precession", "table3", "slew")),
    Parameter("motion.omega", "float", 0.0, "rad/s", "Steady angular speed (any sign)."),
    Parameter("motion.spinup_time", "float", 15.0, "s",
              "Spin-up time T_s of Eq. 68; with motion.kind = \"precession\" the spin is spun up only "
              "when this key is given (else constant from t = 0).", _POSITIVE),
    Parameter("motion.axis", "list of float", (0.0, 0.0, 1.0), "-",
              "Spin axis in body-frame components (normalized) of the kinds spinup, constant, table "
              "and precession; the planar beam path takes only [0, 0, 1] and [0, 0, -1].", size=3),
    Parameter("motion.precession_axis", "list of float", None, "-",
              "Inertial axis (normalized) about which the spin axis turns; required when "
              "motion.kind = \"precession\".", size=3),
    Parameter("motion.precession_rate", "float", 0.0, "rad/s",
              "Steady rate of the precession (a rotor's yaw rate)."),
    Parameter("motion.precession_ramp", "float", 0.0, "s",
              "The precession rate rises from 0 over this time with Eq. 68's profile; 0 for a sudden start.",
              _NON_NEGATIVE),
    Parameter("motion.slew_angle", "float", 0.0, "rad",
              'Angle of the rest-to-rest rotation of motion.kind = "slew".'),
    Parameter("motion.slew_axis", "list of float", (0.0, 0.0, 1.0), "-",
              "Inertial axis (normalized) of the slew; it starts aligned with the body frame, so the "
              "same components in the body.", size=3),
    Parameter("motion.slew_time", "float", 10.0, "s",
              "Duration T of the slew: angle theta/T (t - (T/2 pi) sin(2 pi t/T)), rate and acceleration "
              "zero at both ends; at rest after.", _POSITIVE),
    Parameter("motion.base_acceleration", "list of float", (0.0, 0.0, 0.0), "m/s^2",
              "Acceleration r_G'' of the body-frame origin in inertial components (X, Y, Z), constant; "
              "the base-translation term A r_G'' of Eq. (44).", size=3),
    Parameter("motion.table", "str", "", "",
              "CSV file with columns t,omega (s, rad/s; motion.kind = \"table\") or t,wx,wy,wz (s, rad/s, "
              "body components; motion.kind = \"table3\", the attitude integrated from A(0) = I), C2 "
              "cubic splines held at the ends, relative to the scene file's folder; required by both kinds."),
    Parameter("base.kind", "str", "none", "",
              "Prescribed path r_G(t) of the body-frame origin: none, harmonic (base.amplitude, "
              "base.frequency) or the positions of base.table; it adds to motion.base_acceleration.",
              choices=("none", "harmonic", "table")),
    Parameter("base.amplitude", "list of float", (0.0, 0.0, 0.0), "m",
              "Amplitudes (X, Y, Z), inertial, of the harmonic path X_i = a_i sin(2 pi f_i t).", size=3),
    Parameter("base.frequency", "list of float", (0.0, 0.0, 0.0), "Hz",
              "Frequencies (X, Y, Z) of the harmonic path.", size=3, check=_NON_NEGATIVE),
    Parameter("base.table", "str", "", "",
              "CSV file with columns t,X,Y,Z (s, m, inertial), C2 cubic splines, the end positions held, "
              'relative to the scene file\'s folder; required when base.kind = "table".'),
    Parameter("hub.torque", "str", "prescribed", "",
              "How the hub turns (beam path): prescribed spin from [motion] (the default), or a hub with "
              "its own inertia driven by a constant torque, a torque table, or a PD law tracking the "
              "rotation of [motion]; the hub angle is then a coordinate (flexdyn.hub).",
              choices=("prescribed", "constant", "table", "pd")),
    Parameter("hub.inertia", "float", 0.0, "kg m^2",
              "Moment of inertia of the hub about the rotation axis, without the beam.", _NON_NEGATIVE),
    Parameter("hub.initial_speed", "float", 0.0, "rad/s", "Hub rate at t = 0 (torque-driven hub)."),
    Parameter("hub.torque_value", "float", 0.0, "N m", 'Hub torque when hub.torque = "constant".'),
    Parameter("hub.torque_table", "str", "", "",
              "CSV file with columns t,torque (s, N m), linearly interpolated and held at the ends, "
              'relative to the scene file\'s folder; required when hub.torque = "table".'),
    Parameter("hub.kp", "float", 0.0, "N m/rad",
              'Angle gain of the PD law (hub.torque = "pd"): kp (theta_ref - theta).', _NON_NEGATIVE),
    Parameter("hub.kd", "float", 0.0, "N m s/rad",
              'Rate gain of the PD law (hub.torque = "pd"): kd (omega_ref - omega).', _NON_NEGATIVE),
    Parameter("hub.free", "bool", False, "",
              "Free-floating body: the hub's centre G moves freely in the plane (two more coordinates, "
              "flexdyn.models.free_beam.FreeBeamModel); needs a torque-driven hub (hub.torque = \"constant\" with "
              "hub.torque_value = 0 for a torque-free body)."),
    Parameter("hub.mass", "float", 0.0, "kg", "Mass of the hub, at G (hub.free = true).", _NON_NEGATIVE),
    Parameter("hub.initial_velocity", "list of float", (0.0, 0.0), "m/s",
              "Velocity of G at t = 0, inertial components (X, Y) (hub.free = true).", size=2),
    Parameter("rigid.pinned", "bool", False, "",
              "The body declared rigid (--model rigid, Eq. 59) turns about a pin at the frame origin G "
              "instead of flying free."),
    Parameter("rigid.velocity", "list of float", (0.0, 0.0, 0.0), "m/s",
              "Velocity of G at t = 0 (--model rigid), inertial components, relative to the base "
              "(motion.base_acceleration, [base]) that carries the rigid body's coordinates.", size=3),
    Parameter("rigid.angular_velocity", "list of float", (0.0, 0.0, 0.0), "rad/s",
              "Angular velocity at t = 0 (--model rigid), body components.", size=3),
    Parameter("hub.feedforward", "bool", True, "",
              "Add the feed-forward torque (hub.inertia + inertia of the undeformed beam about the axis) "
              "times the reference acceleration to the PD law."),
    Parameter("initial.shape", "str", "none", "", "Shape of the initial lateral deflection.",
              choices=("none", "cantilever", "half-sine")),
    Parameter("initial.amplitude", "float", 0.0, "m",
              "Initial lateral displacement at the tip (cantilever) or at mid-span (half-sine)."),
    # -- damping and a quiet start (issue 22, item 4: flexdyn.models.damping, flexdyn.analysis.simulate) --
    Parameter("initial.state", "str", "rest", "",
              "What a run starts from: rest (undeformed, or initial.shape), static (the static equilibrium "
              "under the loads at t = 0, as flexdyn static solves it in static.steps load steps) or steady "
              "(the steady spinning equilibrium of a constant spin, motion.kind = constant): no ringing "
              "from a sudden load.", choices=("rest", "static", "steady")),
    Parameter("damping.alpha", "float", 0.0, "1/s",
              "Mass-proportional Rayleigh damping: C = alpha M + beta K on the velocities relative to the "
              "body frame, M and K the mass and tangent stiffness of the undeformed body in a frame at rest "
              "(zeta_n = alpha / (2 w_n) + beta w_n / 2 of the modes at rest).", _NON_NEGATIVE),
    Parameter("damping.beta", "float", 0.0, "s", "Stiffness-proportional Rayleigh damping (see damping.alpha).",
              _NON_NEGATIVE),
    Parameter("damping.ratios", "list of float", (), "-",
              "Modal damping ratios zeta_1, zeta_2, ... of the lowest vibration modes of the undeformed body "
              "at rest (beam, beam3d and reduced paths), added to the Rayleigh damping; the higher modes "
              "get none of it.", check=Range(0, 1, high_open=True)),
    Parameter("time.end", "float", REQUIRED, "s",
              f"End of the simulated interval: at most {MAX_STEPS:.0e} steps of time.step (without "
              "time.adaptive), each of which must advance the time in floating point.", _NON_NEGATIVE),
    Parameter("time.step", "float", REQUIRED, "s", "Time step.", _POSITIVE),
    Parameter("time.adaptive", "bool", False, "",
              "Adaptive steps from the local error estimate h^2 |beta - 1/6| |a_{n+1} - a_n| "
              "(Zienkiewicz-Xie), time.step the first step; steps are rejected above time.tolerance.",),
    Parameter("time.tolerance", "float", 1e-6, "m",
              "Bound on the local error estimate per step when time.adaptive = true.", _POSITIVE),
    Parameter("integrator.kind", "str", "hht", "",
              "Time integration scheme: Newmark, HHT-alpha, generalized-alpha, or energy: the "
              "average-vector-field scheme that conserves the Jacobi integral at constant spin to the "
              "Newton tolerance (flexdyn.avf).",
              choices=("newmark", "hht", "generalized-alpha", "energy")),
    Parameter("integrator.alpha", "float", 0.05, "-", "Numerical damping of the HHT scheme.", Range(0, 1 / 3)),
    Parameter("integrator.rho_inf", "float", 0.9, "-",
              "Spectral radius at infinite frequency of the generalized-alpha scheme.", Range(0, 1)),
    Parameter("integrator.beta", "float", 0.25, "-", "Newmark beta.", _POSITIVE),
    Parameter("integrator.gamma", "float", 0.5, "-", "Newmark gamma.", Range(0.5)),
    Parameter("integrator.tolerance", "float", 1e-10, "m",
              "A bound on the error Newton leaves in a step (scaled metres): it stops when the last correction c, times max(1, rho/(1 - rho)) with rho its measured contraction, is smaller; never on a first correction (flexdyn.solvers.newton.stop).", _POSITIVE),
    Parameter("integrator.max_iterations", "int", 10, "", "Newton iterations allowed per step.", Range(1, 1000)),
    Parameter("integrator.max_reductions", "int", 6, "",
              "Step halvings allowed when Newton fails to converge.", Range(0, 60)),
    Parameter("integrator.tangent", "str", "auto", "",
              "Newton's iteration matrix: fresh (a new tangent every iteration: Newton's method), kept "
              "(its factorization kept over iterations and steps, renewed when the step changes, when the "
              "corrections grow, and for a dense tangent when they contract by less than 1/4 per iteration, "
              "for a sparse one when a fresh tangent is cheaper by the run's measured costs: modified Newton; "
              "the iterations on kept factors evaluate the residual alone), or auto (kept for sparse tangents with a direct "
              "solver, else fresh).", choices=("auto", "fresh", "kept")),
    Parameter("integrator.corotate", "str", "auto", "",
              "Kept sparse factors applied in the nodes' co-rotated frames (flexdyn.solvers.corotation), so "
              "that the turn of a slender body's sections does not age them: on, off, or auto (on for models "
              "with nodal frames, the solid). on with a model without them is an error.",
              choices=("auto", "on", "off")),
    Parameter("integrator.line_search", "bool", False, "",
              "Backtrack each Newton correction (halving it up to 6 times) until the residual max-norm "
              "decreases."),
    Parameter("solver.linear", "str", "auto", "",
              "Linear solver of Newton's tangents and the initial accelerations: auto (dense LAPACK for "
              "dense tangents, else SuperLU: with COLAMD from 10,000 unknowns, the minimum degree ordering "
              "of A^T + A below; the modes always take the minimum degree ordering), dense, superlu "
              "(minimum degree), superlu-colamd (factors the large solids 1.0-2.2x faster, less accurately "
              "on ill-conditioned stiffnesses), pardiso (pip install 'flexdyn[pardiso]'; a tie with auto at 162k unknowns here), gmres "
              "(preconditioned with the kept factors of an earlier tangent, refreshed when its iterations "
              "grow; Newton then takes a fresh tangent each iteration), gmres-symmetric (the same, "
              "preconditioned with PARDISO's Cholesky factors of the tangent's symmetric part), gmres-amg "
              "(the same, preconditioned with pyamg's smoothed aggregation on the solid's rigid-body modes; "
              "no fill; for stocky bodies: on slender meshes such as Example 1's beam, with stiffness condition "
              "numbers near 1e11, it does not converge; pip install 'flexdyn[amg]'), gmres-sections (the same, "
              "preconditioned with a two-level multigrid cycle: Chebyshev-Jacobi smoothing and a direct "
              "solve on cubic polynomials over each node plane across the solid's axis; no fill, for "
              "slender solids too large to factor: 10^6 unknowns of Example 1's beam).",
              choices=("auto", "dense", "superlu", "superlu-colamd", "pardiso", "gmres", "gmres-symmetric",
                       "gmres-amg", "gmres-sections")),
    Parameter("terms.strain", "str", "green", "",
              "Strain measure: Green (with geometric stiffening) or linear.", choices=("green", "linear")),
    Parameter("terms.drop", "list of str", (), "",
              "Terms of the equations of motion to leave out, for comparison with simplified models.",
              choices=_DROPPABLE),
    Parameter("loads.tip_force", "list of float", (0.0, 0.0), "N",
              "Force (x, y) or (x, y, z) at the tip (on the solid: spread evenly over the boundary tip), "
              "in the components of loads.frame; the planar beam path takes no z component.", size=(2, 3)),
    Parameter("loads.line_load", "list of float", (0.0, 0.0), "N/m",
              "Uniform load (x, y) or (x, y, z) along the span, in the components of loads.frame; the planar "
              "beam path takes no z component.", size=(2, 3)),
    Parameter("loads.frame", "str", "body", "",
              "Components of loads.tip_force, loads.line_load and loads.traction: body (a follower load, "
              "fixed in the body frame) or inertial (a dead load, turned into the body frame by A(t) at "
              "each evaluation; solid and reduced paths).", choices=("body", "inertial")),
    Parameter("loads.traction", "table of vectors", None, "Pa",
              "Tractions on named mesh boundaries (solid path), a table BOUNDARY = [tx, ty, tz], in the "
              "components of loads.frame: for example `[loads.traction]` with `top = [0, 0, -1e3]`."),
    Parameter("loads.gravity", "list of float", (0.0, 0.0, 0.0), "m/s^2",
              "Gravitational acceleration in inertial components (X, Y, Z), mapped into the turning body "
              "frame by A(t) (Eq. 36), any direction on the solid; the planar beam path refuses a "
              "component along its rotation axis Z.", size=3),
    Parameter("limits.max_displacement", "float", None, "m",
              "A run stops as diverged when a displacement exceeds this; unset means body.length "
              "(on a mesh without body.length: the mesh's largest extent).",
              _POSITIVE),
    Parameter("output.every", "int", 1, "", "Write every n-th step to the history.", _COUNT),
    Parameter("output.plot", "bool", True, "", "Plot the probe histories."),
    Parameter("output.vtk_frames", "int", 200, "",
              "Frames of a VTK series written with --vtk, besides the initial state: evenly spaced in time, "
              "the first step at or past each k time.end / vtk_frames (every step when there are fewer "
              "steps); output.vtk_every > 0 takes precedence.", _COUNT),
    Parameter("output.vtk_every", "int", 0, "", "Write a VTK snapshot every n-th step; 0 for none.",
              _NON_NEGATIVE),
    Parameter("output.vtk_frame", "str", "body", "",
              "Components of the VTK displacement: body (relative to the body frame), or inertial "
              "(r_G + A^T (X + u) - X, so that ParaView's warp shows the body turning and moving).",
              choices=("body", "inertial")),
    Parameter("beam.basis", "str", "fe", "",
              "Discretisation along the span: finite elements or polynomial assumed modes.",
              choices=("fe", "modes")),
    Parameter("beam.elements", "int", 8, "", 'Finite elements along the span (beam.basis = "fe").',
              Range(1, 10_000)),
    Parameter("beam.modes", "int", 6, "",
              'Polynomial assumed modes per field (beam.basis = "modes").', Range(1, 100)),
    Parameter("beam.axial_degree", "int", 4, "",
              'Polynomial degree of the axial field u on each element (beam.basis = "fe"); below 4 the '
              "membrane strain locks.", Range(1, 20)),
    Parameter("beam.quadrature", "int", 0, "",
              'Gauss points per element (on the whole span for beam.basis = "modes"); 0 chooses automatically.',
              Range(0, 100)),
    # -- the 3D beam (--model beam3d): one block, to move as a whole --
    Parameter("body.reference_line", "key points", None, "m",
              "A curved reference line (beam3d path): key points [x, y, z, twist_deg] from the root to the tip "
              "(body frame, m, relative to the root; twist in degrees about the tangent), as a list of rows or "
              "the name of a CSV file of such rows; interpolated by a cubic spline. body.length must be its "
              "arc length. Default: straight along x."),
    Parameter("loads.tip_moment", "list of float", (0.0, 0.0, 0.0), "N m",
              "Moment (x, y, z) at the tip, in the components of loads.frame (beam3d path).", size=3),
    Parameter("beam3d.elements", "int", 4, "", "Lagrange elements along the span of the 3D beam.", _COUNT),
    Parameter("beam3d.degree", "int", 4, "",
              "Polynomial degree p of the 3D beam's elements (nodes at the Gauss-Lobatto-Legendre points).",
              Range(1, 10)),
    Parameter("beam3d.quadrature", "int", 0, "",
              "Gauss points per element of the 3D beam; 0: p (reduced: free of shear locking).", _NON_NEGATIVE),
    Parameter("static.steps", "int", 10, "",
              "Load steps of a static run (flexdyn static): the loads applied in equal increments, each "
              "equilibrium solved by Newton from the last.", _COUNT),
    # -- the 3D beam's sections (b3sections): numbers or tables over the span, offsets, blade files --
    Parameter("section.file", "str", None, "",
              "A blade file (beam3d path), relative to the scene: a BeamDyn blade file (stations along the span, "
              "each a 6x6 stiffness and a 6x6 mass matrix: it gives the whole section) or an ElastoDyn blade file "
              "(flap and edge stiffness, mass and structural twist, with AdjBlMs, AdjFlSt and AdjEdSt applied; "
              "section.ea and section.gj may be given, else they are rigid, as are the shears). The span fractions "
              "are of body.length. No other [section] key with it."),
    Parameter("section.ea", "number or span table", None, "N",
              "Axial stiffness EA of the 3D beam's section, a number or a table [[s, EA], ...] over the span "
              "(s in m from the root, increasing, covering 0 to body.length; linear between the rows). "
              "[section] replaces the isotropic section of body.area, body.inertia and [material]; it needs all "
              "ten properties.", _POSITIVE),
    Parameter("section.ga_lag", "number or span table", None, "N",
              "Shear stiffness k G A in the plane of rotation (lag, v).", _POSITIVE),
    Parameter("section.ga_flap", "number or span table", None, "N",
              "Shear stiffness k G A out of the plane of rotation (flap, w).", _POSITIVE),
    Parameter("section.gj", "number or span table", None, "N m^2", "Torsional stiffness G J (about the shear centre).",
              _POSITIVE),
    Parameter("section.ei_lag", "number or span table", None, "N m^2",
              "Bending stiffness in the plane of rotation (lag, v), about the tension centre.", _POSITIVE),
    Parameter("section.ei_flap", "number or span table", None, "N m^2",
              "Bending stiffness out of the plane of rotation (flap, w), about the tension centre.", _POSITIVE),
    Parameter("section.mass", "number or span table", None, "kg/m", "Mass per unit length.", _POSITIVE),
    Parameter("section.inertia_lag", "number or span table", None, "kg m",
              "Mass moment per length of the section turning with lag bending (rho I_lag, about the flap axis).",
              _NON_NEGATIVE),
    Parameter("section.inertia_flap", "number or span table", None, "kg m",
              "Mass moment per length of the section turning with flap bending (rho I_flap, about the lag axis).",
              _NON_NEGATIVE),
    Parameter("section.inertia_polar", "number or span table", None, "kg m",
              "Polar mass moment per length of the section (rho (I_lag + I_flap), about the tangent).", _NON_NEGATIVE),
    Parameter("section.tension_centre", "pair or span table", None, "m",
              "Where EA acts: its offset [e2, e3] from the reference line in the section frame (e2 lag, e3 flap), "
              "or a table [[s, e2, e3], ...]; it couples extension and bending (default: on the line)."),
    Parameter("section.shear_centre", "pair or span table", None, "m",
              "Where the shear acts: its offset [e2, e3] from the reference line, or a table [[s, e2, e3], ...]; "
              "it couples shear and torsion (default: on the line)."),
    Parameter("section.mass_centre", "pair or span table", None, "m",
              "Where the mass is: the mass centre's offset [e2, e3] from the reference line, or a table "
              "[[s, e2, e3], ...]; the inertia forces act there (the mass moments are about the reference line). "
              "Such a beam runs on the numpy form of the element kernel (default: on the line)."),
    Parameter("section.shape", "str", None, "",
              "The 3D beam's section by its shape (sectionproperties: area, second moments, the torsion constant "
              "from the warping function, shear areas and shear centre, with E, G and rho of [material]): "
              "rectangle (section.width along the plane of rotation, section.height out of it), tube "
              "(section.outer_diameter, section.wall) or I (section.width, section.height, section.flange, "
              "section.web: the web out of the plane of rotation). Alone in [section]. The solid's generated mesh "
              "(solid, reduced, rigid) meshes the same shape (body.area and body.inertia then not needed).",
              choices=("rectangle", "tube", "I")),
    Parameter("section.from", "str", None, "",
              "solid: the 3D beam's section is the solid path's generated one (solid.section: the square of the "
              "same EI, density scaled, or the rectangle of body.area and body.inertia), by sectionproperties, "
              "so that one scene gives both paths on the same geometry. Alone in [section].", choices=("solid",)),
    Parameter("section.width", "float", None, "m",
              "Width of a rectangle, or of an I's flanges, in the plane of rotation (lag direction).", _POSITIVE),
    Parameter("section.height", "float", None, "m",
              "Height of a rectangle, or overall of an I, out of the plane of rotation (flap direction).", _POSITIVE),
    Parameter("section.outer_diameter", "float", None, "m", "Outer diameter of a tube.", _POSITIVE),
    Parameter("section.wall", "float", None, "m", "Wall thickness of a tube.", _POSITIVE),
    Parameter("section.flange", "float", None, "m", "Flange thickness of an I.", _POSITIVE),
    Parameter("section.web", "float", None, "m", "Web thickness of an I.", _POSITIVE),
    Parameter("solid.element", "str", "hex2", "",
              "Finite element of the solid path: 27-node (hex2) or 20-node (hexs2) hexahedra, 10-node "
              "tetrahedra (tetp2); the linear hex1 and tetp1 lock in bending and the run warns.",
              choices=("hex2", "hexs2", "tetp2", "hex1", "tetp1")),
    Parameter("solid.elements", "int", 20, "", "Elements along the span of a generated beam mesh.",
              Range(1, 100_000)),
    Parameter("solid.grading", "float", 1.0, "-",
              "Length of the last element along the span over the first (root) one, in geometric "
              "progression: a fully clamped root converges faster on a mesh graded towards it.",
              Range(1.0, 1000.0)),
    Parameter("solid.section_elements", "int", 1, "",
              "Elements across each direction of the section of a generated beam mesh.", Range(1, 1000)),
    Parameter("solid.section", "str", "square", "",
              "Section of a generated beam mesh: square, of side (12 I)^(1/4) with the density scaled to "
              "keep rho A (same EI and rho A as the beam, torsionally stiff), or rectangle, the literal "
              "section of body.area and body.inertia (depth sqrt(12 I/A) in the plane of rotation).",
              choices=("square", "rectangle")),
    Parameter("solid.clamp", "str", "full", "",
              "A clamped end on the solid: full (every displacement of the face fixed) or sliding (the "
              "displacement along the face's normal fixed, the section free to contract laterally, as beam "
              "theory assumes; in any orientation of the mesh).",
              choices=("full", "sliding")),
    Parameter("solid.mesh", "str", "", "",
              "Mesh file read by meshio (gmsh .msh, .vtu, .inp, .xdmf); relative paths resolve against "
              "the scene's folder. Its boundaries named root and tip carry the supports. Empty: a beam "
              "mesh generated from [body] and [solid]."),
    Parameter("solid.fix", "list of str", (), "",
              'More Dirichlet conditions on named mesh boundaries, each "BOUNDARY:WHAT", WHAT one of '
              "clamped, sliding, pinned, or the displacement components to fix on every node of the "
              'boundary (x, y, z, xy, xz, yz, xyz): for example ["cut:x", "hole:clamped"].'),
    Parameter("solid.volumetric", "str", "full", "",
              "Quadrature of the volumetric stress lambda tr(E) I: the element's full rule, or reduced "
              "(selective reduced integration, 2x2x2 points on hex2): the remedy for volumetric locking, "
              "which a run warns of from material.poisson >= 0.45.", choices=("full", "reduced")),
    Parameter("solid.quadrature", "int", 0, "",
              "Exactness order of the quadrature per element; 0 chooses (hex2, hexs2: 5, i.e. 27 points; "
              "tetp2: 4; hex1: 3; tetp1: 2).", Range(0, 12)),
    # the reduced solid's defaults for a first scene (issue 23, item 6): modes chosen, the basis at speed
    Parameter("reduced.modes", "int", 0, "",
              "Vibration modes of the reduced solid (--model reduced; flexdyn reduce --modes): the lowest "
              "about the reference state; at most the mesh's free coordinates less one. 0: the fewest, from "
              "4 to 8, whose a-priori error estimate (the first mode left out against the run's excitation "
              "and twice the lowest frequency) is within a tenth of reduced.tolerance.", _NON_NEGATIVE),
    Parameter("reduced.tolerance", "float", 0.05, "-",
              "Error of the reduced solid, relative to each probe component's peak, that its estimate (the "
              "full solid's residual at sampled recorded states, and the first mode left out; summary.json "
              "reduction.estimate) may reach before the run warns; it chooses the modes when "
              "reduced.modes = 0.", _POSITIVE),
    Parameter("reduced.derivatives", "str", "static", "",
              "What the reduced basis adds to the modes: static (the static responses to the frame's "
              "loads and the modes' static derivatives, the membrane-bending coupling), loads (the load "
              "responses only) or none (the modes alone: no centrifugal stiffening).",
              choices=("static", "loads", "none")),
    Parameter("reduced.speed", "float", None, "rad/s",
              "Constant spin about the motion's axis of the state the reduced basis is computed about "
              "(0: the body at rest). Not given: the run's own speed, the rate about the spin axis of "
              "largest magnitude over the run (0 for a motion without a spin axis)."),
    Parameter("reduced.quadrature", "str", "exact", "",
              "Quadrature of the reduced elastic tensors: exact (every element; the build costs about "
              "6 n_points (N(N+1)/2)^2 flops) or ecsw (energy-conserving sampling and weighting: a few "
              "elements with non-negative weights fitted to training forces, for large meshes).",
              choices=("exact", "ecsw")),
    # the reduction at 10^6 unknowns (issue 23, item 4): the basis' stiffness solves without factors
    Parameter("reduced.solver", "str", "auto", "",
              "How the reduced basis solves with the stiffness: direct (its factors: the modes by "
              "shift-invert), iterative (conjugate gradients and LOBPCG preconditioned by the two-level "
              "cycle on the section planes; memory in proportion to the stiffness, for meshes whose factors "
              "do not fit) or auto (iterative from 300,000 free coordinates).",
              choices=("auto", "direct", "iterative")),
    Parameter("reduced.file", "str", "", "",
              "A saved reduced model (flexdyn reduce) to use; it must match the scene's mesh, material, "
              "supports, loads and [reduced] keys. Empty: the file flexdyn reduce writes by default "
              "(SCENE-HASH.reduced.npz in $XDG_CACHE_HOME/flexdyn, else ~/.cache/flexdyn) when it "
              "matches, else built anew (with a message). Relative paths resolve against the scene's folder."),
    Parameter("study.ladder", "str", "time", "",
              "What `flexdyn study` refines: the step (time), the span (space: beam modes or elements, "
              "solid elements along the span), the solid's element type (element), the solid's section "
              "(section: solid.section_elements) or each integrator's step (integrator: one time ladder "
              "per study.integrators entry, each with its own order).",
              choices=("time", "space", "element", "integrator", "section")),
    Parameter("study.levels", "int", 4, "",
              "Levels of a time, space, section or integrator ladder: the step halved from 2 time.step, "
              "the count doubled from half the scene's (section: from the scene's).", Range(3)),
    Parameter("study.steps", "list of float", (), "s",
              "Explicit steps of a time or integrator ladder, coarse to fine (replaces study.levels).",
              check=_POSITIVE),
    Parameter("study.counts", "list of int", (), "",
              "Explicit counts of a space ladder (beam modes or elements, solid elements along the span) "
              "or a section ladder (section elements), coarse to fine.", check=_COUNT),
    Parameter("study.elements", "list of str", ("hexs2", "tetp2", "hex2"), "",
              "Element types of an element ladder; without study.reference the last one is the reference.",
              choices=("hex2", "hexs2", "tetp2", "hex1", "tetp1")),
    Parameter("study.integrators", "list of str", ("newmark", "hht", "generalized-alpha"), "",
              "Integrators of an integrator ladder.", choices=("newmark", "hht", "generalized-alpha")),
    Parameter("study.probe", "str", "", "", "Probe whose history is measured; empty: the first probe."),
    Parameter("study.component", "str", "v", "", "Displacement component measured.", choices=("u", "v", "w")),
    Parameter("study.reference", "str", "", "",
              "CSV reference history (a header row with t and the column PROBE.COMPONENT, e.g. a run's "
              "history.csv or a study's reference.csv), relative to the scene file's folder; empty: "
              "Richardson extrapolation of the finest levels."),
    Parameter("probes", "table", None, "",
              "Points whose displacements are recorded, one `[probes.NAME]` table each, NAME matching "
              '`[A-Za-z_][A-Za-z0-9_]*`. Without a `[probes]` table: a single probe "tip" at s = body.length.'),
    Parameter("probes.<name>.s", "float", None, "m",
              "Arc length of the probe from the root along the undeformed centre line, at most "
              "body.length (the section mean on the solid path; on a generated tube, whose centre is no material "
              "point, the mean over its mid-wall circle). Give s or point.", _NON_NEGATIVE),
    Parameter("probes.<name>.point", "list of float", None, "m",
              "Body-frame position (x, y, z) of a material point of the undeformed solid (solid path "
              "only; it must lie in the mesh). Give s or point.", size=3),
)
"""Every scene key, in documentation order."""

BY_KEY = {p.key: p for p in PARAMETERS}
"""Parameter by dotted key."""
PLAIN = {p.key: p for p in PARAMETERS if p.section != "probes"}
"""The parameters with one value each (all but the probe tables), by key."""
PROBE_S = BY_KEY["probes.<name>.s"]
PROBE_POINT = BY_KEY["probes.<name>.point"]
SECTIONS = dict.fromkeys(p.section for p in PLAIN.values() if p.section)
"""The tables of a scene (without probes), in documentation order."""
