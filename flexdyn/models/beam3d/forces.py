"""Section forces and moments along the 3D beam's span, and the fibre stresses of a rectangle section.

The section forces are ``F = C (gamma, kappa)`` (:mod:`flexdyn.models.beam3d.section`), in the section frame
``[e1 e2 e3]``: the axial force ``N`` and the shears along ``e2`` (lag) and ``e3`` (flap) in N, the torque
``T`` about ``e1`` and the bending moments about ``e2`` (flap, ``w``) and ``e3`` (lag, ``v``) in N m; each is
what the outer part of the beam (towards the tip) exerts on the inner part through the section.  They are
taken at the Gauss points, where the strains of the reduced quadrature are accurate (Barlow's points),
and carried to the nodes by the degree ``p - 1`` polynomial through an element's ``p`` points (exact for
a force field of that degree: the constant shear and linear moment of a tip load, the quadratic moment of
a uniform load from degree 3), averaged where two elements meet.

A rectangle section of depth ``d`` along ``e2`` and width ``b`` along ``e3`` (the isotropic section of
``body.area`` and ``body.inertia``, :meth:`BeamSection.from_body`) carries at the fibre ``(y, z)``

    sigma = N / A - M_lag y / I_lag + M_flap z / I_flap,        I_lag = b d^3 / 12, I_flap = d b^3 / 12,
    tau_12 = 1.5 V_lag / A (1 - (2 y / d)^2) + T tau_12^T(y, z),
    tau_13 = 1.5 V_flap / A (1 - (2 z / b)^2) + T tau_13^T(y, z),

the shears' parabolic distributions of elementary beam theory and Saint-Venant's torsion stresses per unit
torque (Timoshenko & Goodier, Theory of Elasticity, sec. 109: the stress function's series), and
``von Mises = sqrt(sigma^2 + 3 (tau_12^2 + tau_13^2))``, taken on a grid of 9 x 9 fibres (edges and corners
included, where the bending and torsion maxima lie).
"""

import math
from functools import cached_property

import numpy as np

from .elements import lagrange

__all__ = ["QUANTITIES", "SpanForces", "Rectangle", "SectionOutputs", "body_rectangle", "torsion_stresses"]

#: The section forces and moments, in the order of the section frame's strains (N, N, N, N m, N m, N m).
QUANTITIES = ("axial_force", "shear_lag", "shear_flap", "torque", "moment_flap", "moment_lag")


class SpanForces:
    """The section forces of a :class:`flexdyn.models.beam3d.elements.LineElements` mesh at its nodes, from
    their values at the Gauss points."""

    def __init__(self, mesh):
        gauss = np.polynomial.legendre.leggauss(mesh.points)[0]
        to_nodes = lagrange(gauss, mesh.xi)[0]  # (p + 1, points): the polynomial through the points
        count = np.bincount(mesh.connectivity.ravel(), minlength=mesh.nodes).astype(float)
        #: (nodes, elements * points): the Gauss points' values to the nodes, averaged where elements meet
        self.averaging = np.zeros((mesh.nodes, mesh.connectivity.shape[0], mesh.points))
        for e, nodes in enumerate(mesh.connectivity):
            self.averaging[nodes, e] += to_nodes / count[nodes, None]
        self.averaging = self.averaging.reshape(mesh.nodes, -1)
        self.ends = mesh.connectivity[:, 0].tolist() + [int(mesh.connectivity[-1, -1])]  #: the element ends' nodes
        self.s_ends = mesh.s_nodes[self.ends]

    def at_nodes(self, gauss_forces):
        """(nodes, 6) section forces from their values (elements, points, 6) at the Gauss points."""
        return self.averaging @ gauss_forces.reshape(-1, gauss_forces.shape[-1])


