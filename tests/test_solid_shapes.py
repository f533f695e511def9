"""The solid's generated mesh of a section by its shape (``section.shape``: a tube, an I, a rectangle).

Against numbers from outside the code: the mass against rho A L (the mesh geometry's area in closed form), the
first bending frequencies in both planes against Timoshenko's cantilever frequency equation with the shape's A, I
and shear area (sectionproperties), the tube's torsion against the circular shaft's pi / (2 L) sqrt(G / rho), the
I's against Vlasov's torsion with restrained warping (sectionproperties' J and warping constant), and the static
tip deflection under a tip load against Timoshenko's P L^3 / (3 E I) + P L / (k G A), at two refinements.

The steel cantilevers: L = 2 m, E = 200 GPa, nu = 0.3, rho = 7800 kg/m^3; a tube of 100 mm outer diameter and
a 10 mm wall; an I 100 mm wide and 200 mm high, flanges 10 mm and the web 6 mm thick (the web out of the plane
of rotation, along z).
"""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.sparse.linalg import eigsh, spsolve

import flexdyn
from flexdyn.errors import SceneError
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

E, NU, RHO, L = 2e11, 0.3, 7800.0, 2.0
G = E / (2 * (1 + NU))
R, WALL = 0.05, 0.01
TUBE = {"shape": "tube", "outer_diameter": 2 * R, "wall": WALL}
B, H, TF, TW = 0.1, 0.2, 0.01, 0.006
I_BEAM = {"shape": "I", "width": B, "height": H, "flange": TF, "web": TW}
TUBE_AREA, TUBE_I = math.pi * (R**2 - (R - WALL) ** 2), math.pi * (R**4 - (R - WALL) ** 4) / 4
I_AREA = 2 * B * TF + (H - 2 * TF) * TW
I_FLAP = (B * H**3 - (B - TW) * (H - 2 * TF) ** 3) / 12  # about y: bending out of the plane of rotation (w)
I_LAG = (2 * TF * B**3 + (H - 2 * TF) * TW**3) / 12  # about z: in the plane of rotation (v)


def load(tmp_path, section, *overrides):
    text = "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in section.items())
    path = tmp_path / "shape.toml"
    path.write_text(f"[material]\ndensity = {RHO}\nyoung = {E}\npoisson = {NU}\n[body]\nlength = {L}\n"
                    f"[section]\n{text}[motion]\nkind = \"none\"\n[time]\nend = 0.1\nstep = 0.01\n")
    return flexdyn.load_scene(path, overrides=list(overrides))


def solid(scene):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # hex1's locking warning
        return build_model(scene, "solid", build_motion(scene))


def matrices(model):
    z = np.zeros(model.ndof)
    return (model.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1].tocsc(),
            model.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1].tocsc())


def shear_area(shape, **dimensions):
    """sectionproperties' shear areas (lag, flap) of the shape (m^2)."""
    from flexdyn.models.beam3d.shapes import shape_properties

    p = shape_properties(shape, dimensions)
    return p["shear_lag"], p["shear_flap"]


