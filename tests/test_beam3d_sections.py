"""The 3D beam's sections along the span and their classification of modes, against numbers from outside the code.

* a span table: a cantilever whose EI falls linearly to half at the tip, its tip deflection under a tip
  load against the integral ``int_0^L P (L - x)^2 / EI(x) dx`` (exact beam theory);
* offsets: the tension centre off the line bends the beam under an axial tip force (``w = P t3 L^2 / 2 EI``),
  the shear centre off it twists the beam under a transverse tip force (``phi = -a2 P L / GJ``);
* mode classification: a uniform cantilever with distinct flap, lag, torsion and axial stiffnesses, each mode
  labelled by its kinetic energy and its frequency the closed form of its family (Euler-Bernoulli bending
  ``beta_n^2 sqrt(EI / m L^4)``, torsion and extension ``(2n - 1) pi / 2L sqrt(GJ / J)``, ``sqrt(EA / m)``);
* the blade-file readers against openfast-io's (an independent reader of the same files);
* bad input: exit 2 naming the key (a table not increasing in span, a stiffness that is not positive
  definite, a missing blade file, a section key with section.file).
"""

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

import flexdyn
from flexdyn.cli import main
from flexdyn.kinematics.motion import NoMotion
from flexdyn.models.beam3d import Beam3DModel, BeamSection, ReferenceLine, kernels
from flexdyn.models.beam3d.blade_files import read_blade_file
from flexdyn.models.beam3d.section import offset_stiffness
from flexdyn.solvers.equilibrium import stepped_equilibrium

ROOT = Path(__file__).resolve().parents[1]
EX1 = str(ROOT / "examples" / "weng1992_ex1.toml")
BLADES = ROOT / "blades"
UNIFORM = ["section.ea=4e4", "section.ga_lag=1e9", "section.ga_flap=1e9", "section.gj=30.0", "section.ei_lag=4e4",
           "section.ei_flap=1e4", "section.mass=1.0", "section.inertia_lag=1e-6", "section.inertia_flap=1e-6",
           "section.inertia_polar=1e-2"]


def tip_static(section, length=1.0, **loads):
    model = Beam3DModel(ReferenceLine.straight(length), section, NoMotion(), 4, 6, probes={"tip": length}, **loads)
    q = stepped_equilibrium(model, 1)
    return model.probe(q)[0], model.probe_rotations(q)[0]


def test_tapered_cantilever_tip_deflection():
    """EI(x) = EI0 (1 - x / 2L) from a two-row table: the tip flap under P is the integral of P (L - x)^2 / EI
    to 2e-9 relative (measured 6.4e-10 with 4 elements of degree 6; the shear, GA = 1e12, adds 1e-12)."""
    L, EI0, P = 2.0, 1e3, 1e-3
    scene = flexdyn.load_scene(EX1, overrides=[o for o in UNIFORM if "ei_flap" not in o and "ga_flap" not in o]
                               + [f"section.ei_flap=[[0.0, {EI0}], [{L}, {EI0 / 2}]]", "section.ga_flap=1e12",
                                  f"body.length={L}", f"probes.tip.s={L}"])
    section = BeamSection.from_scene(scene, L)
    assert section.stations.tolist() == [0.0, L]
    tip, _ = tip_static(section, L, tip_force=(0.0, 0.0, P))
    expected = quad(lambda x: P * (L - x) ** 2 / (EI0 * (1 - x / (2 * L))), 0.0, L, epsabs=0, epsrel=1e-13)[0]
    assert tip[2] / expected - 1 == pytest.approx(0.0, abs=2e-9)


def test_tension_centre_offset_bends_under_an_axial_force():
    """EA acting 0.1 m above the line (e3): an axial tip force P on the line bends the beam toward +z by
    P t3 L^2 / (2 EI_flap) (N = P, M_2 = 0 at the line), to 1e-5 relative (measured -4.1e-6, the P-delta
    effect of the bent line)."""
    EA, EI, t3, P, L = 1e6, 1e3, 0.1, 1e-2, 1.0
    section = BeamSection([0.0], offset_stiffness([EA, 1e9, 1e9, 1e3, EI, EI], tension_centre=(0.0, t3)), [1.0],
                          [(2e-3, 1e-3, 1e-3)])
    tip, _ = tip_static(section, L, tip_force=(P, 0.0, 0.0))
    assert tip[2] / (P * t3 * L ** 2 / (2 * EI)) - 1 == pytest.approx(0.0, abs=1e-5)