class Rectangle:
    """The fibres of a ``depth`` (along ``e2``, m) x ``width`` (along ``e3``, m) rectangle and their stresses."""

    GRID = 9  #: fibres along each side

    def __init__(self, depth, width):
        self.depth, self.width = float(depth), float(width)
        self.area = self.depth * self.width
        self.i_lag, self.i_flap = self.width * self.depth ** 3 / 12.0, self.depth * self.width ** 3 / 12.0
        y, z = np.meshgrid(np.linspace(-0.5, 0.5, self.GRID) * self.depth,
                           np.linspace(-0.5, 0.5, self.GRID) * self.width, indexing="ij")
        self.y, self.z = y.ravel(), z.ravel()
        self.torsion_12, self.torsion_13 = torsion_stresses(self.depth, self.width, self.y, self.z)
        # (6, 3 fibres): sigma, tau_12 and tau_13 at each fibre per unit of each section force (N, V2, V3, T, M2, M3)
        fibres, zero = self.y.size, np.zeros(self.y.size)
        sigma = [np.full(fibres, 1.0 / self.area), zero, zero, zero, self.z / self.i_flap, -self.y / self.i_lag]
        tau12 = [zero, 1.5 / self.area * (1.0 - (2.0 * self.y / self.depth) ** 2), zero, self.torsion_12, zero, zero]
        tau13 = [zero, zero, 1.5 / self.area * (1.0 - (2.0 * self.z / self.width) ** 2), self.torsion_13, zero, zero]
        self.per_force = np.hstack([np.stack(sigma), np.stack(tau12), np.stack(tau13)])

    def describe(self):
        """What the stresses are (``summary.json``'s ``stress_measure``)."""
        return (f"rectangle {self.depth:.6g} m (lag, e2) x {self.width:.6g} m (flap, e3): "
                "sigma = N/A - M_lag y/I_lag + M_flap z/I_flap, the shears' parabolic 1.5 V/A (1 - (2y/d)^2) and Saint-Venant's torsion stresses, "
                f"von Mises on {self.GRID} x {self.GRID} fibres")

    def von_mises(self, forces):
        """(n, fibres) von Mises stresses (Pa) of the section forces ``forces`` (n, 6)."""
        stresses, f = forces @ self.per_force, self.y.size
        sigma, tau12, tau13 = stresses[:, :f], stresses[:, f:2 * f], stresses[:, 2 * f:]
        return np.sqrt(sigma * sigma + 3.0 * (tau12 * tau12 + tau13 * tau13))

    def fibre(self, k):
        """``(y, z)`` of fibre ``k`` (m, section frame)."""
        return float(self.y[k]), float(self.z[k])