def timoshenko_cantilever(A, I, shear, count=1):
    """The first ``count`` bending frequencies (rad/s) of a Timoshenko cantilever (E, G, RHO, L; area A, second
    moment I, shear area ``shear`` = k A): the roots of the 4x4 determinant of the clamped root (w = psi = 0)
    and the free tip (psi' = 0, w' = psi), on the solutions cosh/sinh(alpha x), cos/sin(beta x) of
    ``kGA EI s^4 + w^2 (kGA rho I + rho A EI) s^2 + rho A w^2 (rho I w^2 - kGA) = 0`` below the cut-off
    (Han, Benaroya & Wei 1999, J. Sound Vib. 225)."""
    kga = G * shear

    def det(w):
        c2, c1, c0 = kga * E * I, w**2 * (kga * RHO * I + RHO * A * E * I), RHO * A * w**2 * (RHO * I * w**2 - kga)
        root = math.sqrt(c1**2 - 4 * c2 * c0)
        alpha, beta = math.sqrt((root - c1) / (2 * c2)), math.sqrt((root + c1) / (2 * c2))
        p = (kga * alpha**2 + RHO * A * w**2) / (kga * alpha)  # psi / w of each solution
        q = (RHO * A * w**2 - kga * beta**2) / (kga * beta)
        ch, sh, c, s = math.cosh(alpha * L), math.sinh(alpha * L), math.cos(beta * L), math.sin(beta * L)
        m = np.array([[1, 0, 1, 0], [0, p, 0, -q], [p * alpha * ch, p * alpha * sh, q * beta * c, q * beta * s],
                      [(alpha - p) * sh, (alpha - p) * ch, -(beta + q) * s, (beta + q) * c]])
        return np.linalg.det(m / np.abs(m).max(axis=1, keepdims=True))

    euler = 1.8751040687**2 * math.sqrt(E * I / (RHO * A * L**4))
    w = np.linspace(0.5 * euler, 8 * euler, 2000)
    d = np.array([det(x) for x in w])
    return [brentq(det, w[i], w[i + 1], xtol=1e-12) for i in np.flatnonzero(d[:-1] * d[1:] < 0)][:count]


def vlasov_torsion(J, gamma, polar):
    """The first torsional frequency (rad/s) of a cantilever with restrained warping at the root (Vlasov: GJ theta''
    - E Gamma theta'''' = rho I_p theta'', warping inertia left out): theta = theta' = 0 at the root, the bimoment
    theta'' = 0 and the torque GJ theta' - E Gamma theta''' = 0 at the tip."""
    def det(w):
        root = math.sqrt((G * J) ** 2 + 4 * E * gamma * RHO * polar * w**2)
        a, b = math.sqrt((G * J + root) / (2 * E * gamma)), math.sqrt((root - G * J) / (2 * E * gamma))
        ch, sh, c, s = math.cosh(a * L), math.sinh(a * L), math.cos(b * L), math.sin(b * L)
        ta, tb = G * J * a - E * gamma * a**3, G * J * b + E * gamma * b**3
        m = np.array([[1, 0, 1, 0], [0, a, 0, b], [a * a * ch, a * a * sh, -b * b * c, -b * b * s],
                      [ta * sh, ta * ch, -tb * s, tb * c]])
        return np.linalg.det(m / np.abs(m).max(axis=1, keepdims=True))

    saint_venant = math.pi / (2 * L) * math.sqrt(G * J / (RHO * polar))
    w = np.linspace(saint_venant, 4 * saint_venant, 1000)
    d = np.array([det(x) for x in w])
    i = np.flatnonzero(d[:-1] * d[1:] < 0)[0]
    return brentq(det, w[i], w[i + 1], xtol=1e-12)


def lowest(model, count, which):
    """Of the ``count`` lowest frequencies (rad/s), those whose mode's kinetic-energy shares along (x, y, z) and
    twist satisfy ``which(share, twist)``: the twist ``|int rho (y u_z - z u_y)| / sqrt(int rho r^2 int rho (u_y^2 +
    u_z^2))`` (at most 1, by Cauchy-Schwarz; 0 for bending of a doubly symmetric section, whose y u_z - z u_y is odd
    over it; about 0.9 for a first torsion mode)."""
    K, M = matrices(model)
    lam, X = eigsh(K, k=count, M=M, sigma=0.0, v0=np.ones(model.ndof))
    order = np.argsort(lam)
    out = []
    for i in order:
        u = model._full(X[:, i])
        energy = np.array([u[:, c] @ (model.scalar_mass @ u[:, c]) for c in range(3)])
        y, z = model.X[:, 1], model.X[:, 2]
        ones = np.ones(len(y))
        turn = ones @ (model.scalar_mass @ (y * u[:, 2] - z * u[:, 1]))
        twist = abs(turn) / math.sqrt((ones @ (model.scalar_mass @ (y**2 + z**2))) * (energy[1] + energy[2]))
        out.append((math.sqrt(lam[i]), energy / energy.sum(), twist))
    return [w for w, share, twist in out if which(share, twist)]


