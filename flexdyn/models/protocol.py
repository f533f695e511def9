"""The model interface: all that integrators, analyses and outputs know about a model.

A model is the discrete form of Eq. (50), ``R(t, q, v, a) = -(Q + Q* + Q^E) = 0``,
in ``ndof`` generalized coordinates ``q`` with velocities ``v`` and accelerations
``a`` (the generalized speeds of Eq. 54: for a rotation on the rotation group
``v`` is the body angular velocity, see :mod:`flexdyn.models.rigid`).  Every
model in :mod:`flexdyn.models` implements :class:`Model`: the beam, the hub, the
free beam, the solid, the free solid, the rigid body and the constraint wrappers
of :mod:`flexdyn.models.constraints`.  Nothing else is asked of a model, and
nothing probes one with ``hasattr``.

Models whose body frame moves as given (the beam and the solid) are also
:class:`FrameModel`: they evaluate in a frame state handed in
(:class:`flexdyn.kinematics.motion.FrameState`), which is how the hub, the free
beam and the free solid drive them with a frame motion that is an unknown, and
how the modes freeze a speed.

:class:`VectorSpaceDefaults` gives the members whose value is the same for most
models (no state check, no rigid history, no warnings, ``accept`` the identity, a frame
that is not the prescribed motion, no facts of its own in ``summary.json``, no coarse
spaces, no bodies of a system, the histories of a block of steps taken row by row), and
:class:`DisplacementCoordinates` adds the kinds and scales of a model whose coordinates
are all displacements.
"""

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

__all__ = ["BEAM_FRAME", "REDUCED_FRAME", "RIGID_FRAME", "Model", "FrameModel", "Body", "FrameRows", "Attachment", "BodyFrame", "VectorSpaceDefaults", "DisplacementCoordinates", "COORDINATE_KINDS", "FRAME_TERMS",
           "ROTATION_TERMS", "driven_terms"]

#: The body kinds of a system's compiled kernel: the first entry of :meth:`Body.frame_kernel`'s arrays.
RIGID_FRAME, REDUCED_FRAME, BEAM_FRAME = 0, 1, 2

#: What a coordinate is; its kind says in what unit :attr:`Model.coordinate_scales` measures it.
COORDINATE_KINDS = (
    "displacement",  # m (also the beam's assumed-mode amplitudes and Hermite slopes: scale 1)
    "angle",  # rad (a hub angle, a rotation vector increment): scale 1 / (the body's reach, m)
    "multiplier",  # N or N m (a constraint force in the acceleration unknowns): scale in kg per unit
)


