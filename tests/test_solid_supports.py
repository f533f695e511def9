"""The solid's ``sliding`` and ``pinned`` supports in any orientation (flexdyn.models.solid.model).

A strip of length L = 1 m, 0.02 m across the plane of rotation (y) and 0.1 m along the spin axis
(z), nu = 0 (so that the plate is a beam: no anticlastic stiffening), 10 hex2 elements along it:

* ``pinned`` at the root, free at the tip: the hinge is the line through the root face's centroid
  along the spin axis, and the first nonzero frequency is the pinned-free beam's,
  ``lambda^2 sqrt(EI / (rho A L^4))`` with ``lambda = 3.9266`` (Euler-Bernoulli), for the strip along
  x and for the strip turned by an oblique rotation, mesh and ``motion.axis`` alike;
* ``sliding`` at the root under a tip force across it: the tip deflection ``P L^3 / (3 EI)``, for the
  strip along x and along y (a turn of the axes), where the normal and the principal axes of the face
  are body axes;
* refusals (exit 2, SceneError naming ``supports``): a sliding face whose normal is not along a body
  axis (the strip at 30 degrees: its components are not coordinates to eliminate), a spin axis not
  in a pinned face's plane, a face that is not planar, a pinned support on a motion without a spin axis.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as sla
from skfem import MeshHex

from flexdyn.errors import SceneError
from flexdyn.kinematics.motion import NoMotion
from flexdyn.kinematics.moving_axis import CallableMotion
from flexdyn.kinematics.rotations import rotation
from flexdyn.models.solid import SolidModel

L, DEPTH, WIDTH = 1.0, 0.02, 0.1  #: m: length (x), across the plane of rotation (y), along the spin axis (z)
RHO, E = 2700.0, 7.0e10
EI = E * WIDTH * DEPTH**3 / 12  #: bending across the plane of rotation (displacement along y)
PINNED_FREE = 3.9266023120**2 * np.sqrt(EI / (RHO * DEPTH * WIDTH * L**4))  #: rad/s, Euler-Bernoulli
TURN = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  #: x -> y, y -> -x: along y
OBLIQUE = rotation(np.array([0.3, -0.5, 1.0]))


def strip(R=np.eye(3), elements=10):
    """The strip's mesh turned by ``R`` (body components = ``R`` times those of the strip along x), with
    boundaries ``root`` and ``tip`` at its ends."""
    mesh = MeshHex.init_tensor(np.linspace(0.0, L, elements + 1), np.array([-DEPTH / 2, DEPTH / 2]),
                               np.array([-WIDTH / 2, WIDTH / 2]))
    mesh = MeshHex(R @ mesh.p, mesh.t)
    along = R[:, 0]
    return mesh.with_boundaries({"root": lambda x: np.abs(np.einsum("i...,i->...", x, along)) < 1e-9,
                                 "tip": lambda x: np.abs(np.einsum("i...,i->...", x, along) - L) < 1e-9})


def model(R=np.eye(3), support="pinned", motion=None, poisson=0.0, **kwargs):
    return SolidModel(strip(R), "hex2", RHO, E, poisson, motion or NoMotion(R[:, 2]), {"root": support},
                      strain="linear", **kwargs)


def frequencies(m, count=3):
    z = np.zeros(m.ndof)
    K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1]
    M = m.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1]
    start = np.random.default_rng(0).standard_normal(m.ndof)
    w2 = sla.eigsh(K.tocsc(), k=count, M=M.tocsc(), sigma=-1.0, which="LM", tol=1e-12, v0=start)[0]
    return np.sqrt(np.abs(np.sort(w2)))


@pytest.mark.parametrize("R", [np.eye(3), OBLIQUE], ids=["along x", "oblique"])
def test_pinned_free_frequency_in_any_orientation(R):
    """The hinge leaves the rigid turn about the spin axis (zero frequency, here 1.6e-5 of the next: the
    eigensolver's floor about its shift); the next is the pinned-free beam's 3.9266^2 sqrt(EI / rho A
    L^4) = 453.25 rad/s: measured 454.43, 0.26 % above (10 hex2 elements against Euler-Bernoulli),
    the same to 1e-9 in both orientations (measured 2e-12; as before, the oblique strip's support left
    it three zero frequencies)."""
    w = frequencies(model(R))
    assert w[0] < 1e-4 * w[1]
    assert abs(w[1] / PINNED_FREE - 1) < 3e-3
    assert w[1] == pytest.approx(frequencies(model())[1], rel=1e-9)


def tip_deflection(R, poisson=0.0):
    """The mean tip displacement along the force, a tip force P = 1 N across the plane of rotation."""
    m = model(R, "sliding", poisson=poisson, tractions={"tip": R @ np.array([0.0, 1.0 / (DEPTH * WIDTH), 0.0])})
    z = np.zeros(m.ndof)
    r, K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
    U = m.field(sla.spsolve(K.tocsc(), -r))
    tip = m.basis.get_dofs(m.mesh.boundaries["tip"]).flatten()
    return float(U[tip].mean(axis=0) @ R[:, 1])


def test_sliding_clamp_tip_deflection_along_x_and_along_y():
    """P L^3 / (3 EI) = 7.1429e-5 m: measured 0.16 % below with the strip along x (10 hex2 elements
    against Euler-Bernoulli), and the same to 1e-9 along y (measured 2.1e-10).  At nu = 0.3, where the
    face contracts, the two orientations agree to 2e-8 (measured 4.6e-9; with the support fixing x
    whatever the face, as before, they differed by 6.4e-3)."""
    exact = L**3 / (3 * EI)
    along_x, along_y = tip_deflection(np.eye(3)), tip_deflection(TURN)
    assert abs(along_x / exact - 1) < 2e-3
    assert along_y == pytest.approx(along_x, rel=1e-9)
    assert tip_deflection(TURN, 0.3) == pytest.approx(tip_deflection(np.eye(3), 0.3), rel=2e-8)


@pytest.mark.parametrize("build, match", [
    (lambda: model(rotation(np.array([0.0, 0.0, np.pi / 6])), "sliding"), "not along a body axis"),
    (lambda: model(motion=NoMotion((1.0, 0.0, 0.0))), "not in the face's plane"),
    (lambda: model(motion=CallableMotion(lambda t: np.zeros(3), lambda t: np.zeros(3), lambda t: np.eye(3))),
     "has none"),
    (lambda: SolidModel(strip().with_boundaries({"ends": lambda x: (np.abs(x[0]) < 1e-9) | (np.abs(x[0] - L) < 1e-9)}),
                        "hex2", RHO, E, 0.0, NoMotion(), {"ends": "sliding"}), "planar face"),
])
def test_ambiguous_or_unsupported_supports_are_scene_errors(build, match):
    with pytest.raises(SceneError, match=match) as error:
        build()
    assert error.value.key == "supports"