@pytest.mark.parametrize("element", ["hex2", "hexs2", "hex1", "tetp2"])
def test_mass_is_rho_a_l_of_the_mesh_geometry(tmp_path, element):
    """The mass of the generated solid is rho A L with A the section's area in closed form, to 1e-12: the I's
    2 b t_f + (h - 2 t_f) t_w and a rectangle's w h on every element; the tube's on the 27-node geometry (hex2,
    hexs2) the area inside 16 parabolic arcs through three points of each circle (Archimedes' quadrature: each arc
    adds 2/3 chord x sagitta to its triangle), 4.93e-5 below pi (R^2 - r^2); on the linear ones (hex1,
    tetrahedra) the 16-gon's n/2 sin(2 pi/n) (R^2 - r^2), 2.55 % below."""
    def arcs(radius, n=16):
        step = 2 * np.pi / n
        return n * radius**2 * (np.sin(step) / 2 + 4 / 3 * np.sin(step / 2) * (1 - np.cos(step / 2)))

    def polygon(radius, n=16):
        return n / 2 * np.sin(2 * np.pi / n) * radius**2

    ring = arcs if element in ("hex2", "hexs2") else polygon
    cases = [(TUBE, lambda m: ring(R, 16 * m) - ring(R - WALL, 16 * m)), (I_BEAM, lambda m: I_AREA),
             ({"shape": "rectangle", "width": 0.05, "height": 0.02}, lambda m: 0.05 * 0.02)]
    for section, area in cases:
        for m in (1, 2):  # the tube: 16 m sectors
            model = solid(load(tmp_path, section, f"solid.element='{element}'", "solid.elements=3",
                               f"solid.section_elements={m}"))
            mass = model.mass_properties()[0]
            assert mass / (RHO * area(m) * L) - 1 == pytest.approx(0.0, abs=1e-12), (section["shape"], m)
    tube = solid(load(tmp_path, TUBE, f"solid.element='{element}'", "solid.elements=3")).mass_properties()[0]
    gap = tube / (RHO * TUBE_AREA * L) - 1
    assert gap == pytest.approx(-4.932e-5 if ring is arcs else -2.5505e-2, rel=1e-3)


@pytest.mark.slow  # 12 s
def test_tube_bending_and_torsion_frequencies(tmp_path):
    """The tube's first bending pair (y and z alike) against Timoshenko's cantilever (the circle's A and I,
    sectionproperties' shear area 0.5102 A): +5.9e-4 at 8 hex2 elements, -4.4e-5 at 16 (a sliding clamp, the beam's
    root; the fully clamped face holds the Poisson contraction: +0.49 % at 16); Euler-Bernoulli's 142.50 rad/s is
    0.36 % above Timoshenko's 141.99.  The torsion (fully clamped) against pi / (2 L) sqrt(G / rho) (J = I_p: no
    warping): -6e-6 at 8 and -8e-6 at 16 elements."""
    lag, _ = shear_area("tube", outer_diameter=2 * R, wall=WALL)
    k = lag / shear_area_reference("tube")
    timoshenko = timoshenko_cantilever(TUBE_AREA, TUBE_I, k * TUBE_AREA)[0]
    euler = 1.8751040687**2 * math.sqrt(E * TUBE_I / (RHO * TUBE_AREA * L**4))
    assert euler / timoshenko - 1 == pytest.approx(3.6e-3, abs=1e-4)
    gaps = {}
    for n in (8, 16):
        pair = lowest(solid(load(tmp_path, TUBE, f"solid.elements={n}", "solid.clamp='sliding'")), 2,
                      lambda share, twist: share[0] < 0.1)
        assert len(pair) == 2 and pair[1] / pair[0] - 1 == pytest.approx(0.0, abs=1e-9)  # y and z alike
        gaps[n] = pair[0] / timoshenko - 1
    assert gaps[8] == pytest.approx(5.9e-4, abs=1e-4) and abs(gaps[16]) < 1e-4  # measured 5.92e-4, -4.4e-5
    torsion = math.pi / (2 * L) * math.sqrt(G / RHO)
    found = lowest(solid(load(tmp_path, TUBE, "solid.elements=8")), 8, lambda share, twist: twist > 0.5)
    assert abs(found[0] / torsion - 1) < 2e-5  # measured -6e-6 (-8e-6 at 16 elements)