@runtime_checkable
class Model(Protocol):
    """The members every model has.  Arrays are float64; ``n = ndof``.

    Attributes
    ----------
    ndof : int
        Number of generalized coordinates ``n``.
    coordinate_kinds : tuple of str, length n
        The kind of each coordinate, one of :data:`COORDINATE_KINDS`.
    coordinate_scales : (n,) array
        What "one unit of change" of each coordinate is for Newton's convergence
        test (:func:`flexdyn.solvers.newton.solve`): the change of coordinate ``i``
        that counts as much as a displacement of 1 m.  1 for a displacement (so the
        test on a pure-displacement model is the plain ``cq max|da|`` in metres);
        ``1 / reach`` rad for an angle (the rotation that moves the farthest
        material point by 1 m); for a multiplier ``lambda_k`` (N) whose unknown is
        its acceleration entry, the force (per m/s^2 of acceleration, kg) whose
        acceleration ``M^-1 A^T`` moves the scaled coordinates by one unit.
    terms : tuple of str
        Names of the generalized-force terms the model assembles (``summary.json``'s ``terms``).
    warnings : sequence of str
        What the set-up warned about (``summary.json``'s ``warnings``).
    probe_names : list of str
        Names of the probes, in the order of :meth:`probe`'s rows.
    size : float
        A length of the undeformed body (m): the default divergence bound of a run.
    rigid_columns : tuple of str
        Column names of ``rigid.csv`` (the rigid coordinates' history, :meth:`rigid_history`);
        empty for a model without rigid coordinates (then no ``rigid.csv`` is written).
    tables : tuple of (str, tuple of str)
        Further CSV outputs of one row per recorded step: ``(file name, column names)`` (a system's
        ``joints.csv`` and ``system.csv``), each row from :meth:`table_row`; empty for most models.
    stress_measure : str or None
        What :meth:`peak_stress` and the VTK stress fields are (``summary.json``'s
        ``stress_measure``); None for a model without stresses (then ``summary.json`` has no
        ``max_von_mises``).
    frame_motion : flexdyn.kinematics.motion.RigidMotion or None
        The prescribed motion the body frame follows (the beam's, the solid's, the reduced
        body's), in which the run writes the probes' inertial positions
        (:class:`flexdyn.analysis.frame_output.InertialView`); None for a frame whose motion is
        an unknown (the hub, the free bodies, the rigid body, the constraint wrappers).
    summary_facts : dict
        Entries the model adds to ``summary.json`` (the reduced model's ``reduction``); empty
        for most models.  Read when the run is set up and again when it ends (after :meth:`observe`).
    mode_component_names : tuple of str
        The components :meth:`mode_components` splits a mode shape into (the 3D beam's ``flap``,
        ``lag``, ``torsion``, ``axial``); empty for a model that does not classify its modes.
    """

    ndof: int
    coordinate_kinds: tuple
    coordinate_scales: np.ndarray
    terms: tuple
    warnings: tuple
    probe_names: list
    size: float
    rigid_columns: tuple
    tables: tuple
    stress_measure: object
    frame_motion: object
    summary_facts: dict
    mode_component_names: tuple

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual and combined tangent at time ``t`` (s).

        Parameters
        ----------
        t : float
        q, v, a : (n,) arrays
            Coordinates, velocities, accelerations.
        cq, cv, ca : float
            Coefficients of the combined tangent.
        tangent : bool
            When False the model may skip the tangent and return None for it (the
            integrator then solves with a kept factorization).

        Returns
        -------
        r : (n,) array
            ``R(t, q, v, a)`` (N per displacement, N m per angle, m/s per velocity constraint).
        J : (n, n) ndarray or scipy sparse matrix or None
            ``cq dR/dq + cv dR/dv + ca dR/da``; None only when ``tangent`` is False.
        """

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``, two (n,) arrays: the state at ``t`` (s) that a run starts from.

        ``shape`` (``"none"``, ``"cantilever"``, ``"half-sine"``) and ``amplitude`` (m) are
        the scene's ``[initial]`` deflection (an equilibrium under a lateral load; models
        without a deflected shape ignore them); ``v0`` holds the model's own initial speeds
        (a hub's rate, a free body's velocities), zero otherwise.
        """

    def observe(self, t, Q, V):
        """Take note of recorded states (times ``t`` (m,), rows ``Q``, ``V`` (m, ndof)), a block at a time
        in the order of the run, for :attr:`summary_facts` at its end (the reduced model's error
        estimate); :attr:`warnings` may grow."""

    def probe(self, q):
        """Displacements of the probes (m): an (n_probes, 3) array, body-frame ``u, v, w``
        (inertial components for the rigid body)."""

    def probe_history(self, Q):
        """:meth:`probe` of each row of ``Q`` (m, ndof): shape (m, n_probes, 3)."""

    def probe_rotations(self, q):
        """The probes' section rotations (rad): an (n_probes, 3) array of rotation vectors from the undeformed
        attitude (body components), or None for a model whose probes are points without a section."""

    def max_displacement(self, q):
        """The largest displacement (m, a float) that a run compares with its divergence bound."""

    def max_displacement_history(self, Q):
        """:meth:`max_displacement` of each row of ``Q`` (m, ndof): shape (m,)."""

    def check_state(self, t, q):
        """None while the state at ``t`` is admissible; else a message saying why it is not
        (the solid: an element turned inside out).  A run fails with that message."""

    def first_inadmissible(self, t, Q):
        """``(i, message)`` of the first row of ``Q`` (m, ndof), at the times ``t`` (m,), that
        :meth:`check_state` refuses, or None."""

    def vtk_geometry(self):
        """``(points, cells)``: (n_points, 3) undeformed positions (m) and a list of
        ``(vtk cell type, (n_cells, k) connectivity)`` for :class:`flexdyn.io.vtk.VTKSeries`."""

    def vtk_fields(self, q, v):
        """``(point_data, cell_data)``: dicts of arrays on :meth:`vtk_geometry`'s points and cells
        (displacement and velocity in m and m/s, strains, stresses in Pa ...)."""

    def rigid_history(self, t, q, v):
        """A row of ``rigid.csv``: ``len(rigid_columns)`` floats (an empty list when there are none)."""

    def table_row(self, name, t, q, v):
        """A row of the table ``name`` of :attr:`tables`: as many floats as its columns."""

    def table_history(self, name, T, Q, V):
        """:meth:`table_row` of each recorded step ``(T[k], Q[k], V[k])`` ((m,), (m, ndof)): m rows."""

    def peak_stress(self, q):
        """``(von Mises (Pa), undeformed body-frame position (m))`` of the largest stress at ``q``, or
        None for a model without stresses (``stress_measure`` None)."""

    def largest_peak_stress(self, Q, above):
        """``(k, value, position)`` of the first row of ``Q`` (m, ndof) whose :meth:`peak_stress` is the
        largest of the rows, if that exceeds ``above`` (Pa); else None."""

    def body_frames(self, t, q):
        """A system's bodies placed at ``(t, q)``: a list of :class:`BodyFrame` (the inertial outputs of a
        system run, :mod:`flexdyn.analysis.system_output`); empty for a model of one body (its frame is
        :attr:`frame_motion`, or an unknown of its own).  At recorded rows (``t`` (m,), ``q`` (m, ndof)) each
        frame's attitude is (m, 3, 3) and its origin (m, 3)."""

    def compiled_kernel(self):
        """``(kernel, data, header)`` for the compiled time loop (:mod:`flexdyn.solvers.blocks`), with two
        more entries, a compiled accept and the slice of ``data`` it moves, for a model that moves on accept
        (:mod:`flexdyn.solvers.kernel`), or a sentence saying why the model steps on the Python loop."""

    def accept(self, state):
        """See each accepted (sub)step's :class:`flexdyn.solvers.newton.State`; return the state to
        continue from.  The identity on a vector space; a model on the rotation group moves its
        reference attitude by the step's rotation and zeroes the increment."""

    def nodal_frames(self, q):
        """The rotations of the model's nodes at ``q`` (a :class:`flexdyn.solvers.corotation.NodalFrames`),
        in which a kept tangent is applied (:class:`flexdyn.solvers.corotation.CorotatedTangent`), or
        None for a model without nodes that carry three displacement coordinates."""

    def mode_components(self, shape):
        """The shares (k,) of a mode shape's (complex coordinates, (n,)) kinetic energy in the components
        :attr:`mode_component_names` (summing to 1): what the modes sweep classifies each mode by; None for
        a model without them."""

    def rigid_body_modes(self):
        """The rigid-body displacement fields of the undeformed body on the coordinates, (ndof, k): the
        stiffness's near-nullspace, on which algebraic multigrid builds its coarse spaces
        (:class:`flexdyn.solvers.linear.AMG`); None for a model without them."""

    def coarse_prolongation(self, kind):
        """The (ndof, m) sparse prolongation from a coarse space of ``kind`` (``"sections"``,
        ``"linear"``) to the coordinates, on which :class:`flexdyn.solvers.linear.TwoLevel` builds
        its coarse level; None for a model without coarse spaces (asked only of a model with
        :meth:`rigid_body_modes`)."""