def torsion_stresses(depth, width, y, z, terms=101):
    """Saint-Venant's shear stresses ``(tau_12, tau_13)`` (Pa per N m of torque) at the fibres ``(y, z)`` of a
    rectangle, from Prandtl's stress function ``phi = G theta [a^2 - t^2 - (32 a^2 / pi^3) sum_n odd (-1)^((n-1)/2)
    cosh(k_n l) cos(k_n t) / (n^3 cosh(k_n c))]``, ``k_n = n pi / 2 a``, ``t`` across the short side (half
    ``a``), ``l`` along the long one (half ``c``), and ``G theta = T / J``, ``T = 2 int phi dA`` (Timoshenko &
    Goodier, sec. 109): ``tau_12 = dphi/dz``, ``tau_13 = -dphi/dy``."""
    short_is_depth = depth <= width
    a, c = (0.5 * depth, 0.5 * width) if short_is_depth else (0.5 * width, 0.5 * depth)
    t, l = (y, z) if short_is_depth else (z, y)
    n = np.arange(1, 2 * terms, 2)[:, None]
    sign, k = (-1.0) ** ((n - 1) // 2), n * math.pi / (2.0 * a)
    ratio_c = np.exp(k * (np.abs(l) - c)) * (1 + np.exp(-2 * k * np.abs(l))) / (1 + np.exp(-2 * k * c))  # cosh/cosh
    ratio_s = np.sign(l) * np.exp(k * (np.abs(l) - c)) * (1 - np.exp(-2 * k * np.abs(l))) / (1 + np.exp(-2 * k * c))
    coefficient = 32.0 * a * a / math.pi ** 3 * sign / n ** 3
    d_t = -2.0 * t + np.sum(coefficient * k * ratio_c * np.sin(k * t), axis=0)  # dphi/dt over G theta
    d_l = -np.sum(coefficient * k * ratio_s * np.cos(k * t), axis=0)  # dphi/dl over G theta
    n5 = np.arange(1, 2 * terms, 2)
    series = np.sum(np.tanh(n5 * math.pi * c / (2 * a)) / n5 ** 5)
    J = (2 * a) ** 3 * (2 * c) / 3.0 * (1 - 192.0 * a / (math.pi ** 5 * c) * series)
    d_y, d_z = (d_t, d_l) if short_is_depth else (d_l, d_t)
    return d_z / J, -d_y / J


def body_rectangle(scene):
    """The rectangle of a beam3d run's section when it is the isotropic one of ``body.area`` and ``body.inertia``
    (no ``[section]``; :meth:`BeamSection.from_body`'s depth ``sqrt(12 I / A)`` and width ``A / depth``), else None."""
    if any(getattr(scene.section, key) is not None for key in vars(scene.section)):
        return None
    b = scene.body
    depth = math.sqrt(12.0 * b.inertia / b.area)
    return Rectangle(depth, b.area / depth)


class SectionOutputs:
    """What the 3D beam reports of its sections (members of :class:`flexdyn.models.protocol.Model`): the table
    ``sections.csv`` (the six section forces at each element end, root to tip, columns ``<quantity>@<s>``),
    and, for a :class:`Rectangle` section, the fibre stresses (``stress_measure``, ``peak_stress``).  Mixed
    into :class:`flexdyn.models.beam3d.Beam3DModel`, whose ``mesh``, ``section``, ``X``, node frames and
    :meth:`section_strains` it reads; ``rectangle`` (a :class:`Rectangle` or None) is set there."""

    rectangle = None
    _forces_of = None  #: (key, forces) of the last :meth:`section_forces`

    @cached_property
    def span_forces(self):
        """The :class:`SpanForces` of the model's mesh."""
        return SpanForces(self.mesh)

    @property
    def tables(self):
        """``sections.csv``: ``t`` and the section forces at the element ends."""
        ends = self.span_forces.s_ends
        return (("sections.csv", tuple(f"{quantity}@{s:.6g}" for s in ends for quantity in QUANTITIES)),)

    def section_forces(self, q):
        """(nodes, 6): the section forces and moments (N, N m, section frame; :data:`QUANTITIES`) at the nodes,
        read-only.  Computed once for a recorded step, whose ``sections.csv`` row, peak stress and VTK fields all
        read them: the last result is kept for the same ``q`` and the same reference attitudes and strains."""
        key = b"".join(np.ascontiguousarray(x, dtype=float).tobytes()
                       for x in (q, self._ref, self._gamma_ref, self._kappa_ref))
        if self._forces_of is None or self._forces_of[0] != key:
            gamma, kappa = self.section_strains(q)
            gauss = (self._C @ np.concatenate([gamma, kappa], axis=-1)[..., None])[..., 0]
            forces = self.span_forces.at_nodes(gauss)
            forces.flags.writeable = False
            self._forces_of = (key, forces)
        return self._forces_of[1]

    def table_row(self, name, t, q, v):
        """A row of ``sections.csv``."""
        if name != "sections.csv":
            raise KeyError(f"{type(self).__name__} writes no table {name!r}")
        return self.section_forces(q)[self.span_forces.ends].ravel().tolist()

    @property
    def stress_measure(self):
        """What :meth:`peak_stress` is; None without a known section shape."""
        return None if self.rectangle is None else "von Mises of the " + self.rectangle.describe()

    def peak_stress(self, q):
        """``(von Mises (Pa), undeformed body-frame position (m))`` of the largest fibre stress at the nodes, or
        None for a section of no known shape."""
        if self.rectangle is None:
            return None
        vm = self.rectangle.von_mises(self.section_forces(q))
        node, fibre = np.unravel_index(int(np.argmax(vm)), vm.shape)
        y, z = self.rectangle.fibre(fibre)
        return float(vm[node, fibre]), self.X[node] + self._node_frames[node] @ np.array([0.0, y, z])

    def section_fields(self, q):
        """VTK point data on the nodes: each section force (:data:`QUANTITIES`) and, for a rectangle,
        ``von_mises``, the largest over the section."""
        forces = self.section_forces(q)
        fields = {quantity: forces[:, k] for k, quantity in enumerate(QUANTITIES)}
        if self.rectangle is not None:
            fields["von_mises"] = self.rectangle.von_mises(forces).max(axis=1)
        return fields