def shear_area_reference(shape):
    """The area sectionproperties meshes for the shape (the tube's 128-gon), to turn its shear area into k."""
    from flexdyn.models.beam3d.shapes import shape_properties

    return shape_properties("tube", {"outer_diameter": 2 * R, "wall": WALL})["area"]


@pytest.mark.slow  # 12 s
def test_i_beam_bending_and_torsion_frequencies(tmp_path):
    """The I's first lag (v, about z) and flap (w, about y) frequencies against Timoshenko's cantilever with
    sectionproperties' shear areas (a sliding clamp): lag +7.8e-4 at 8 hex2 elements, -2.0e-4 at 16; flap -3.2e-4
    and -7.8e-4 (the 3D web and flanges against one shear coefficient: shear is 2.4 % of the flap frequency,
    Euler-Bernoulli's 367.3 rad/s against Timoshenko's 356.1).  The first torsion (fully clamped, the flanges'
    warping held at the root) against Vlasov's with sectionproperties' J = 7.73e-8 m^4 and warping constant
    1.503e-8 m^6 (thin-walled b^3 t_f h_0^2 / 24: 1.504e-8): 216.4 rad/s, against Saint-Venant's 144.1 without
    the warping.  The solid: +1.84 % at 8 elements with one element through each flange (section_elements = 1;
    +1.41 % at 16), -0.25 % with two (section_elements = 2; -0.64 % at 16): it settles below Vlasov's, which
    leaves out the warping inertia and the flanges' shear."""
    from sectionproperties.analysis import Section
    from sectionproperties.pre.library import i_section

    lag_area, flap_area = shear_area("I", width=B, height=H, flange=TF, web=TW)
    lag = timoshenko_cantilever(I_AREA, I_LAG, lag_area)[0]
    flap = timoshenko_cantilever(I_AREA, I_FLAP, flap_area)[0]
    gaps = {}
    for n in (8, 16):
        model = solid(load(tmp_path, I_BEAM, f"solid.elements={n}", "solid.clamp='sliding'"))
        v = lowest(model, 4, lambda share, twist: share[1] > 0.9 and twist < 0.1)[0]
        w = lowest(model, 4, lambda share, twist: share[2] > 0.9)[0]
        gaps[n] = (v / lag - 1, w / flap - 1)
    assert np.allclose(gaps[8], (7.8e-4, -3.2e-4), atol=1e-4) and np.allclose(gaps[16], (-2.0e-4, -7.8e-4), atol=1e-4)
    geometry = i_section(d=H, b=B, t_f=TF, t_w=TW, r=0.0, n_r=1)
    geometry.create_mesh(mesh_sizes=[I_AREA / 2000])
    section = Section(geometry)
    section.calculate_geometric_properties()
    section.calculate_warping_properties()
    vlasov = vlasov_torsion(section.get_j(), section.get_gamma(), I_LAG + I_FLAP)
    assert vlasov == pytest.approx(216.41, abs=0.01)
    for m, measured in ((1, 1.837e-2), (2, -2.49e-3)):
        model = solid(load(tmp_path, I_BEAM, "solid.elements=8", f"solid.section_elements={m}"))
        twist = lowest(model, 3, lambda share, twist: twist > 0.5)[0]
        assert twist / vlasov - 1 == pytest.approx(measured, abs=5e-4)


