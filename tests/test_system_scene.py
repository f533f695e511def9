"""Scenes of several bodies ([[bodies]], [[joints]]): flexdyn run on a system scene, and each bad input an
exit 2 naming the key (issue 21)."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from flexdyn.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1 = (EXAMPLES / "weng1992_ex1.toml").as_posix()

ONE_BEAM = f"""
[motion]
kind = "spinup"
omega = 6.0
spinup_time = 15.0

[time]
end = 0.5
step = 0.01

[integrator]
kind = "generalized-alpha"

[[bodies]]
name = "blade"
model = "beam"
scene = "{EX1}"

[[joints]]
name = "root"
kind = "fixed"
parent = "ground"
child = "blade"
"""


def history(folder):
    with open(folder / "history.csv", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def write(tmp_path, text, name="system.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_one_body_system_scene_runs_as_the_single_body_scene(tmp_path):
    """`flexdyn run SYSTEM.toml` (no --model) on Example 1's beam on a fixed joint to the spinning ground:
    history.csv's blade.tip columns equal `flexdyn run weng1992_ex1.toml`'s tip to Newton's tolerance (both
    on the compiled loop, the single body's kernel and the system's, whose tangent takes the frame's part
    by differences, iterate differently: measured 1.6e-11 m on a tip deflection of 1.8e-3 m; on the Python
    loop the two are equal to the bit, tests/test_system.py)."""
    assert main(["run", write(tmp_path, ONE_BEAM), "--out", str(tmp_path / "system"), "--quiet"]) == 0
    assert main(["run", EX1, "--out", str(tmp_path / "single"), "--quiet", "--set", "time.end=0.5", "--set", "time.step=0.01",
                 "--set", "integrator.kind='generalized-alpha'"]) == 0
    header, rows = history(tmp_path / "system")
    single_header, single = history(tmp_path / "single")
    assert header[:4] == ["t", "blade.tip.u", "blade.tip.v", "blade.tip.w"]
    summary = json.loads((tmp_path / "system" / "summary.json").read_text())
    assert summary["status"] == "ok" and summary["model"] == "system" and summary["dofs"] == 24
    assert np.abs(single[:, 2]).max() > 1e-4
    assert np.abs(rows[:, :4] - single[:, :4]).max() < 1e-10
    assert any("[motion], [time], [integrator] are not read" in w for w in summary["warnings"])  # its own spin-up
    # the inertial positions: the system's composed frames against the single body's prescribed motion
    assert header[4:7] == ["blade.tip.X", "blade.tip.Y", "blade.tip.Z"] and single_header[4:7] == ["tip.X", "tip.Y", "tip.Z"]
    assert np.abs(single[:, 5]).max() > 2e-5 and np.abs(rows[:, 4:7] - single[:, 4:7]).max() < 1e-10
    single_summary = json.loads((tmp_path / "single" / "summary.json").read_text())
    assert summary["bodies"] == {"blade": {
        "model": "beam", "dofs": 24, "max_displacement": pytest.approx(single_summary["max_displacement"], abs=1e-10),
        "max_von_mises": pytest.approx(single_summary["max_von_mises"], rel=1e-7),  # measured 1.6e-8: Newton
        "max_von_mises_at": {"t": single_summary["max_von_mises_at"]["t"],
                             "position": pytest.approx(single_summary["max_von_mises_at"]["position"], abs=1e-12)}}}
    assert single_summary["max_von_mises"] > 1e5


def test_flexible_arm_example_runs(tmp_path):
    """examples/flexible_arm.toml, 0-1 s: both links' probes and the joints' angle laws (joints.csv: the
    shoulder's angle is the spin-up law's, Eq. 68 integrated: omega T_s / (2 pi)^2 ... at t = 1 s)."""
    out = tmp_path / "arm"
    assert main(["run", str(EXAMPLES / "flexible_arm.toml"), "--out", str(out), "--quiet", "--set", "time.end=1.0"]) == 0
    header, rows = history(out)
    assert header == ["t", "upper.tip.u", "upper.tip.v", "upper.tip.w", "fore.tip.u", "fore.tip.v", "fore.tip.w",
                      "upper.tip.X", "upper.tip.Y", "upper.tip.Z", "fore.tip.X", "fore.tip.Y", "fore.tip.Z"]
    assert not (out / "rigid.csv").exists()
    with open(out / "joints.csv", newline="") as f:
        joints = list(csv.reader(f))
    assert joints[0] == ["t", "shoulder.angle", "shoulder.rate", "shoulder.torque", "elbow.angle", "elbow.rate",
                         "elbow.torque"]
    with open(out / "system.csv", newline="") as f:
        assert next(csv.reader(f)) == ["t", "px", "py", "pz", "hx", "hy", "hz", "energy"]
    t, angle = float(joints[-1][0]), float(joints[-1][1])
    Ts, w = 5.0, 1.0
    c = Ts / (2 * np.pi)
    assert angle == pytest.approx(w / Ts * (t * t / 2 + c * c * (np.cos(2 * np.pi * t / Ts) - 1.0)), rel=1e-12)
    assert np.abs(rows[:, 5]).max() > 1e-4
    # inertial positions: the upper tip is its displaced tip (5 + u, v) turned by the shoulder's angle; the fore
    # tip lies at the fore link's own (5 + u, v) length from the upper tip, where the elbow sits (to 1e-10 m:
    # measured 5e-12 m, history.csv's 12 significant digits)
    shoulder = np.array([float(row[1]) for row in joints[1:]])
    c, s = np.cos(shoulder), np.sin(shoulder)
    x, y = 5.0 + rows[:, 1], rows[:, 2]
    assert np.abs(rows[:, 7] - (c * x - s * y)).max() < 1e-10 and np.abs(rows[:, 8] - (s * x + c * y)).max() < 1e-10
    reach = np.hypot(rows[:, 10] - rows[:, 7], rows[:, 11] - rows[:, 8])
    assert np.abs(reach - np.hypot(5.0 + rows[:, 4], rows[:, 5])).max() < 1e-10
    assert np.abs(rows[:, [9, 12]]).max() == 0.0


BAD = {
    "unknown parent": ('parent = "ground"\nchild = "blade"', 'parent = "hub"\nchild = "blade"', "joints[0].parent"),
    "unknown child": ('parent = "ground"\nchild = "blade"', 'parent = "ground"\nchild = "tower"', "joints[0].child"),
    "drive on a fixed joint": ('kind = "fixed"', 'kind = "fixed"\ndrive = { kind = "spring", stiffness = 1.0 }',
                               "joints[0].drive"),
    "unknown drive": ('kind = "fixed"', 'kind = "revolute"\ndrive = { kind = "motor" }', "joints[0].drive.kind"),
    "missing body scene": (f'scene = "{EX1}"', 'scene = "no_such_blade.toml"', "bodies[0].scene"),
    "point off the ground's body": ('child = "blade"', 'child = "blade"\nat = { boundary = "tip" }', "joints[0].at"),
    "a planar beam on a tilted axis": ('kind = "fixed"', 'kind = "revolute"\naxis = [1.0, 0.0, 0.0]',
                                       "joints[0].orientation"),
    "body-level table at the top": ("[time]", "[material]\ndensity = 1.0\n[time]", "material"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_system_input_is_exit_2_naming_the_key(tmp_path, capsys, case):
    old, new, key = BAD[case]
    assert old in ONE_BEAM
    assert main(["run", write(tmp_path, ONE_BEAM.replace(old, new, 1)), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert key in err and "system.toml" in err


TWO_BODIES = ONE_BEAM + f"""
[[bodies]]
name = "outer"
model = "beam"
scene = "{EX1}"
set = ["motion.kind='none'"]

