"""A 3D Saint Venant-Kirchhoff body in a moving frame: Eqs. (14)-(51) on scikit-fem elements.

Generalized coordinates are the nodal displacements ``d`` in the body frame;
the shape functions are the paper's assumed deflection forms, ``gamma^d_j =
N_j`` (Eq. 30).  The residual is ``-(Q + Q* + Q^E)`` of Eq. (50):

    R = int rho N^T ( A r_G'' + [w~']r0 + [w~]^2 r0 + [w~']d + [w~]^2 d + 2[w~]d' + d'' ) dV
        + int P : grad N dV  -  Q,

the inertia bracket of Eq. (44) (ERRATA) and the elastic force of Eq. (46).
Because ``N = N_a I`` for Lagrange elements, every inertia term is the scalar
mass ``M_ab = int rho N_a N_b`` (or the moments ``m0_a = int rho N_a``, ``m1_a
= int rho N_a r0``) times a 3x3 matrix built from ``w``, ``w'`` and
``A r_G''``: the operators are assembled once, and each evaluation combines
them with those matrices.  The elastic force and tangent come from the
vectorized kernel of :mod:`flexdyn.models.solid.elasticity`, scattered into a fixed
sparsity pattern of the free coordinates: the supports are the linear constraint ``u = T q`` of
:mod:`flexdyn.models.solid.supports` (the elimination of components, and on an oblique support the
components in the face's own frame).
"""

import math
import warnings

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, FacetBasis, LinearForm

from ...solvers.corotation import NodalFrames, polar_rotations
from ...solvers.equilibrium import deflected_equilibrium
from ...errors import SceneError
from ...kinematics.rotations import skew
from ..damping import structural_damping
from ..protocol import FRAME_TERMS, DisplacementCoordinates, driven_terms
from .assembly import chunks, pattern, positions, scatter_add, scatter_blocks
from .frame_factors import FrameFactors
from .elasticity import ElasticKernel, SelectiveKernel, lame, pk2_stress, von_mises
from .mesh import (REDUCED_ORDER, TUBE_SECTORS, beam_mesh, boundary_area, element_for, generated_section, load_mesh,
                   section_description, section_points)
from .prolongation import linear_prolongation, section_prolongation
from .supports import FIXES, Supports, fixed_directions

__all__ = ["SolidModel", "TERMS"]

#: Names of the generalized-force terms a solid model can assemble.
TERMS = (
    "relative_inertia",
    "coriolis",
    "centrifugal_r0",
    "centrifugal_d",
    "euler_r0",
    "euler_d",
    "base_translation",
    "gravity",
    "elastic",
    "applied_load",
)
_BEAM_ONLY = ("rotary_inertia", "shear")
#: Poisson's ratio from which a fully integrated displacement element locks volumetrically (lambda/mu >= 9).
NEAR_INCOMPRESSIBLE = 0.45


def locking_warning(element, poisson, volumetric):
    """The volumetric-locking warning for ``poisson`` on ``element``, or None.

    At ``nu >= NEAR_INCOMPRESSIBLE`` the fully integrated volumetric term ``lambda
    tr(E)`` imposes near-incompressibility at every quadrature point, more
    constraints than a displacement element can meet: it locks (the measured
    static tip deflection of a hex2 cantilever at nu = 0.49 is 2.6 % short, 0.4 %
    at nu = 0.3).  The remedy is ``solid.volumetric = "reduced"``.
    """
    if poisson < NEAR_INCOMPRESSIBLE or volumetric == "reduced":
        return None
    lam, mu = lame(1.0, poisson)
    return (f"near-incompressible material (nu = {poisson:g}, lambda/mu = {lam / mu:.3g}): the fully "
            f"integrated {element} element locks volumetrically; set solid.volumetric = \"reduced\" "
            "(selective reduced integration of the volumetric term)")


def _vector(components):
    """A load of two (x, y) or three components as a 3-vector."""
    return np.concatenate([np.asarray(components, dtype=float), np.zeros(3 - len(components))])