def tip_deflection(tmp_path, section, n, force, clamp):
    model = solid(load(tmp_path, section, f"solid.elements={n}", f"solid.clamp='{clamp}'", "terms.strain='linear'",
                       f"loads.tip_force={force}"))
    z = np.zeros(model.ndof)
    r, K = model.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
    return model.probe(spsolve(K.tocsc(), -r))[0]  # the probe "tip": the section mean at the tip


@pytest.mark.slow  # 25 s
def test_static_tip_deflection_against_timoshenko(tmp_path):
    """A 1 kN tip load along y and along z, linear strain, against P L^3 / (3 E I) + P L / (G A_s) (sectionproperties'
    shear areas A_s).  The tube, sliding clamp: -7.35e-4 at 8 hex2 elements, +2.8e-5 at 16, both directions alike;
    fully clamped, the root face's held Poisson contraction stiffens it: -1.395 % and -0.725 %, halving with the
    elements (order 0.94).  The I, sliding clamp: along y (lag) -4.0e-4 and +9.1e-4, along z (flap) +1.16e-3 and
    +1.90e-3: it settles 0.1 to 0.2 % off Timoshenko's, whose shear coefficient carries the flap's 3.8 % of shear
    deflection."""
    P = 1000.0
    lag, flap = shear_area("tube", outer_diameter=2 * R, wall=WALL)
    k = lag / shear_area_reference("tube")
    tube = P * L**3 / (3 * E * TUBE_I) + P * L / (G * k * TUBE_AREA)
    force = f"[0.0, {P}, {P}]"  # linear, and no coupling of y and z on these doubly symmetric sections
    for clamp, expected, tol in (("sliding", (-7.35e-4, 2.8e-5), 2e-5), ("full", (-1.395e-2, -7.25e-3), 5e-5)):
        for n, gap in zip((8, 16), expected):
            tip = tip_deflection(tmp_path, TUBE, n, force, clamp)
            assert tip[1:] / tube - 1 == pytest.approx((gap, gap), abs=tol), (clamp, n)
    lag, flap = shear_area("I", width=B, height=H, flange=TF, web=TW)
    along = np.array([P * L**3 / (3 * E * I_LAG) + P * L / (G * lag), P * L**3 / (3 * E * I_FLAP) + P * L / (G * flap)])
    for n, gap in ((8, (-4.0e-4, 1.16e-3)), (16, (9.1e-4, 1.90e-3))):
        tip = tip_deflection(tmp_path, I_BEAM, n, force, "sliding")
        assert tip[1:] / along - 1 == pytest.approx(gap, abs=5e-5), n


def test_probes_on_a_hollow_section(tmp_path, capsys):
    """A probe at a span station is the section mean (on a tube the mid-wall circle's, since its centre is no
    material point): under a rigid translation of the body it reads that translation, and under a small rigid turn
    about the tube's axis zero (the centre's displacement), to round-off; a probe at a point in the hole is exit 2
    naming it, one on the wall is read."""
    from flexdyn.cli import main
    from flexdyn.models.solid.mesh import section_points

    model = solid(load(tmp_path, TUBE, "solid.elements=2"))
    points, weights = section_points(1.3, "tube", TUBE)
    mean = weights @ model.basis.probes(points.T).toarray() / weights.sum()  # over the nodes
    x = model.X
    turn = np.column_stack([np.zeros(len(x)), -x[:, 2], x[:, 1]])  # (0, -z, y): about the x axis
    for field, expected in ((np.tile([1e-3, 2e-3, -3e-3], (model.nodes, 1)), [1e-3, 2e-3, -3e-3]),
                            (1e-3 * turn, [0.0, 0.0, 0.0])):
        assert mean @ field == pytest.approx(expected, abs=1e-17)
    wall = solid(load(tmp_path, TUBE, "solid.elements=2", "probes.wall.point=[2.0, 0.0, 0.045]"))
    assert "wall" in wall.probe_names
    # a 0.5 mm wall on the 16-gon of hex1: the mid-wall circle leaves the polygon between its corners (at 0.981 R)
    thin = solid(load(tmp_path, {**TUBE, "wall": 0.0005}, "solid.elements=2", "solid.element='hex1'"))
    translation = np.tile([1e-3, 2e-3, -3e-3], (thin.nodes, 1))  # the tip probe's element leaves the clamped root
    assert thin.probe(thin.supports.restrict(translation))[0] == pytest.approx([1e-3, 2e-3, -3e-3], abs=1e-17)
    load(tmp_path, TUBE)
    path = tmp_path / "shape.toml"
    path.write_text(path.read_text() + "[probes.centre]\npoint = [2.0, 0.0, 0.0]\n")
    assert main(["run", str(path), "--model", "solid", "--set", "solid.elements=2", "--out", str(tmp_path / "o")]) == 2
    assert "probes.centre" in capsys.readouterr().err