[[joints]]
name = "second"
kind = "fixed"
parent = "blade"
child = "outer"
at = [5.0, 0.0, 0.0]
"""


@pytest.mark.parametrize("old, new, key, words", [
    ('parent = "blade"\nchild = "outer"\nat = [5.0, 0.0, 0.0]', 'parent = "blade"\nchild = "outer"\nat = [12.0, 0.0, 0.0]',
     "joints[1].at", "off the beam"),
    ('parent = "blade"\nchild = "outer"', 'parent = "ground"\nchild = "blade"', "joints[1].child", "two parents"),
    ('parent = "ground"\nchild = "blade"', 'parent = "outer"\nchild = "blade"', "joints[0].parent", "closes a loop"),
])
def test_bad_tree_is_exit_2_naming_the_joint(tmp_path, capsys, old, new, key, words):
    text = TWO_BODIES.replace(old, new, 1)
    assert text != TWO_BODIES
    assert main(["run", write(tmp_path, text), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert key in err and words in err


def test_system_scene_refuses_model_option(tmp_path, capsys):
    assert main(["run", write(tmp_path, ONE_BEAM), "--model", "beam", "--quiet"]) == 2
    assert "--model" in capsys.readouterr().err


def test_rotor3_blades_keep_their_cyclic_symmetry(tmp_path):
    """examples/rotor3.toml, 0-0.3 s: three identical blades at 120 degrees on the motor-driven hub, no
    gravity: in their own frames the three tip histories are equal (to 1e-12 m; they differ only by the
    order of the arithmetic), and their inertial positions (history.csv's X, Y, Z) are each other's turned by
    120 degrees about z (to 1e-10 m, the CSV's digits), 10.5 m out less the pitched blade's deflection."""
    out = tmp_path / "rotor"
    assert main(["run", str(EXAMPLES / "rotor3.toml"), "--out", str(out), "--quiet", "--set", "time.end=0.3"]) == 0
    header, rows = history(out)
    assert header[1:4] == ["blade1.tip.u", "blade1.tip.v", "blade1.tip.w"]
    tips = rows[:, 1:10].reshape(len(rows), 3, 3)
    assert np.abs(tips[:, 0]).max() > 1e-5
    assert np.abs(tips - tips[:, :1]).max() < 1e-12
    assert header[10:13] == ["blade1.tip.X", "blade1.tip.Y", "blade1.tip.Z"]
    places = rows[:, 10:19].reshape(len(rows), 3, 3)
    turn = np.array([[-0.5, -np.sqrt(0.75), 0.0], [np.sqrt(0.75), -0.5, 0.0], [0.0, 0.0, 1.0]])
    assert np.abs(places[:, 1] - places[:, 0] @ turn.T).max() < 1e-10
    assert np.abs(places[:, 2] - places[:, 1] @ turn.T).max() < 1e-10
    assert np.linalg.norm(places[0, 0]) == pytest.approx(10.5, abs=1e-12)
    assert np.abs(np.linalg.norm(places[:, 0, :2], axis=1) - 10.5).max() > 1e-9  # the blade's own u, v, w
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "ok" and summary["dofs"] == 1 + 3 * 23


def test_system_vtk_is_one_part_per_body_in_the_inertial_frame(tmp_path):
    """examples/flexible_arm.toml with --vtk, 0-1 s: solution.pvd indexes one part per body at each time
    (ParaView's multiblock); each part's points are its undeformed mesh carried by its frame, and a warp by
    its displacement puts the fore link's tip vertex at history.csv's fore.tip.X, Y, Z (to 1e-10 m, the CSV's
    12 digits) at every
    frame; summary.json's bodies give each link's peaks, near its tip's."""
    import meshio

    out = tmp_path / "arm"
    assert main(["run", str(EXAMPLES / "flexible_arm.toml"), "--out", str(out), "--quiet", "--set", "time.end=1.0",
                 "--set", "output.vtk_frames=5", "--vtk"]) == 0
    entries = [line for line in (out / "solution.pvd").read_text().splitlines() if "<DataSet" in line]
    assert len(entries) == 2 * 6 and 'part="0" file="vtk/upper_00000.vtu"' in entries[0]
    assert 'part="1" file="vtk/fore_00005.vtu"' in entries[-1]
    header, rows = history(out)
    first = meshio.read(out / "vtk" / "fore_00000.vtu")
    tip = int(np.argmax(first.points[:, 0]))
    assert first.points[tip] == pytest.approx([10.0, 0.0, 0.0], abs=1e-12)
    times = [float(line.split('"')[1]) for line in entries[1::2]]
    for k, t in enumerate(times):
        mesh = meshio.read(out / "vtk" / f"fore_{k:05d}.vtu")
        row = rows[np.argmin(np.abs(rows[:, 0] - t))]
        placed = mesh.points[tip] + mesh.point_data["displacement"][tip]
        assert np.abs(placed - row[[header.index(f"fore.tip.{c}") for c in "XYZ"]]).max() < 1e-10
    assert abs(rows[-1, 11]) > 0.05  # the arm has turned (fore.tip.Y -0.055 m at 1 s): not a trivial placement
    bodies = json.loads((out / "summary.json").read_text())["bodies"]
    assert set(bodies) == {"upper", "fore"} and bodies["upper"]["dofs"] == 32
    for name, columns in (("upper", [1, 2, 3]), ("fore", [4, 5, 6])):
        tip = np.linalg.norm(rows[:, columns], axis=1).max()  # the beam's largest is over its quadrature points,
        assert 0.97 * tip < bodies[name]["max_displacement"] <= tip  # the last inside the tip: measured 0.990 tip


def test_system_vtk_in_body_components_is_exit_2(tmp_path, capsys):
    assert main(["run", write(tmp_path, ONE_BEAM), "--out", str(tmp_path / "o"), "--vtk", "--quiet", "--set",
                 "output.vtk_frame='body'"]) == 2
    assert "output.vtk_frame" in capsys.readouterr().err


@pytest.mark.parametrize("command", [["study", "--model", "beam"]])
def test_other_commands_refuse_a_system_scene(tmp_path, capsys, command):
    """`flexdyn run`, `modes`, `static` and `compare --body` take a system: `study` exits 2 (it would analyse one
    body)."""
    assert main([command[0], write(tmp_path, ONE_BEAM), *command[1:], "--out", str(tmp_path / "o")]) == 2
    assert "flexdyn run, modes, static and compare" in capsys.readouterr().err


def test_api_refuses_a_single_body_path_on_a_system(tmp_path):
    import flexdyn
    from flexdyn.errors import SceneError

    scene = flexdyn.load_scene(write(tmp_path, ONE_BEAM))
    with pytest.raises(SceneError, match="runs as a system"):
        flexdyn.run(scene, model="beam")


def test_body_key_its_model_does_not_read_is_exit_2_naming_body_and_key(tmp_path, capsys):
    """A body's scene key that the body's model does not read (the ledger on the body's kind): exit 2 naming
    the body, the key and the models that read it."""
    text = ONE_BEAM.replace('model = "beam"', 'model = "reduced"').replace(
        f'scene = "{EX1}"', f'scene = "{EX1}"\nset = ["loads.tip_moment=[0.0, 0.0, 1.0]"]')
    assert main(["run", write(tmp_path, text), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "body 'blade'" in err and "loads.tip_moment" in err and "--model beam3d" in err
    assert "bodies[0].scene" in err and "system.toml" in err


def test_body_run_tables_are_listed_unused_with_a_warning(tmp_path):
    """The body scene's [time], [integrator], [output] ... that the system's replace: each key under
    summary.json's unused as <body>.<key>, and one warning for the body."""
    out = tmp_path / "o"
    assert main(["run", write(tmp_path, ONE_BEAM.replace(f'scene = "{EX1}"', f'scene = "{EX1}"\nset = '
                                                         '["output.every=3"]')), "--out", str(out), "--quiet",
                 "--set", "time.end=0.02"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert {"blade.time.end", "blade.time.step", "blade.output.every"} <= set(summary["unused"])
    assert all(k.startswith("blade.") for k in summary["unused"])
    assert [w for w in summary["warnings"] if "blade" in w] == [
        "body 'blade': its scene's [motion], [time], [integrator], [output] are not read (the system's joints "
        "and ground move it, its run tables are the system's; summary.json lists the run tables' keys under unused)"]


@pytest.mark.parametrize("old, new", [
    ('model = "beam"', 'model = "beam"\ntorque = [0.0, 0.0, 1.0]'),
    (f'model = "beam"\nscene = "{EX1}"', 'model = "rigid"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\ntorque = [1.0]'),
])
def test_body_torque_is_a_rigid_bodys_three_components(tmp_path, capsys, old, new):
    """bodies.torque: on a flexible body, or not three numbers, exit 2 naming bodies[0].torque."""
    assert main(["run", write(tmp_path, ONE_BEAM.replace(old, new, 1)), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "bodies[0].torque" in capsys.readouterr().err