def test_shear_centre_offset_twists_under_a_transverse_force():
    """The shear centre 0.05 m along e2: a flap force P on the line twists the tip by -a2 P L / GJ (the torque
    about the shear centre -a2 P), to 1e-9 relative (measured 2e-13)."""
    GJ, a2, P, L = 1e3, 0.05, 1e-2, 1.0
    section = BeamSection([0.0], offset_stiffness([1e9, 1e9, 1e9, GJ, 1e4, 1e4], shear_centre=(a2, 0.0)), [1.0],
                          [(2e-3, 1e-3, 1e-3)])
    _, rotation = tip_static(section, L, tip_force=(0.0, 0.0, P))
    assert rotation[0] / (-a2 * P * L / GJ) - 1 == pytest.approx(0.0, abs=1e-9)


def test_modes_are_classified_by_their_dominant_component(tmp_path):
    """L = 10 m, m = 1 kg/m, EI_flap = 1e4, EI_lag = 4e4, GJ = 30, J = 0.01, EA = 4e4: the first eight modes
    are flap 1, lag 1, torsion 1, flap 2, torsion 2, axial 1, torsion 3, lag 2, each the closed form of its
    kind to 1e-5 relative (measured 6.6e-6 on lag 2, the shear and rotary inertia Euler-Bernoulli leaves out),
    and
    mode_kinds.csv says so."""
    scene = flexdyn.load_scene(EX1, overrides=UNIFORM + ["beam3d.degree=6"])
    r = flexdyn.modes(scene, model="beam3d", omegas=[0.0], count=8, out=tmp_path, plot=False)
    L, beta = 10.0, np.array([1.8751040687, 4.6940911330])
    family = {"flap": beta ** 2 * np.sqrt(1e4 / L ** 4), "lag": beta ** 2 * np.sqrt(4e4 / L ** 4),
              "torsion": np.array([1, 3, 5]) * np.pi / (2 * L) * np.sqrt(30.0 / 1e-2),
              "axial": np.array([1, 3]) * np.pi / (2 * L) * np.sqrt(4e4)}
    assert list(r.kinds[0]) == ["flap", "lag", "torsion", "flap", "torsion", "axial", "torsion", "lag"]
    for kind in family:
        found = r.frequencies[0][r.kinds[0] == kind]
        assert np.abs(found / family[kind][:found.size] - 1).max() < 1e-5
    assert (tmp_path / "mode_kinds.csv").read_text().splitlines()[1] == "0," + ",".join(r.kinds[0])


@pytest.mark.parametrize("name,reader", [("NRELOffshrBsline5MW_BeamDyn_Blade.dat", "read_BeamDynBlade"),
                                         ("NRELOffshrBsline5MW_Blade.dat", "read_ElastoDynBlade")])
def test_blade_files_read_as_openfast_io_reads_them(name, reader):
    """Every number of the two NREL 5MW blade files as openfast-io's line-by-line readers parse them."""
    fast = pytest.importorskip("openfast_io.FAST_reader")
    other = fast.InputReader_OpenFAST()
    getattr(other, reader)(str(BLADES / name))
    blade = read_blade_file(BLADES / name)
    if "BeamDyn" in name:
        theirs = other.fst_vt["BeamDynBlade"][0]
        assert np.array_equal(blade.eta, theirs["radial_stations"])
        assert np.array_equal(blade.stiffness, theirs["beam_stiff"]) and np.array_equal(blade.mass, theirs["beam_inertia"])
    else:
        theirs = other.fst_vt["ElastoDynBlade"][0]
        for ours, key in ((blade.fraction, "BlFract"), (blade.twist_deg, "StrcTwst"), (blade.mass, "BMassDen"),
                          (blade.flap_stiffness, "FlpStff"), (blade.edge_stiffness, "EdgStff")):
            assert np.array_equal(ours, theirs[key])
        assert blade.adjust_mass == theirs["AdjBlMs"] == 1.04536