@pytest.mark.parametrize("overrides,key", [
    (["section.wall=0.05"], "section.wall"),  # half the diameter: no hole
    (["solid.section='rectangle'"], "solid.section"),  # a second section (the message names both)
    (["section.flange=0.01"], "section.flange"),  # not a tube's
])
def test_shape_input_errors_on_the_solid(tmp_path, capsys, overrides, key):
    from flexdyn.cli import main

    load(tmp_path, TUBE)
    args = [a for o in ["solid.elements=2", *overrides] for a in ("--set", o)]
    assert main(["run", str(tmp_path / "shape.toml"), "--model", "solid", "--out", str(tmp_path / "o"), *args]) == 2
    assert key in capsys.readouterr().err


def test_an_i_whose_web_fills_the_flanges_is_exit_2(tmp_path, capsys):
    from flexdyn.cli import main

    load(tmp_path, I_BEAM)
    for model in ("solid", "beam3d"):
        assert main(["run", str(tmp_path / "shape.toml"), "--model", model, "--set", "section.web=0.1",
                     "--out", str(tmp_path / "o")]) == 2
        assert "section.web" in capsys.readouterr().err


def test_the_default_square_warns_on_beam3d_from_the_solid():
    """beam3d's section.from = "solid" takes the solid's default square of Example 1's EI (for its 0.0775 x
    0.0052 m strip): under a tip force out of the plane of rotation it warns, as the solid's generated mesh does;
    a section by its shape, whose EI out of the plane is its own, does not."""
    pytest.importorskip("sectionproperties")
    from pathlib import Path

    from flexdyn.models.beam3d.section import BeamSection
    from flexdyn.models.solid.mesh import beam_mesh

    ex1 = Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml"
    out_of_plane = "loads.tip_force=[0.0, 0.0, 1.0]"
    with pytest.warns(UserWarning, match="solid.section = 'square'"):
        BeamSection.from_scene(flexdyn.load_scene(ex1, overrides=[out_of_plane, 'section.from="solid"']), 10.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        BeamSection.from_scene(flexdyn.load_scene(ex1, overrides=['section.from="solid"']), 10.0)
        beam_mesh(flexdyn.load_scene(ex1, overrides=[out_of_plane, 'section.shape="rectangle"', "section.width=0.0775",
                                                     "section.height=0.0052", "solid.elements=2"]))
    # the shape warns only that Example 1's body.area and body.inertia are not read beside it
    assert [str(w.message).split(": ", 1)[1] for w in caught] == [
        "body.area and body.inertia not read: section.shape gives the section"]


@pytest.mark.parametrize("model", ["solid", "beam3d"])
def test_a_shape_given_with_body_area_says_the_area_is_not_read(tmp_path, model):
    """``body.area`` and ``body.inertia`` beside a ``section.shape`` are not read by either path: a warning
    names them (an input is never dropped silently)."""
    scene = load(tmp_path, TUBE, "body.area=1e-3", "body.inertia=1e-6")
    with pytest.warns(UserWarning, match=r"body.area and body.inertia not read: section.shape gives the section"):
        build_model(scene, model, build_motion(scene))