class SolidModel(FrameFactors, DisplacementCoordinates):
    """Residual and tangents of an SVK solid on a moving base.

    Parameters
    ----------
    mesh : skfem.Mesh
        Hexahedral or tetrahedral mesh in body-frame coordinates (m), with the
        boundaries the supports name.
    element : str
        Key of :data:`flexdyn.models.solid.mesh.ELEMENTS`.
    density, young, poisson : float
        rho (kg/m^3), E (Pa), nu.
    motion : flexdyn.kinematics.motion.RigidMotion
        Prescribed motion of the body frame: any rotation and origin path.
    fixed : dict
        Boundary name -> support (one of :data:`~flexdyn.models.solid.supports.FIXES`: ``clamped``, ``sliding``,
        ``pinned``, or the components to fix on every node, such as ``"x"``; their directions:
        :func:`~flexdyn.models.solid.supports.fixed_directions`).
    strain : {"green", "linear"}
        Green strain, or the linear theory (small strain, no geometric stiffness).
    drop : iterable of str
        Terms to leave out on purpose.
    probes : dict
        Name -> ``(points, weights)``: a probe reports the weighted mean of the
        displacements at its points (one point, or a section).
    quadrature : int, optional
        Exactness order of the element quadrature.
    tractions : dict, optional
        Boundary name -> traction vector (Pa) in body components, fixed in the
        body frame (Eq. 39): follower loads.
    body_force : (3,) array_like, optional
        Force per unit volume (N/m^3) in body components.
    dead_tractions : dict, optional
        Boundary name -> traction vector (Pa) in inertial components: a dead load,
        turned into body components by the motion's ``A(t)`` at each evaluation.
    dead_body_force : (3,) array_like, optional
        Force per unit volume (N/m^3) in inertial components, likewise.
    gravity : (3,) array_like, optional
        Gravitational acceleration (m/s^2) in inertial components, mapped into the
        body frame by the motion's ``A(t)`` each evaluation (Eq. 36).
    volumetric : {"full", "reduced"}
        Quadrature of the volumetric stress ``lambda tr(E) I``: the element's, or the
        reduced rule of :data:`flexdyn.models.solid.mesh.REDUCED_ORDER` (selective reduced
        integration, :class:`flexdyn.models.solid.elasticity.SelectiveKernel`).
    frame_terms : iterable of str, optional
        The frame's inertia terms to assemble (names in
        :data:`flexdyn.models.protocol.FRAME_TERMS`); default: those the motion drives
        (:func:`flexdyn.models.protocol.driven_terms`).  A frame whose motion is an
        unknown (:mod:`flexdyn.models.solid.free`) names them.

    The coordinates are the free nodal displacements (kind ``"displacement"``, scale 1 m): the body
    components, and on the nodes of an oblique support the components in its face's frame (``u = T q``,
    :attr:`supports`, a :class:`flexdyn.models.solid.supports.Supports`).

    Attributes
    ----------
    warnings : list of str
        What the set-up warned about (linear elements, volumetric locking); each is
        also issued as a Python warning and lands in a run's summary.
    """

    #: the structural damping of a run (:mod:`flexdyn.models.damping`; set by ``from_scene``), or None
    damping = None
    #: what section the mesh is of, a sentence (:func:`~flexdyn.models.solid.mesh.section_description`; set by
    #: ``from_scene``), or None
    meshed_section = None

    def __init__(self, mesh, element, density, young, poisson, motion, fixed, strain="green", drop=(),
                 probes=None, quadrature=None, tractions=None, body_force=(0.0, 0.0, 0.0),
                 gravity=(0.0, 0.0, 0.0), volumetric="full", frame_terms=None, dead_tractions=None,
                 dead_body_force=(0.0, 0.0, 0.0)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            elem, order = element_for(element, mesh)
        self.warnings = [str(w.message) for w in caught]
        locking = locking_warning(element, poisson, volumetric)
        self.warnings += [locking] if locking else []
        for text in self.warnings:
            warnings.warn(text, stacklevel=2)
        basis = Basis(mesh, elem, intorder=quadrature or order)
        self.mesh, self.basis, self.motion, self.strain = mesh, basis, motion, strain
        self.nodes = basis.N
        self.X = basis.doflocs.T.copy()  # undeformed node positions r0 (m)
        self.density = density
        self.gravity = np.asarray(gravity, dtype=float)
        lam, mu = lame(young, poisson)
        self.lame = lam, mu

        drop = set(drop)
        for name in drop & set(_BEAM_ONLY):
            raise SceneError(f"the term {name!r} belongs to the beam path; the solid has it built in",
                             key="terms.drop")
        has_load = bool(tractions) or any(body_force) or bool(dead_tractions) or any(dead_body_force)
        frame = driven_terms(motion) if frame_terms is None else {t: t in frame_terms for t in FRAME_TERMS}
        active = {
            **frame,
            "relative_inertia": True,
            "gravity": any(gravity),
            "elastic": True,
            "applied_load": has_load,
        }
        self.terms = tuple(t for t in TERMS if active[t] and t not in drop)
        self._on = set(self.terms)

        gradients = np.stack([b[0].grad for b in basis.basis])  # (nloc, 3, nel, nqp)
        self._elastic = ElasticKernel(np.ascontiguousarray(gradients.transpose(2, 3, 0, 1)), basis.dx,
                                      basis.element_dofs.T.copy(), lam, mu, linear=strain == "linear")
        if volumetric == "reduced":
            reduced = Basis(mesh, elem, intorder=REDUCED_ORDER[element])
            g = np.stack([b[0].grad for b in reduced.basis])
            self._elastic = SelectiveKernel(self._elastic, np.ascontiguousarray(g.transpose(2, 3, 0, 1)),
                                            reduced.dx)

        @BilinearForm
        def mass(u, v, w):
            return density * u * v

        @LinearForm
        def moment0(v, w):
            return density * v

        self.scalar_mass = mass.assemble(basis).tocsr()
        self.m0 = moment0.assemble(basis)
        self.m1 = np.column_stack([
            LinearForm(lambda v, w, i=i: density * w.x[i] * v).assemble(basis) for i in range(3)])
        self.load = self._applied(mesh, elem, basis, tractions or {}, body_force, quadrature or order)
        dead = self._applied(mesh, elem, basis, dead_tractions or {}, dead_body_force, quadrature or order)
        self.dead_load = dead if np.any(dead) else None  # (nodes, 3), inertial components

        self.supports = Supports(self.nodes, *fixed_directions(mesh, basis, self.X, motion, fixed, self._boundary))
        self._free = self.supports.free
        self.ndof = self._free.size
        self._nnz = None  # the tangent's pattern, made at the first tangent (:meth:`_pattern`)
        self._frame_operators = None  # (mean shape-function gradients, node-element incidence) of nodal_frames
        self.probe_names = list((probes or {}).keys())
        self._probe = self._probe_matrix(probes or {})

    # -- set-up ------------------------------------------------------------------

    def _applied(self, mesh, elem, basis, tractions, body_force, order):
        """Generalized applied forces (Eqs. 36, 39) as nodal vectors (nnodes, 3), N."""
        load = np.outer(self.m0 / self.density, body_force) if any(body_force) else np.zeros((self.nodes, 3))
        for name, traction in tractions.items():
            if not any(traction):
                continue
            fb = FacetBasis(mesh, elem, facets=self._boundary(name), intorder=order)
            area = LinearForm(lambda v, w: v).assemble(fb)
            load += np.outer(area, traction)
        return load

    def _boundary(self, name):
        boundaries = self.mesh.boundaries or {}
        if name not in boundaries:
            raise SceneError(f"the mesh has no boundary named {name!r} (it has: "
                             f"{', '.join(boundaries) or 'none'})", key="supports")
        return boundaries[name]

    def _pattern(self):
        """Fixed CSR pattern of the free coordinates (from the node graph: :func:`assembly.pattern`), made at the
        first tangent (:meth:`evaluate_factors`; a reduced model read from its file never forms one), and
        the int32 scatter maps into it: of the element tangents, built a chunk of elements at a time, and
        of the nine 3x3 blocks of each scalar mass entry (:mod:`flexdyn.models.solid.assembly`).  The
        coordinates are those of the supports' nodal frames (:class:`~flexdyn.models.solid.supports.Supports`):
        the element tangents and mass entries that touch a turned node are turned into them."""
        free_index = np.full(3 * self.nodes, -1)
        free_index[self._free] = np.arange(self._free.size)
        elements = self._elastic.nodes  # (nel, nloc)
        nel, nloc = elements.shape
        size = 3 * nloc
        dofs = (3 * elements[:, :, None] + np.arange(3)).reshape(nel, size)  # node-major
        self._element_dofs = dofs.ravel()
        # element groups of bounded size: peak memory follows the matrix, not the element tangents
        self._chunks, self._element_size = chunks(nel, size * size), size
        self._kernels = [self._elastic.subset(c) for c in self._chunks]
        self._turned_elements = [self.supports.element_frames(elements[c]) for c in self._chunks]
        self._indptr, self._indices = pattern(elements, free_index)
        self._nnz = self._indices.size
        self._el_positions = np.empty(nel * size * size, dtype=np.int32)
        for c in self._chunks:
            positions(dofs[c], free_index, self._indptr, self._indices,
                      out=self._el_positions[c.start * size * size:c.stop * size * size])
        # where the 3x3 blocks of kron(M, e_i e_k^T) land, nine positions for each entry of M (in the
        # order of M.data, which evaluate_factors scatters)
        M = self.scalar_mass
        self._mass_positions = np.empty(9 * M.nnz, dtype=np.int32)
        rows = np.repeat(np.arange(self.nodes), np.diff(M.indptr))
        for c in chunks(M.nnz, 9):
            positions(3 * rows[c, None] + np.arange(3), free_index, self._indptr, self._indices,
                      columns=3 * M.indices[c, None].astype(np.int64) + np.arange(3),
                      out=self._mass_positions[9 * c.start:9 * c.stop])
        # the entries that touch a turned node take their block B_a^T block B_b, entry by entry
        turned = self.supports.turned(rows, M.indices)
        self._mass_values = M.data[~turned]
        self._mass_turned = None
        if turned.any():
            blocks = self._mass_positions.reshape(-1, 9)
            self._mass_turned = (M.data[turned], blocks[turned].ravel(), self.supports.frames_of(rows[turned]),
                                 self.supports.frames_of(M.indices[turned]))
            self._mass_positions = np.ascontiguousarray(blocks[~turned].ravel())

    def _probe_matrix(self, probes):
        """(3 n_probes, ndof) matrix of the probes' mean displacements."""
        rows = []
        for name, (points, weights) in probes.items():
            points = np.asarray(points, float)
            try:
                P = self.basis.probes(points.T).toarray()  # (npts, nodes)
            except (ValueError, IndexError) as exc:  # skfem's finder: not found, or a degenerate mesh
                raise SceneError(f"probe {name!r} at {points.tolist()} is not inside the mesh ({exc})",
                                 key=f"probes.{name}") from exc
            mean = np.asarray(weights, float) @ P / np.sum(weights)
            rows += [self.supports.restrict(np.kron(mean, np.eye(3)[c])) for c in range(3)]
        return np.array(rows).reshape(-1, self.ndof) if rows else np.zeros((0, self.ndof))

    @classmethod
    def from_scene(cls, scene, motion, frame_terms=None):
        """The solid of a scene: ``[body]``, ``[material]``, ``[solid]``, ``[supports]``, ``[loads]``;
        ``frame_terms`` as in the constructor."""
        if scene.solid.mesh:
            mesh = load_mesh(scene.solid.mesh)
            density, shape, generated = scene.material.density, None, None
        else:
            mesh = beam_mesh(scene)
            generated = generated_section(scene)
            shape, dimensions, density = generated
        x0 = scene.root_x
        fixed = {}
        for end in ("root", "tip"):
            kind = getattr(scene.supports, end)
            if kind == "clamped" and scene.solid.clamp == "sliding":
                kind = "sliding"
            if kind != "free":
                fixed[end] = kind
        for entry in scene.solid.fix:
            name, _, what = entry.partition(":")
            if not name or what not in FIXES:
                raise SceneError(f"expected 'BOUNDARY:WHAT' with WHAT one of {', '.join(FIXES)}, got {entry!r}",
                                 source=scene.source, key="solid.fix")
            fixed[name] = what
        probes = {}
        for name, at in scene.probes.items():
            if isinstance(at, tuple):
                probes[name] = ([at], [1.0])
            elif shape:
                probes[name] = section_points(x0 + at, shape, dimensions,
                                              sectors=TUBE_SECTORS * scene.solid.section_elements)
            else:
                probes[name] = ([(x0 + at, 0.0, 0.0)], [1.0])
        tractions, body_force = cls.scene_loads(scene, mesh, generated=shape is not None)
        follower = scene.loads.frame == "body"
        none = ({}, (0.0, 0.0, 0.0))
        dead = none if follower else (tractions, body_force)
        model = cls(mesh, scene.solid.element, density, scene.material.young, scene.poisson, motion, fixed,
                    scene.terms.strain, scene.terms.drop, probes, scene.solid.quadrature or None,
                    *((tractions, body_force) if follower else none), scene.loads.gravity, scene.solid.volumetric,
                    frame_terms, dead_tractions=dead[0], dead_body_force=dead[1])
        model.damping = structural_damping(model, scene.damping, scene.source, modal=False)  # ratios: refused
        model.meshed_section = section_description(scene, generated)
        return model

    @staticmethod
    def scene_loads(scene, mesh, generated):
        """``(tractions, body_force)`` of ``[loads]`` in the components of ``loads.frame`` (Pa, N/m^3):
        ``tip_force`` spread evenly over the boundary ``tip``, ``line_load`` over a ``generated`` beam mesh's
        section (the area of its ``root`` face), ``traction`` on its named boundaries."""
        loads = scene.loads
        tractions = {}
        for name, traction in (loads.traction or {}).items():
            if name not in (mesh.boundaries or {}):
                raise SceneError(f"the mesh has no boundary named {name!r} (it has: "
                                 f"{', '.join(mesh.boundaries or {}) or 'none'})", key=f"loads.traction.{name}")
            tractions[name] = np.asarray(traction, dtype=float)
        if any(loads.tip_force):
            area = boundary_area(mesh, "tip", "loads.tip_force")
            tractions["tip"] = tractions.get("tip", 0.0) + _vector(loads.tip_force) / area
        body_force = (0.0, 0.0, 0.0)
        if any(loads.line_load):
            if not generated:
                raise SceneError("loads.line_load (force per unit length of a beam) needs a generated beam "
                                 "mesh; on a mesh file give a body force through the Python API (SolidModel "
                                 "body_force, N/m^3)", key="loads.line_load")
            body_force = tuple(_vector(loads.line_load) / boundary_area(mesh, "root", "loads.line_load"))
        return tractions, body_force

    @staticmethod
    def section_probe(x, depth, width, points=4):
        """Gauss points and weights over the rectangular section ``depth`` (y) x ``width`` (z) at ``x`` (a section
        mean: :func:`~flexdyn.models.solid.mesh.section_points`)."""
        return section_points(x, "rectangle", {"width": depth, "height": width}, points)

    # -- the model interface --------------------------------------------------------

    @property
    def kernel(self):
        """The elastic kernel (:class:`flexdyn.models.solid.elasticity.ElasticKernel` or ``SelectiveKernel``)."""
        return self._elastic

    def field(self, q):
        """Nodal displacements (nnodes, 3), body components, of the coordinates ``q``: ``T q``
        (:class:`~flexdyn.models.solid.supports.Supports`), zero along the supports' fixed directions."""
        return self._full(q)

    def _full(self, q):
        return self.supports.full(q)

    def _frame_matrices(self, t):
        """The 3x3 factors of Eq. (44) at time t, inactive terms left out: see :meth:`frame_factors`."""
        m = self.motion
        return self._factors_of(m.omega(t), m.omega_dot(t), m.base_acceleration(t), m.attitude(t))

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (N per coordinate) and the sparse ``cq dR/dq + cv dR/dv + ca dR/da``, with the structural
        damping (:mod:`flexdyn.models.damping`) of a run."""
        load = self.load if self.dead_load is None else self.applied_load(self.motion.attitude(t))
        r, J = self.evaluate_factors(self._frame_matrices(t), q, v, a, cq, cv, ca, tangent, load)
        return (r, J) if self.damping is None else self.damping.add(r, J, v, cv)

    def evaluate_in_frame(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """:meth:`evaluate` in a frame state given rather than prescribed (a
        :class:`flexdyn.kinematics.motion.FrameState`): a frozen speed for the modes, or a frame
        whose motion is an unknown (:mod:`flexdyn.models.solid.free`)."""
        factors = self.factors_in(frame)
        return self.evaluate_factors(factors, q, v, a, cq, cv, ca, tangent, self.applied_load(frame.attitude))

    def frame_rows(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """The solid as a body of a system (:class:`flexdyn.models.protocol.FrameRows`), built with every frame
        term and without gravity or dead loads.  Its rows are :meth:`evaluate_in_frame`'s (sparse tangent);
        the wrench on its frame and its blocks are the free solid's translation and rotation rows
        (:class:`flexdyn.models.solid.free.FreeSolidModel`, Eq. 51 on nodal fields) with the frame at rest
        in its own components: ``r_G'' = a0``, ``omega``, ``omega'``, the attitude the identity.  Not
        optimized: the free solid's dense rows are evaluated at each of (1, 0, 0), (0, 1, 0), (0, 0, 1)."""
        from ..protocol import FrameRows
        from .free import FreeSolidModel

        if self._free_frame is None:
            self._free_frame = FreeSolidModel(self)
        free, n = self._free_frame, self.ndof
        r, J = self.evaluate_in_frame(frame, q, v, a, cq, cv, ca, tangent)
        zero = np.zeros(3)
        Q, V = np.concatenate([q, zero, zero]), np.concatenate([v, zero, frame.omega])
        A = np.concatenate([a, frame.base_acceleration, frame.omega_dot])
        if not tangent:
            return FrameRows(r, None, free.evaluate(frame.t, Q, V, A, 0.0, 0.0, 0.0, False)[0][n:], None, None, None)
        Jq, Jv, Ja = (free.evaluate(frame.t, Q, V, A, *c)[1] for c in ((1, 0, 0), (0, 1, 0), (0, 0, 1)))
        W = free.evaluate(frame.t, Q, V, A, 0.0, 0.0, 0.0, False)[0][n:]
        frame_columns = [np.hstack([Jv[rows, n + 3:], Ja[rows, n + 3:], Ja[rows, n:n + 3]])
                         for rows in (slice(0, n), slice(n, None))]
        return FrameRows(r, J, W, cq * Jq[n:, :n] + cv * Jv[n:, :n] + ca * Ja[n:, :n], *frame_columns)

    _free_frame = None

    def frame_kernel(self):
        """No compiled :meth:`frame_rows`: the solid's tangent is sparse (the system's compiled loop is dense)."""
        return "a solid body has no compiled form (its tangent is sparse)"

    def attachment(self, at, source=None, key=None):
        """Where a joint sits on the solid (:class:`flexdyn.models.protocol.Attachment`, a rotation vector
        ``G q``): at a material point ``[x, y, z]`` of the mesh, moving with the displacement there and
        turning by ``curl u / 2``; or on a named boundary ``{"boundary": name}``, at its centroid, moving
        with its mean displacement and turning by its least-squares rotation
        (:mod:`flexdyn.models.solid.attachment`)."""
        from ..protocol import Attachment
        from .attachment import boundary_rows, point_rows

        if isinstance(at, dict):
            name = at.get("boundary")
            boundaries = self.mesh.boundaries or {}
            if name not in boundaries:
                raise SceneError(f"the solid's mesh has no boundary {name!r} (it has: {', '.join(boundaries) or 'none'})",
                                 source=source, key=key)
            x0, N, G = boundary_rows(self.basis, boundaries[name])
        else:
            x0 = np.asarray(at, dtype=float)
            N, G = point_rows(self.basis, x0, source, key)
        return Attachment(x0, N[:, self._free], G[:, self._free], np.zeros((3, self.ndof)))

    def applied_load(self, attitude):
        """Nodal applied forces (nodes, 3), N, body components: the follower loads plus the dead loads
        turned by ``attitude`` (``A``: body components = ``A @`` inertial ones)."""
        return self.load if self.dead_load is None else self.load + self.dead_load @ attitude.T

    def evaluate_factors(self, factors, q, v, a, cq, cv, ca, tangent=True, load=None):
        """:meth:`evaluate` with the frame's factors (:meth:`frame_factors`); ``load``: the nodal
        applied forces (:meth:`applied_load`), the follower loads when omitted."""
        U, V, Acc = self._full(q), self._full(v), self._full(a)
        coriolis, on_d, on_r0, base = factors
        r = np.zeros((self.nodes, 3))
        if self._nnz is None:  # a reduced model's solid never forms it
            self._pattern()
        data = np.zeros(self._nnz) if tangent else None
        if "elastic" in self._on:
            n = self._element_size
            for chunk, kernel, turned in zip(self._chunks, self._kernels, self._turned_elements):
                f_e, K_e = kernel.force(U, tangent)
                dofs = self._element_dofs[chunk.start * n:chunk.stop * n]
                r += np.bincount(dofs, weights=f_e.ravel(), minlength=r.size).reshape(-1, 3)
                if tangent:
                    if turned is not None:
                        K_e[turned[0]] = self.supports.turn_tangents(K_e[turned[0]], turned[1])
                    scatter_add(data, self._el_positions[chunk.start * n * n:chunk.stop * n * n], K_e, cq)
        inertia = Acc if "relative_inertia" in self._on else np.zeros_like(Acc)
        r += self.scalar_mass @ (inertia + V @ coriolis.T + U @ on_d.T)
        r += self.m1 @ on_r0.T + np.outer(self.m0, base) - (self.load if load is None else load)
        r = self.supports.restrict(r)
        if not tangent:
            return r, None
        block = cv * coriolis + cq * on_d + (ca * np.eye(3) if "relative_inertia" in self._on else 0.0)
        scatter_blocks(data, self._mass_positions, self._mass_values, block)
        if self._mass_turned is not None:
            values, where, Ba, Bb = self._mass_turned
            scatter_add(data, where, values[:, None, None] * (np.swapaxes(Ba, 1, 2) @ block @ Bb))
        return r, sp.csr_matrix((data, self._indices, self._indptr), shape=(self.ndof, self.ndof))

    def residual(self, t, q, v, a):
        """Residual ``-(Q + Q* + Q^E)`` of Eq. (50)."""
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0, tangent=False)[0]

    # -- what runs report ---------------------------------------------------------------

    def probe(self, q):
        """Body-frame displacements ``(u, v, w)`` of each probe (section means), (n_probes, 3), m."""
        return (self._probe @ q).reshape(-1, 3)

    def smallest_jacobian(self, q):
        """The smallest ``det F`` over the quadrature points: not positive once an element has turned
        inside out, which Saint Venant-Kirchhoff admits past its compression limit (its nominal
        stress peaks at E/(3 sqrt 3) at the stretch 1/sqrt 3).  None for the linear theory."""
        if self.strain == "linear":
            return None
        F = self._elastic.displacement_gradient(self._full(q)) + np.eye(3)
        a, b, c = F[..., 0, :], F[..., 1, :], F[..., 2, :]
        det = (a[..., 0] * (b[..., 1] * c[..., 2] - b[..., 2] * c[..., 1])
               - a[..., 1] * (b[..., 0] * c[..., 2] - b[..., 2] * c[..., 0])
               + a[..., 2] * (b[..., 0] * c[..., 1] - b[..., 1] * c[..., 0]))
        return float(det.min())

    def mass_properties(self):
        """``(m, c, I)``: mass (kg), centre of mass (m) and inertia dyadic about the frame origin (kg m^2)
        of the undeformed body, body components: the data of the rigid special case, Eq. (59).

        Exact for the mesh's geometry: the positions are interpolated by the element (isoparametric),
        so ``int rho x_a x_b dV = X_a . M X_b`` with ``M`` the scalar consistent mass.
        """
        m = float(self.m0.sum())
        second = self.X.T @ (self.scalar_mass @ self.X)  # int rho x x^T dV
        return m, self.m1.sum(axis=0) / m, np.trace(second) * np.eye(3) - second

    def nodal_frames(self, q):
        """The nodes' rotations at ``q``: the polar factor of the mean of the deformation gradients
        ``I + H_e`` of the node's elements, each the element's volume mean (``H_e = sum_a u_a g_ea^T``
        with the mean shape-function gradients ``g_ea``), for the co-rotated kept tangent
        (:mod:`flexdyn.solvers.corotation`).  A rigid rotation ``u = (Q - I) r0`` gives ``Q`` at every node."""
        if self._frame_operators is None:
            k = self._elastic
            mean = np.einsum("eg,egaj->eaj", k.w, k.g) / k.w.sum(axis=1)[:, None, None]  # (nel, nloc, 3)
            nel, nloc = k.nodes.shape
            incidence = sp.csr_matrix((np.ones(nel * nloc), (k.nodes.ravel(), np.repeat(np.arange(nel), nloc))),
                                      shape=(self.nodes, nel))
            incidence = sp.diags(1.0 / np.asarray(incidence.sum(axis=1)).ravel()) @ incidence  # node means
            self._frame_operators = mean, incidence
        mean, incidence = self._frame_operators
        H = np.einsum("eai,eaj->eij", self._full(q)[self._elastic.nodes], mean)
        F = incidence @ (H + np.eye(3)).reshape(-1, 9)
        return NodalFrames(polar_rotations(F.reshape(-1, 3, 3)), self.supports.prolongation)

    def rigid_body_modes(self):
        """The six rigid-body displacement fields of the undeformed body on the free coordinates, (ndof, 6):
        the translations along x, y, z, then the rotations ``e_k x (r0 - centroid)`` about them; the
        near-nullspace of the stiffness that :class:`flexdyn.solvers.linear.AMG` builds its coarse spaces on."""
        x = self.X - self.X.mean(axis=0)
        fields = [np.broadcast_to(e, x.shape) for e in np.eye(3)] + [np.cross(e, x) for e in np.eye(3)]
        return np.column_stack([self.supports.restrict(f) for f in fields])

    def coarse_prolongation(self, kind):
        """The prolongation from a coarse space to the free coordinates, (ndof, m) sparse: the coarse
        level of :class:`flexdyn.solvers.linear.TwoLevel`; ``kind`` ``"linear"``: the linear
        elements on the same mesh (:func:`~flexdyn.models.solid.prolongation.linear_prolongation`),
        ``"sections"``: polynomials on the node planes across the body's axis
        (:func:`~flexdyn.models.solid.prolongation.section_prolongation`).  Each is built on the
        coordinates' own components (a node's support frame, the body axes but on an oblique support's
        nodes): a coarse space for the preconditioner, which any such choice is."""
        if kind == "linear":
            return linear_prolongation(self.mesh, self.basis, self._free)
        return section_prolongation(self.X, self.basis.element_dofs, self._free)

    @property
    def frame_motion(self):
        """The prescribed motion: the body frame follows it."""
        return self.motion

    @property
    def summary_facts(self):
        """``section``: what section the mesh is of (:attr:`meshed_section`), when the scene said."""
        return {} if self.meshed_section is None else {"section": self.meshed_section}

    def max_displacement(self, q):
        """Largest nodal displacement magnitude (m)."""
        U = self._full(q)
        return math.sqrt(float(np.max(np.einsum("ij,ij->i", U, U))))

    def strain_energy(self, q):
        """Elastic energy ``int S : E / 2 dV`` (J)."""
        return self._elastic.energy(self._full(q))

    def jacobi_integral(self, q, v, omega):
        """``T2 - T0 + U - Q.q`` (J) at a constant rate ``omega`` (rad/s) about the motion's axis.

        Conserved by the exact motion at constant spin (Coriolis forces do no work);
        ``T0 = int rho |w x r|^2 / 2`` counts only its coordinate-dependent part.
        """
        U, V = self._full(q), self._full(v)
        W = skew(omega * self.motion.axis)
        W2 = W @ W
        T2 = 0.5 * float(np.sum(V * (self.scalar_mass @ V)))
        T0 = -float(np.sum(U * (self.m1 @ W2.T)) + 0.5 * np.sum(U * (self.scalar_mass @ U @ W2.T)))
        return T2 - T0 + self.strain_energy(q) - float(np.sum(self.load * U))

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: :meth:`initial_displacement` and zero velocities."""
        return self.initial_displacement(shape, amplitude, t), np.zeros(self.ndof)

    def initial_displacement(self, shape, amplitude, t=0.0):
        """Coordinates of an initial lateral deflection: an equilibrium in the frame at time ``t``.

        The body is held by a lateral load (along ``y``) and released: for
        ``cantilever`` a uniform traction on the boundary ``tip`` with ``amplitude``
        the mean ``v`` of the tip face; for ``half-sine`` a uniform body force with
        ``amplitude`` the mean ``v`` of the node plane nearest mid-span.  At speed the
        state includes the centrifugal stretch, so releasing it starts no axial
        vibration; sections turn with the bending, as on the beam path.
        """
        if shape == "none" or amplitude == 0.0:
            return np.zeros(self.ndof)
        load, probe = self.holding_load(shape)
        return deflected_equilibrium(self, load, probe, amplitude, t)

    def holding_load(self, shape):
        """``(load, probe)`` of :meth:`initial_displacement` (free coordinates): the shape of the
        lateral holding load and the row whose product with ``q`` is the deflection it sets."""
        load = np.zeros((self.nodes, 3))
        if shape == "cantilever":
            fb = FacetBasis(self.mesh, self.basis.elem, facets=self._boundary("tip"), intorder=2)
            load[:, 1] = LinearForm(lambda v, w: v).assemble(fb)
            nodes = self.basis.get_dofs(self._boundary("tip")).flatten()
        else:
            load[:, 1] = self.m0 / self.density
            x = self.X[:, 0]
            nearest = x[np.argmin(np.abs(x - 0.5 * (x.min() + x.max())))]
            nodes = np.flatnonzero(np.abs(x - nearest) < 1e-9 * np.ptp(x))
        probe = np.zeros((self.nodes, 3))
        probe[nodes, 1] = 1.0 / nodes.size
        return self.supports.restrict(load), self.supports.restrict(probe)

    # -- VTK -------------------------------------------------------------------------------

    @property
    def _vertices(self):
        """The nodes of :meth:`vtk_geometry`'s points: the vertices (their dofs come first in scikit-fem)."""
        return np.arange(self.mesh.nvertices)

    def vtk_geometry(self):
        """Mesh vertices (m) and linear cells in VTK order (quadratic nodes are not drawn)."""
        from skfem import MeshHex, MeshTet
        from skfem.io.meshio import to_meshio

        nv = self.mesh.nvertices  # vertex dofs come first in scikit-fem
        family = MeshHex if isinstance(self.mesh, MeshHex) else MeshTet
        m = to_meshio(family(self.mesh.p[:, :nv], self.mesh.t))
        return m.points, [(c.type, c.data) for c in m.cells]

    def vtk_fields(self, q, v):
        """Point data: displacement, velocity, and the recovered nodal Green strain, Cauchy stress and
        its von Mises value; cell data: the largest quadrature-point von Mises of each cell.

        Recovery (:meth:`recovered`) is the L2 projection of the quadrature-point field onto the
        nodal basis.  The stress is Cauchy's, ``sigma = F S F^T / det F`` (:meth:`cauchy_stress`).
        """
        U, V = self._full(q), self._full(v)
        E, sigma = self._qp_fields(U)
        nodal = self.recovered(np.concatenate([E.reshape(*E.shape[:2], 9), sigma.reshape(*E.shape[:2], 9)],
                                              axis=-1))[self._vertices]
        return {"displacement": U[self._vertices], "velocity": V[self._vertices],
                "green_strain": nodal[:, :9], "cauchy_stress": nodal[:, 9:],
                "von_mises": von_mises(nodal[:, 9:].reshape(-1, 3, 3))}, {
            "von_mises_max_qp": von_mises(sigma).max(axis=1),
        }

    def peak_stress(self, q):
        """The largest von Mises stress of the Cauchy stress (Pa) and where (undeformed position, m,
        body frame): over the quadrature points and the recovered nodal values, whichever is larger
        (the nodes reach the surface, where bending peaks; the quadrature points lie inside)."""
        sigma = self._qp_fields(self._full(q))[1]
        at_qp = von_mises(sigma)
        at_nodes = von_mises(self.recovered(sigma.reshape(*sigma.shape[:2], 9)).reshape(-1, 3, 3))
        if at_nodes.max() >= at_qp.max():
            k = int(np.argmax(at_nodes))
            return float(at_nodes[k]), self.X[k].copy()
        e, g = np.unravel_index(int(np.argmax(at_qp)), at_qp.shape)
        return float(at_qp[e, g]), self._qp_positions[e, g].copy()

    def _qp_fields(self, U):
        """Green strain and Cauchy stress at the quadrature points, each (nel, nqp, 3, 3)."""
        H = self._elastic.displacement_gradient(U)
        E = self._elastic.strain(H)
        return E, self.cauchy_stress(H, pk2_stress(E, *self.lame))

    def cauchy_stress(self, H, S):
        """``sigma = F S F^T / det F`` (Pa) from displacement gradients ``H`` and 2nd Piola-Kirchhoff
        stresses ``S`` (Eq. 9), each (..., 3, 3); ``S`` itself for the linear theory."""
        if self.strain == "linear":
            return S
        F = H + np.eye(3)
        return F @ S @ np.swapaxes(F, -1, -2) / np.linalg.det(F)[..., None, None]

    def recovered(self, values):
        """Nodal values (nnodes, k) of a quadrature-point field (nel, nqp, k): the L2 projection
        ``M X = int N^T f dV`` with the consistent scalar mass ``M = int N_a N_b dV``
        (factorized once)."""
        lu, moments = self._recovery()
        return lu.solve(moments @ values.reshape(-1, values.shape[-1]))

    def recovery_rows(self, nodes):
        """The rows ``nodes`` of the L2 projection ``P = M^-1 B`` of :meth:`recovered` (len(nodes), nel x nqp):
        the recovered value at node ``i`` of a quadrature-point field ``f`` is ``P[i] . f``; ``P[i] =
        (M^-1 e_i)^T B``, ``M`` being symmetric (one solve a node)."""
        lu, moments = self._recovery()
        unit = np.zeros((self.nodes, len(nodes)))
        unit[np.asarray(nodes, dtype=int), np.arange(len(nodes))] = 1.0
        return np.ascontiguousarray((moments.T @ lu.solve(unit)).T)

    def recovery_moments(self):
        """The moments ``B`` of :meth:`recovered` element by element, ``w_p N_a(x_p)`` (nel, nloc, nqp): of
        the element's local node ``a`` (``self._elastic.nodes``) at its quadrature point ``p``."""
        return np.ascontiguousarray(np.stack([np.asarray(b[0]) for b in self.basis.basis], axis=1)
                                    * self._elastic.w[:, None, :])

    def _recovery(self):
        """``(factors of M, B)`` of :meth:`recovered`, made at the first call."""
        if not hasattr(self, "_projection"):
            from scipy.sparse.linalg import splu

            weighted = np.swapaxes(self.recovery_moments(), 1, 2)  # (nel, nqp, nloc)
            nel, nqp, nloc = weighted.shape
            rows = np.broadcast_to(self._elastic.nodes[:, None, :], weighted.shape).ravel()
            cols = np.broadcast_to(np.arange(nel * nqp).reshape(nel, nqp, 1), weighted.shape).ravel()
            moments = sp.csr_matrix((weighted.ravel(), (rows, cols)), shape=(self.nodes, nel * nqp))
            self._projection = splu((self.scalar_mass / self.density).tocsc()), moments
        return self._projection

    @property
    def _qp_positions(self):
        """Undeformed positions of the quadrature points (nel, nqp, 3), m."""
        return np.moveaxis(np.asarray(self.basis.global_coordinates()), 0, -1)