def test_the_two_nrel5mw_files_differ_in_mass_by_adjblms():
    """The BeamDyn file's mass per length is ElastoDyn's BMassDen, station by station, without ElastoDyn's
    AdjBlMs = 1.04536: by the trapezoid over the stations (61.5 m) 16,845 kg against 17,609 kg (ElastoDyn, on
    its own 17 nodes, reports the design's 17,740 kg; Jonkman et al. 2009, Table 2-1)."""
    beamdyn = read_blade_file(BLADES / "NRELOffshrBsline5MW_BeamDyn_Blade.dat")
    elastodyn = read_blade_file(BLADES / "NRELOffshrBsline5MW_Blade.dat")
    assert np.array_equal(beamdyn.mass[:, 0, 0], elastodyn.mass) and np.array_equal(beamdyn.eta, elastodyn.fraction)
    assert elastodyn.adjust_mass == 1.04536
    raw = np.trapezoid(elastodyn.mass, 61.5 * elastodyn.fraction)
    assert (round(raw), round(elastodyn.adjust_mass * raw)) == (16845, 17609)


def _input_error(capsys, tmp_path, *overrides):
    args = [a for o in overrides for a in ("--set", o)]
    code = main(["run", EX1, "--model", "beam3d", "--out", str(tmp_path), *args])
    return code, capsys.readouterr().err


def test_a_table_not_increasing_in_span_is_exit_2(tmp_path, capsys):
    code, err = _input_error(capsys, tmp_path, *[o for o in UNIFORM if "section.mass" not in o],
                             "section.mass=[[0.0, 1.0], [6.0, 1.0], [5.0, 1.0], [10.0, 1.0]]")
    assert code == 2 and "section.mass" in err and "not increasing" in err


def test_a_table_short_of_the_span_is_exit_2(tmp_path, capsys):
    code, err = _input_error(capsys, tmp_path, *[o for o in UNIFORM if "section.ea" not in o],
                             "section.ea=[[0.0, 1e4], [9.0, 1e4]]")
    assert code == 2 and "section.ea" in err and "cover" in err


def test_a_stiffness_not_positive_definite_names_the_station(tmp_path, capsys):
    text = (BLADES / "NRELOffshrBsline5MW_BeamDyn_Blade.dat").read_text().splitlines()
    station = [i for i, line in enumerate(text) if line.strip() == "0.019510"][0]  # the third station
    row = text[station + 4].split()
    row[3] = "-" + row[3]  # K44 < 0
    text[station + 4] = "   " + "    ".join(row)
    (tmp_path / "bad.dat").write_text("\n".join(text))
    code, err = _input_error(capsys, tmp_path, f'section.file="{tmp_path / "bad.dat"}"', "body.length=61.5")
    assert code == 2 and "section.file" in err and "station 3" in err and "positive definite" in err


@pytest.mark.parametrize("overrides,key", [
    (['section.file="no-such-blade.dat"'], "section.file"),
    ([f'section.file="{BLADES / "NRELOffshrBsline5MW_BeamDyn_Blade.dat"}"', "section.gj=1e9"], "section.gj"),
    ([f'section.file="{BLADES / "NRELOffshrBsline5MW_Blade.dat"}"', "section.mass=100.0"], "section.mass"),
    ([f'section.file="{BLADES / "README.md"}"'], "section.file"),
])
def test_blade_file_input_errors(tmp_path, capsys, overrides, key):
    code, err = _input_error(capsys, tmp_path, *overrides, "body.length=61.5")
    assert code == 2 and key in err


# -- the NREL 5MW blade against pybmodes ---------------------------------------------------------------------