@runtime_checkable
class FrameModel(Model, Protocol):
    """A model in a body frame whose motion is given (Eq. 44): the beam and the solid."""

    def evaluate_in_frame(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """:meth:`Model.evaluate` in the frame state ``frame``
        (:class:`flexdyn.kinematics.motion.FrameState`: time, angular velocity and its rate,
        attitude, base acceleration) rather than in the model's prescribed motion."""

    def strain_energy(self, q):
        """The elastic energy ``U`` (J) at ``q``."""

    def jacobi_integral(self, q, v, omega):
        """``T2 - T0 + U`` minus the body-fixed loads' work (J) in the frame spinning at the constant
        rate ``omega`` (rad/s) about the motion's axis: conserved by the exact motion at constant spin
        (how :mod:`flexdyn.analysis.stress` measures an integrator's energy drift)."""


class FrameRows(NamedTuple):
    """What a body of a system (:mod:`flexdyn.models.system`) gives at one frame state (Eqs. 51, 56-57).

    The frame state ``s = (omega, omega', a0)`` (9 numbers, body components: angular velocity, its
    rate, the origin's acceleration ``A (r_G'' - g)``, gravity folded in) and the body's own ``n``
    coordinates.  The residual sign is the models' ``R = -(Q + Q* + Q^E)``.

    Attributes
    ----------
    r : (n,) array
        The body's own rows (its ``evaluate_in_frame`` residual).
    J : (n, n) array or sparse matrix or None
        ``cq dr/dq + cv dr/dv + ca dr/da`` at the frame state held; None without a tangent.
    wrench : (6,) array
        ``(F, M)``, body components: the resultant and the moment about the frame origin of the
        body's inertia forces less its applied forces, ``-(Q + Q*)`` on the frame's partial velocities
        (origin velocity, angular velocity: Eq. 57 with ``gamma^d = 0``).  The elastic forces do no
        work on a rigid motion of the frame and are absent.
    wrench_J : (6, n) array or None
        ``cq dW/dq + cv dW/dv + ca dW/da``.
    r_frame : (n, 9) array or None
        ``dr/ds``: plain partial derivatives by the frame state.
    wrench_frame : (6, 9) array or None
        ``dW/ds``.
    """

    r: np.ndarray
    J: object
    wrench: np.ndarray
    wrench_J: object
    r_frame: object
    wrench_frame: object


class Attachment(NamedTuple):
    """Where a joint sits on a body (:meth:`Body.attachment`): the point ``x0 + N q`` (m, body
    components) and its section's rotation, in one of three forms (``N``, ``G``, ``S``: (3, n)):

    - planar (the beam's; rows x and y of ``G`` zero, rows of ``S`` other than x zero): the turn about
      ``z`` by the angle ``atan2(G_z q, 1 + S_x q)`` of the deformed section's direction ``(1 + S_x q, G_z q)``;
    - a rotation vector ``theta = G q`` (the solid's and the reduced body's: the field's ``curl u / 2`` at a
      material point, a face's least-squares rotation on a named boundary; ``S`` zero): the Cayley turn by
      ``2 atan(|theta| / 2)`` about ``theta`` (:func:`flexdyn.models.system.joints.rotation_vector_relative`);
    - on the rotation group (the 3D beam's, ``reference`` given; ``S`` zero): ``exp((G q)~) reference``, the
      increment ``G q`` of the section's rotation on the turn ``reference`` (3, 3) of the last accepted step
      from the undeformed section, which the body moves in place on :meth:`Model.accept`; ``G v`` and ``G a``
      are the section's angular velocity and its rate relative to the body frame
      (:func:`flexdyn.models.system.joints.rotation_group_relative`).
    """

    x0: np.ndarray
    N: np.ndarray
    G: np.ndarray
    S: np.ndarray
    reference: object = None


class BodyFrame(NamedTuple):
    """One body of a system at a state (:meth:`Model.body_frames`): its ``name``, the body (a :class:`Model`),
    the slice of its own coordinates in the system's, and its frame's ``attitude`` ``A`` (3, 3: inertial ->
    body components) and ``origin`` ``r`` (3,: inertial, m)."""

    name: str
    body: object
    coordinates: slice
    attitude: np.ndarray
    origin: np.ndarray


@runtime_checkable
class Body(Protocol):
    """A body of a system (:mod:`flexdyn.models.system`): the three members the assembly asks of it.

    ``frame_rows`` is the body in a frame state given (its rows, and what it puts on its frame);
    ``attachment`` says where a child's joint sits on it; ``frame_kernel`` is ``frame_rows`` for the
    compiled time loop.  Besides these the system reads only the
    :class:`Model` members of the body (``ndof``, ``probe``, ``initial_state`` ...).
    """

    def frame_rows(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """A :class:`FrameRows` at the frame state ``frame``
        (:class:`flexdyn.kinematics.motion.FrameState`; its ``base_acceleration`` is ``A (r_G'' - g)``)."""

    def attachment(self, at, source=None, key=None):
        """The :class:`Attachment` of ``at`` (a point ``[x, y, z]`` or ``{"boundary": name}``); a
        :class:`flexdyn.errors.SceneError` (naming ``source`` and ``key``) for a point outside the body."""

    def frame_kernel(self):
        """``(kind, data, header)``: :meth:`frame_rows` compiled, the body's arrays for the system's kernel
        (:mod:`flexdyn.models.system.kernels`), or a sentence saying why the body has no compiled form
        (then the system steps on the Python loop and ``summary.json``'s ``loop`` says why)."""


class VectorSpaceDefaults:
    """Members with the common value: coordinates in a vector space, no state check,
    no rigid coordinates, no set-up warnings, a frame that is not the prescribed motion, no
    facts of its own for ``summary.json``, and the histories taken row by row."""

    warnings = ()
    rigid_columns = ()
    tables = ()
    stress_measure = None
    frame_motion = None
    mode_component_names = ()

    @property
    def summary_facts(self):
        """No entries of its own in ``summary.json``."""
        return {}

    def observe(self, t, Q, V):
        """Nothing to note of the recorded states."""

    def probe_history(self, Q):
        """:meth:`probe` row by row; a model may take the rows at once."""
        return np.array([self.probe(q) for q in Q]).reshape(len(Q), len(self.probe_names), 3)

    def max_displacement_history(self, Q):
        """:meth:`max_displacement` row by row; a model may take the rows at once."""
        return np.array([self.max_displacement(q) for q in Q], dtype=float)

    def check_state(self, t, q):
        """Every state is admissible."""
        return None

    def first_inadmissible(self, t, Q):
        """``(i, message)`` of the first row of ``Q`` (m, ndof), at the times ``t`` (m,), that
        :meth:`check_state` refuses, or None: what the compiled loop's run checks on each block of
        steps.  None at once while ``check_state`` is this class's (every state admissible)."""
        if type(self).check_state is VectorSpaceDefaults.check_state:
            return None
        for i in range(len(Q)):
            message = self.check_state(float(t[i]), Q[i])
            if message:
                return i, message
        return None

    def rigid_history(self, t, q, v):
        """No rigid coordinates: an empty row."""
        return []

    def probe_rotations(self, q):
        """Point probes: no section rotations."""
        return None

    def table_row(self, name, t, q, v):
        """No further tables (:attr:`tables` is empty)."""
        raise KeyError(f"{type(self).__name__} writes no table {name!r}")

    def table_history(self, name, T, Q, V):
        """:meth:`table_row` row by row; a model may take the rows at once."""
        return [self.table_row(name, t, q, v) for t, q, v in zip(T.tolist(), Q, V)]

    def peak_stress(self, q):
        """No stresses."""
        return None

    def largest_peak_stress(self, Q, above):
        """``(k, value, position)`` of the first row of ``Q`` (m, ndof) whose :meth:`peak_stress` is the
        largest of the rows, if that exceeds ``above`` (Pa); else None: what the compiled loop's run asks
        of each block of output states.  Row by row here; a model may take the rows at once."""
        found = None
        for k, q in enumerate(Q):
            peak = self.peak_stress(q)
            if peak is not None and peak[0] > above:
                above, found = peak[0], (k, peak[0], peak[1])
        return found

    def body_frames(self, t, q):
        """One body: no system's bodies."""
        return []

    def compiled_kernel(self):
        """No compiled kernel: the Python loop."""
        return f"{type(self).__name__} has no compiled kernel"

    def accept(self, state):
        """The identity: the coordinates live in a vector space."""
        return state

    def nodal_frames(self, q):
        """No nodes with three displacement coordinates."""
        return None

    def mode_components(self, shape):
        """No named components."""
        return None

    def rigid_body_modes(self):
        """No rigid-body displacement fields."""
        return None

    def coarse_prolongation(self, kind):
        """No coarse spaces."""
        return None


class DisplacementCoordinates(VectorSpaceDefaults):
    """:class:`VectorSpaceDefaults` for a model whose ``ndof`` coordinates are all displacements
    (scale 1 m): the beam, the solid, a test's oscillator."""

    @property
    def coordinate_kinds(self):
        return ("displacement",) * self.ndof

    @property
    def coordinate_scales(self):
        return np.ones(self.ndof)


#: The frame's inertia terms of Eq. (44) (the beam's and the solid's names).
FRAME_TERMS = ("coriolis", "centrifugal_r0", "centrifugal_d", "euler_r0", "euler_d", "base_translation")
#: Those of a frame turning about a fixed point: what a hub whose speed is an unknown needs.
ROTATION_TERMS = FRAME_TERMS[:5]


def driven_terms(motion):
    """The frame terms a prescribed motion drives, from its ``spinning``, ``accelerating`` and
    ``translating`` flags (:class:`flexdyn.kinematics.motion.AxisSpin`)."""
    return {"coriolis": motion.spinning, "centrifugal_r0": motion.spinning, "centrifugal_d": motion.spinning,
            "euler_r0": motion.accelerating, "euler_d": motion.accelerating,
            "base_translation": motion.translating}
