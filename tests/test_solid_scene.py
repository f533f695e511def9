"""Scene-level supports and probes of the solid path: solid.fix, point probes."""

import tomllib
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.solvers.equilibrium import static_equilibrium
from flexdyn.scene import scene_from_dict
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

EX1 = "examples/weng1992_ex1.toml"
DISK = "examples/spinning_disk.toml"


def test_fix_components_on_a_named_boundary():
    """'root:x' fixes only the axial displacement of the root face: 9 nodes of one hex2 face."""
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", 'supports.root="free"', 'solid.fix=["root:x"]',
                                               'supports.tip="clamped"', 'solid.clamp="full"'])
    m = build_model(scene, "solid", build_motion(scene))
    assert 3 * m.nodes - m.ndof == 9 + 27  # root: x of 9 nodes; tip: all of 9 nodes


@pytest.mark.parametrize("entry", ["root", "root:q", ":x", "nowhere:x"])
def test_bad_fix_entries_are_scene_errors(entry):
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", f'solid.fix=["{entry}"]'])
    with pytest.raises(flexdyn.SceneError, match="solid.fix|nowhere") as info:
        build_model(scene, "solid", build_motion(scene))
    assert info.value.source == scene.source and str(info.value).startswith(str(scene.source))


def test_point_probe_matches_the_nodal_displacement():
    """A point probe at a mesh node reports that node's displacement (tip corner, tip load)."""
    L, half = 10.0, (12 * 2e-7) ** 0.25 / 2
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=4", "loads.tip_force=[0.0, 1.0]", "motion.kind='none'",
                                               f"probes.corner.point=[{L}, {half}, {half}]"])
    m = build_model(scene, "solid", build_motion(scene))
    q = static_equilibrium(m)
    node = np.argmin(np.linalg.norm(m.X - [L, half, half], axis=1))
    assert np.allclose(m.probe(q)[1], m._full(q)[node], rtol=1e-12, atol=1e-15)


def test_point_probes_outside_the_mesh_or_on_the_beam_path_are_errors():
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", "probes.out.point=[11.0, 0.0, 0.0]"])
    with pytest.raises(flexdyn.SceneError, match="not inside the mesh"):
        build_model(scene, "solid", build_motion(scene))
    with pytest.raises(flexdyn.SceneError, match="point probe needs the solid path"):
        build_model(scene, "beam", build_motion(scene))
    with pytest.raises(flexdyn.SceneError, match="exactly one of s"):
        flexdyn.load_scene(EX1, overrides=["probes.tip.point=[10.0, 0.0, 0.0]"])


def test_disk_scene_clamped_on_its_hub():
    """The shipped disk scene builds from its mesh file, hub clamped by solid.fix."""
    scene = flexdyn.load_scene(DISK)
    m = build_model(scene, "solid", build_motion(scene))
    assert m.probe_names == ["rim", "mid_radius"] and 3 * m.nodes - m.ndof > 0


def test_tip_force_on_a_mesh_file_equals_the_generated_mesh():
    """loads.tip_force on a mesh file is spread over its boundary "tip" by that boundary's area: the
    10-element Example 1 mesh file deflects as the generated mesh of the same geometry (1e-10), both
    0.6 % under Euler-Bernoulli's P L^3 / 3 EI = 0.02381 m (sliding clamp, 10 hex2 elements)."""
    common = ["loads.tip_force=[0.0, 1.0]", "motion.kind='none'", "solid.clamp='sliding'", "terms.strain='linear'",
              "solid.elements=10"]
    tips = []
    for extra in ([], ["solid.mesh='../meshes/ex1_beam_hex.msh'"]):
        scene = flexdyn.load_scene(EX1, overrides=common + extra)
        m = build_model(scene, "solid", build_motion(scene))
        tips.append(m.probe(static_equilibrium(m))[0, 1])
    assert tips[1] == pytest.approx(tips[0], rel=1e-10)
    assert tips[1] == pytest.approx(1.0 * 10.0**3 / (3 * 7e10 * 2e-7), rel=1e-2)


def test_mesh_scenes_need_no_beam_geometry():
    """The disk scene has no [body]: the solid path builds it and bounds displacements by the mesh's
    extent (its 2 m diameter); the beam path says what it misses and where."""
    scene = flexdyn.load_scene(DISK)
    assert scene.body.length is None and scene.max_displacement is None
    m = build_model(scene, "solid", build_motion(scene))
    assert m.size == pytest.approx(2.0, rel=1e-9)
    with pytest.raises(flexdyn.SceneError, match="needs body.length, body.area, body.inertia") as info:
        build_model(scene, "beam", build_motion(scene))
    assert info.value.source == scene.source
    data = tomllib.loads(Path(scene.source).read_text())
    data.pop("probes")
    with pytest.raises(flexdyn.SceneError, match="needs a \\[probes\\] table"):
        scene_from_dict(data, base_dir=scene.base_dir)


@pytest.mark.parametrize("overrides, section", [
    # Example 1's A = 4e-4 m^2 (rho A = 1.2 kg/m), I = 2e-7 m^4: the square of the same I, side (12 I)^(1/4), its
    # density rho A / side^2; the rectangle of the same A and I, depth sqrt(12 I / A), width A / depth
    ([], f"rectangle: width {(12 * 2e-7) ** 0.25:.6g}, height {(12 * 2e-7) ** 0.25:.6g} m, density "
         f"{3000 * 4e-4 / (12 * 2e-7) ** 0.5:.6g} kg/m^3 (from solid.section = 'square' of body.area and body.inertia)"),
    (['solid.section="rectangle"'], f"rectangle: width {(12 * 2e-7 / 4e-4) ** 0.5:.6g}, height "
                                    f"{4e-4 / (12 * 2e-7 / 4e-4) ** 0.5:.6g} m, density 3000 kg/m^3 (from solid.section = "
                                    "'rectangle' of body.area and body.inertia)"),
    (['section.shape="tube"', "section.outer_diameter=0.05", "section.wall=0.004"],
     "tube: outer_diameter 0.05, wall 0.004 m, density 3000 kg/m^3 (from section.shape)"),
    (['solid.mesh="../meshes/ex1_beam_hex.msh"'], "the mesh file's own (solid.mesh = "),
])
def test_summary_names_the_meshed_section(overrides, section):
    """``summary.json``'s ``section`` says what the solid meshed and from which keys, with the numbers of the
    closed forms of Example 1's A and I (the scene's own numbers, not the model's)."""
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=2", *overrides])
    text = build_model(scene, "solid", build_motion(scene)).summary_facts["section"]
    assert text.startswith(section)