def pybmodes_blade():
    """pybmodes' RotatingBlade of its shipped NREL 5MW ElastoDyn deck, whose blade file is the one
    examples/nrel5mw_blade_elastodyn.toml reads, with the structural twist kept (``elastodyn_compatible=False``)
    and its mesh refined to 193 nodes (its 49-station mesh is 0.1-0.4 % stiffer)."""
    pybmodes = pytest.importorskip("pybmodes")
    from pybmodes.models import RotatingBlade

    deck = Path(pybmodes.__file__).parent / "_examples" / "reference_decks" / "nrel5mw_land"
    assert (deck / "NRELOffshrBsline5MW_Blade.dat").read_bytes() == (BLADES / "NRELOffshrBsline5MW_Blade.dat").read_bytes()
    with pytest.warns(UserWarning):
        blade = RotatingBlade.from_elastodyn(deck / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", elastodyn_compatible=False)
    return blade.refine_mesh(193)


@pytest.mark.slow
def test_nrel5mw_elastodyn_blade_against_pybmodes():
    """The ElastoDyn deck's first ten modes at 0 and 12.1 rpm: flexdyn (16 elements of degree 6) and pybmodes (193
    nodes) on the same file agree to 1.2e-3 relative (measured at most 8e-4, the 10th mode), and the flap or lag
    kind of each mode is the direction of pybmodes' larger displacement."""
    import warnings

    blade = pybmodes_blade()
    scene = flexdyn.load_scene(ROOT / "examples" / "nrel5mw_blade_elastodyn.toml", needs_time=False)
    ours = flexdyn.modes(scene, model="beam3d", omegas=[0.0, 12.1 * np.pi / 30], count=10, plot=False)
    for row, rpm in enumerate((0.0, 12.1)):
        blade._bmi.rot_rpm = rpm
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            theirs = blade.run(n_modes=10, check_model=False)
        gap = ours.frequencies[row] / (2 * np.pi) / theirs.frequencies - 1
        assert np.abs(gap).max() < 1.2e-3, gap
        kinds = ["flap" if np.abs(s.flap_disp).max() > np.abs(s.lag_disp).max() else "lag" for s in theirs.shapes]
        assert list(ours.kinds[row]) == kinds


@pytest.mark.slow
def test_nrel5mw_beamdyn_blade_modes_1_to_3_at_rated_speed():
    """The BeamDyn file at 12.1 rpm (0.73629 Hz flap, 1.08839 Hz lag, 2.00430 Hz flap; examples/nrel5mw_blade.toml's
    gravity, edgewise, moves the third to 2.0041 Hz) against pybmodes' Euler-Bernoulli FEM on the same stations (mass, rotary inertia M44/M55, EI, GJ, EA, the key
    points' twist; 193 nodes): with the file's shear stiffness (GA = EA / 10) made rigid, modes 1-3 agree to 1.5e-3
    (measured -1.5e-4, -1.2e-3, -4.9e-4); the file's finite shear lowers them by 0.9 %, 2.6 % and 2.4 %."""
    import warnings

    import scipy.sparse as sparse

    from flexdyn.analysis.modes import FrozenSpin, linearize, steady_state
    from flexdyn.kinematics.motion import ConstantSpin
    from flexdyn.models.beam3d.geometry import read_key_points
    from flexdyn.models.beam3d.section import from_beamdyn
    from flexdyn.solvers.eigen import eigen, spectrum

    omega = 12.1 * np.pi / 30
    blade = read_blade_file(BLADES / "NRELOffshrBsline5MW_BeamDyn_Blade.dat")
    points, twist = read_key_points(str(BLADES / "NRELOffshrBsline5MW_BeamDyn_key_points.csv"))
    line = ReferenceLine(points + [1.5, 0.0, 0.0], twist)

    def lowest(section):
        model = Beam3DModel(line, section, ConstantSpin(omega), 16, 6)
        frozen = FrozenSpin(model, ConstantSpin(omega))
        K, C, M = (sparse.csr_matrix(A) for A in linearize(frozen, steady_state(frozen)))  # as modes() does
        return spectrum(eigen(K, C, M, 3)[0], 3)[0] / (2 * np.pi)

    section = from_beamdyn(blade, 61.5)
    finite = lowest(section)
    section.stiffness[:, 1:3, 1:3] *= 1e3
    rigid = lowest(section)

    pybmodes_blade()  # the deck's file is ours
    from pybmodes.models import RotatingBlade
    import pybmodes

    deck = Path(pybmodes.__file__).parent / "_examples" / "reference_decks" / "nrel5mw_land"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        other = RotatingBlade.from_elastodyn(deck / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", elastodyn_compatible=False)
        sp, K, M = other._sp, blade.stiffness, blade.mass
        sp.mass_den[:], sp.flp_iner[:], sp.edge_iner[:] = M[:, 0, 0], M[:, 4, 4], M[:, 3, 3]
        sp.flp_stff[:], sp.edge_stff[:], sp.tor_stff[:], sp.axial_stff[:] = K[:, 4, 4], K[:, 3, 3], K[:, 5, 5], K[:, 2, 2]
        sp.str_tw[:] = sp.tw_iner[:] = np.degrees(twist)
        other.refine_mesh(193)._bmi.rot_rpm = 12.1
        theirs = other.run(n_modes=3, check_model=False).frequencies
    assert np.abs(rigid / theirs - 1).max() < 1.5e-3
    assert finite == pytest.approx([0.73629, 1.08839, 2.00430], abs=1e-5)
    assert np.round(1 - finite / rigid, 3).tolist() == [0.009, 0.026, 0.024]


# -- sections from shapes (sectionproperties) -------------------------------------------------------------------


def test_rectangle_and_square_torsion_from_the_warping_function():
    """A 20 x 10 mm rectangle and the square the solid path meshes (section.from = "solid", Example 1): the
    torsion constant from sectionproperties' warping function against Saint-Venant's series
    ``a b^3 / 3 (1 - 192 b / (pi^5 a) sum tanh(n pi a / 2b) / n^5)`` to 1e-5 (measured 9.7e-7 and 7.9e-7 on
    2000 triangles), the shear areas 5/6 A (to 1e-6, measured 3e-8), I = b h^3 / 12 to 1e-9 (the side's (12 I)^(1/4)
    round-off: 3e-11)."""
    pytest.importorskip("sectionproperties")
    from flexdyn.models.beam3d.shapes import shape_properties

    def series(a, b):
        n = np.arange(1, 400, 2)
        return a * b ** 3 / 3 * (1 - 192 / np.pi ** 5 * b / a * np.sum(np.tanh(n * np.pi * a / (2 * b)) / n ** 5))

    p = shape_properties("rectangle", {"width": 0.02, "height": 0.01})
    assert p["torsion"] / series(0.02, 0.01) - 1 == pytest.approx(0.0, abs=1e-5)
    assert (p["i_flap"], p["i_lag"]) == pytest.approx((0.02 * 0.01 ** 3 / 12, 0.01 * 0.02 ** 3 / 12), rel=1e-12)
    assert (p["shear_lag"], p["shear_flap"]) == pytest.approx((5 / 6 * 2e-4, 5 / 6 * 2e-4), rel=1e-6)
    assert p["shear_centre"] == (0.0, 0.0)
    scene = flexdyn.load_scene(EX1, overrides=['section.from="solid"'])
    section = BeamSection.from_scene(scene, 10.0)
    side = (12 * scene.body.inertia) ** 0.25  # the solid's square of the same EI
    G = scene.shear_modulus
    assert section.stiffness[0, 3, 3] / (G * series(side, side)) - 1 == pytest.approx(0.0, abs=1e-5)
    assert section.stiffness[0, 4, 4] == pytest.approx(scene.material.young * scene.body.inertia, rel=1e-9)
    assert section.mass[0] == pytest.approx(scene.material.density * scene.body.area, rel=1e-9)  # rho A kept


def test_tube_and_i_section_against_closed_forms():
    """A tube (D = 0.1 m, wall 0.01 m, meshed as a 128-gon): area, I and J = pi (D^4 - d^4) / 32 within 1e-3 of the
    circle's (measured -4.0e-4, the inscribed polygon's area (n / 2 pi) sin(2 pi / n), and -8.1e-4 on I and J).
    An I (0.1 x 0.2 m, flanges 10 mm, web 6 mm): area and I_flap exact (2e-15), J 2.9 % below the thin-walled
    ``(2 b t_f^3 + h_w t_w^3) / 3``, which leaves out the junctions (measured -2.894 %)."""
    pytest.importorskip("sectionproperties")
    from flexdyn.models.beam3d.shapes import shape_properties

    D, t = 0.1, 0.01
    d = D - 2 * t
    p = shape_properties("tube", {"outer_diameter": D, "wall": t})
    assert abs(p["area"] / (np.pi * (D ** 2 - d ** 2) / 4) - 1) < 1e-3
    assert abs(p["torsion"] / (np.pi * (D ** 4 - d ** 4) / 32) - 1) < 1e-3
    assert abs(p["i_flap"] / (np.pi * (D ** 4 - d ** 4) / 64) - 1) < 1e-3
    b, h, tf, tw = 0.1, 0.2, 0.01, 0.006
    p = shape_properties("I", {"width": b, "height": h, "flange": tf, "web": tw})
    assert p["area"] == pytest.approx(2 * b * tf + (h - 2 * tf) * tw, rel=1e-12)
    assert p["i_flap"] == pytest.approx((b * h ** 3 - (b - tw) * (h - 2 * tf) ** 3) / 12, rel=1e-12)
    assert p["torsion"] / ((2 * b * tf ** 3 + (h - 2 * tf) * tw ** 3) / 3) - 1 == pytest.approx(-0.02894, abs=2e-4)
    assert p["shear_centre"] == (0.0, 0.0)


@pytest.mark.parametrize("overrides,key", [
    (['section.shape="rectangle"', "section.width=0.02"], "section.height"),
    (['section.shape="tube"', "section.outer_diameter=0.1", "section.wall=0.01", "section.flange=0.01"],
     "section.flange"),
    (["section.width=0.02"], "section.width"),
    (['section.shape="rectangle"', "section.width=0.02", "section.height=0.01", "section.ea=1e9"], "section.ea"),
    (['section.from="solid"', f'section.file="{BLADES / "NRELOffshrBsline5MW_Blade.dat"}"'], "section.file"),
])
def test_shape_input_errors(tmp_path, capsys, overrides, key):
    code, err = _input_error(capsys, tmp_path, *overrides)
    assert code == 2 and key in err


def test_the_default_square_warns_under_out_of_plane_loads():
    """The solid's generated mesh: the default square of Example 1's EI stands in for its 0.0775 x 0.0052 m strip;
    a tip force out of the plane of rotation warns (set solid.section = "rectangle"), the planar scene does not."""
    import warnings

    from flexdyn.models.solid.mesh import beam_mesh

    with pytest.warns(UserWarning, match="solid.section = 'square'"):
        beam_mesh(flexdyn.load_scene(EX1, overrides=["loads.tip_force=[0.0, 0.0, 1.0]"]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        beam_mesh(flexdyn.load_scene(EX1))
        beam_mesh(flexdyn.load_scene(EX1, overrides=["loads.tip_force=[0.0, 0.0, 1.0]", 'solid.section="rectangle"']))


def test_a_rectangle_by_its_dimensions_in_a_modes_run(tmp_path):
    """A 2 m cantilever of a 50 x 20 mm rectangle (section.shape, no body.area or body.inertia): the first flap
    and lag frequencies are Euler-Bernoulli's 1.8751^2 sqrt(E I / rho A L^4) with I = w h^3 / 12 out of the plane
    and h w^3 / 12 in it, within 1.5e-4 and 7e-4 (measured -8.0e-5 and -5.0e-4: the shear and rotary inertia
    Euler-Bernoulli leaves out, about (r / L)^2 beta^2 (1 + E / k G) / 2 with r the radius of gyration)."""
    pytest.importorskip("sectionproperties")
    scene_file = tmp_path / "rectangle.toml"
    scene_file.write_text('[material]\ndensity = 1000.0\nyoung = 1e9\npoisson = 0.3\n[body]\nlength = 2.0\n'
                          '[section]\nshape = "rectangle"\nwidth = 0.05\nheight = 0.02\n'
                          '[motion]\nkind = "constant"\nomega = 1.0\n[time]\nend = 0.1\nstep = 0.01\n')
    scene = flexdyn.load_scene(scene_file)
    r = flexdyn.modes(scene, model="beam3d", omegas=[0.0], count=2, plot=False)
    w, h, L, E, rho = 0.05, 0.02, 2.0, 1e9, 1000.0
    closed = 1.8751040687 ** 2 * np.sqrt(E * np.array([w * h ** 3, h * w ** 3]) / 12 / (rho * w * h * L ** 4))
    assert list(r.kinds[0]) == ["flap", "lag"]
    assert np.all(np.abs(r.frequencies[0] / closed - 1) < [1.5e-4, 7e-4])


def test_mass_centre_offset_twists_under_gravity():
    """The mass centre 0.05 m along e2 and gravity along -z: the weight acts off the line, a torque -m g c2 per
    length, and twists the tip by -m g c2 L^2 / (2 GJ) (to 1e-6 relative, measured -1.4e-9), while the tip sags by
    Timoshenko's m g L^4 / (8 EI) + m g L^2 / (2 GA) as without the offset (to 1e-6)."""
    from flexdyn.kinematics.motion import NoMotion

    m, g, c2, L, GJ, EI = 2.0, 9.81, 0.05, 1.0, 1e4, 1e5
    section = BeamSection([0.0], np.diag([1e9, 1e9, 1e9, GJ, EI, EI]), [m], [(1e-3, 5e-4, 5e-4)],
                          mass_centre=[(c2, 0.0)])
    model = Beam3DModel(ReferenceLine.straight(L), section, NoMotion(), 4, 6, probes={"tip": L},
                        gravity=(0.0, 0.0, -g))
    assert model.compiled  # the compiled kernels
    q = stepped_equilibrium(model, 1)
    tip, rotation = model.probe(q)[0], model.probe_rotations(q)[0]
    assert rotation[0] / (-m * g * c2 * L ** 2 / (2 * GJ)) - 1 == pytest.approx(0.0, abs=1e-6)
    assert tip[2] / (-m * g * L ** 4 / (8 * EI) - m * g * L ** 2 / (2 * 1e9)) - 1 == pytest.approx(0.0, abs=1e-6)


def _offset_beam():
    """A beam with its mass centre (0.1, -0.05) m off a prebent, twisted line, in a frame that precesses,
    spins up and translates, under gravity (the two tests below)."""
    from flexdyn.kinematics.moving_axis import Precession

    motion = Precession(1.3, (0.2, 0.1, 1.0), (1.0, 0.0, 0.3), 0.4, spinup_time=2.0).with_base_acceleration(
        (0.5, -0.2, 1.0))
    a = np.radians(np.linspace(0.0, 30.0, 16))
    points = np.column_stack([5 * np.sin(a), 5 * (1 - np.cos(a)), 0.4 * np.sin(a)])
    section = BeamSection([0.0, 2.6], [np.diag([3e6, 1e6, 8e5, 2e3, 5e3, 2e4])] * 2, [7.0, 5.0],
                          [(0.3, 0.1, 0.2)] * 2, mass_centre=[(0.1, -0.05), (0.05, 0.0)])
    return Beam3DModel(ReferenceLine(points, np.radians(np.linspace(0.0, 40.0, 16))), section, motion, 3, 4,
                       gravity=(0.0, 0.0, -9.81))


def test_beamdyn_mass_coupling_gives_the_mass_centre():
    """BeamDyn's mass matrix with the mass centre at (x_cm, y_cm): M[2, 3] = m y_cm, M[2, 4] = -m x_cm, M[0, 5] =
    -m y_cm, M[1, 5] = m x_cm (BeamDyn user guide) is the offset (e2, e3) = (-y_cm, x_cm) in this frame; a
    block of another form is refused."""
    from flexdyn.models.beam3d.blade_files import BeamDynBlade
    from flexdyn.models.beam3d.section import from_beamdyn

    m, x_cm, y_cm = 3.0, 0.2, -0.1
    M = np.diag([m, m, m, 5.0, 4.0, 9.0])
    M[2, 3] = M[3, 2] = m * y_cm
    M[2, 4] = M[4, 2] = -m * x_cm
    M[0, 5] = M[5, 0] = -m * y_cm
    M[1, 5] = M[5, 1] = m * x_cm
    blade = BeamDynBlade(np.array([0.0, 1.0]), np.stack([np.eye(6)] * 2), np.stack([M, M]))
    assert from_beamdyn(blade, 10.0).mass_centre == pytest.approx(np.array([[-y_cm, x_cm]] * 2), abs=1e-15)
    M[0, 5] = M[5, 0] = 0.0
    with pytest.raises(ValueError, match="station 1"):
        from_beamdyn(BeamDynBlade(np.array([0.0, 1.0]), np.stack([np.eye(6)] * 2), np.stack([M, M])), 10.0)


def test_tangent_with_the_mass_centre_off_the_line():
    """The numpy form's complex-step tangent with a mass centre (0.1, -0.05) m off a prebent, twisted line, in a
    frame that precesses, spins up and translates: cq dR/dq + cv dR/dv + ca dR/da against central differences
    (step 1e-6) to 1e-7 of its largest entry, after one accept."""
    from flexdyn.solvers.newton import State

    model = _offset_beam()
    model.compiled = False
    rng = np.random.default_rng(3)
    n = model.ndof
    model.accept(State(0.0, 0.05 * rng.normal(size=n), np.zeros(n), np.zeros(n), np.zeros(n)))
    q, v, acc = 0.05 * rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)
    c = (1.0, 2.0, 3.0)
    J = model.evaluate(0.7, q, v, acc, *c)[1]
    numeric = np.zeros((n, n))
    for k in range(n):
        d = np.zeros(n)
        d[k] = 1e-6
        numeric[:, k] = (model.residual(0.7, q + c[0] * d, v + c[1] * d, acc + c[2] * d)
                         - model.residual(0.7, q - c[0] * d, v - c[1] * d, acc - c[2] * d)) / 2e-6
    assert np.abs(J - numeric).max() < 1e-7 * np.abs(J).max()


@pytest.mark.skipif(not kernels.available, reason="numba is not installed")
def test_compiled_kernels_with_the_mass_centre_off_the_line_equal_the_numpy_form():
    """The compiled kernels (which step the compiled loop) against the numpy form with the mass centre of the
    test above off the prebent, twisted line in the precessing, spinning-up, translating frame, after one
    accept: the residual and cq dR/dq + cv dR/dv + ca dR/da to 1e-13 of their largest entries (measured
    2e-16 and 1e-15)."""
    from flexdyn.solvers.newton import State

    models = [_offset_beam() for _ in range(2)]
    models[1].compiled = False
    assert models[0].compiled
    rng = np.random.default_rng(3)
    n = models[0].ndof
    step, (q, v, acc) = 0.05 * rng.normal(size=n), rng.normal(size=(3, n))
    for model in models:
        model.accept(State(0.0, step.copy(), np.zeros(n), np.zeros(n), np.zeros(n)))
    (r0, J0), (r1, J1) = (model.evaluate(0.7, q, v, acc, 1.0, 2.0, 3.0) for model in models)
    assert np.abs(r0 - r1).max() < 1e-13 * np.abs(r1).max()
    assert np.abs(J0 - J1).max() < 1e-13 * np.abs(J1).max()


def test_mass_centre_offset_bends_a_beam_spinning_about_its_axis():
    """A cantilever spinning at Omega about its own axis (x) with its mass centre c2 off it: the centrifugal
    force m Omega^2 c2 per length, along e2, bends it in lag by m Omega^2 c2 L^4 / (8 EI) (+ the shear's
    m Omega^2 c2 L^2 / 2 GA) to 1e-5 relative (measured 8.2e-8: the centrifugal softening of the deflection
    itself, m Omega^2 L^4 / EI = 1e-6)."""
    from flexdyn.kinematics.motion import ConstantSpin

    m, W, c2, L, EI, GA = 1.0, 1.0, 0.05, 1.0, 1e6, 1e10
    section = BeamSection([0.0], np.diag([1e10, GA, GA, 1e6, EI, EI]), [m], [(1e-4, 5e-5, 5e-5)],
                          mass_centre=[(c2, 0.0)])
    model = Beam3DModel(ReferenceLine.straight(L), section, ConstantSpin(W, (1.0, 0.0, 0.0)), 4, 6,
                        probes={"tip": L})
    tip = model.probe(stepped_equilibrium(model, 1))[0]
    load = m * W ** 2 * c2
    assert tip[1] / (load * L ** 4 / (8 * EI) + load * L ** 2 / (2 * GA)) - 1 == pytest.approx(0.0, abs=1e-5)
