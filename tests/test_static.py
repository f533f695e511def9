"""``flexdyn static``: equilibria in load steps, written to static.json, against closed forms.

* the roll-up of a cantilever by a tip moment 2 pi EI / L (beam3d): the circle of radius L / 2 pi, so
  the tip returns to the root, turned a full turn, and mid-span lies at 2 R = L / pi, turned by pi;
* the steady spinning state of Example 1 (beam and beam3d): the centrifugal stretch of a uniform bar,
  ``u(L) = rho Omega^2 L^3 / 3 E``, to the second-order terms it leaves out (rho Omega^2 L^2 / E = 1.5e-4).
"""

import json
from pathlib import Path

import numpy as np
import pytest

from flexdyn.cli import main

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")
ROLLUP = """title = "roll-up (Simo & Vu-Quoc 1986)"
[material]
density = 1.0
young = 1.0e4
shear = 1.0e4
[body]
length = 10.0
area = 1.0
inertia = 0.01
[section]
ea = 1e4
ga_lag = 1e4
ga_flap = 1e4
gj = 200.0
ei_lag = 100.0
ei_flap = 100.0
mass = 1.0
inertia_lag = 0.01
inertia_flap = 0.01
inertia_polar = 0.02
[motion]
kind = "none"
[loads]
tip_moment = [0.0, -62.83185307179586, 0.0]
[probes.tip]
s = 10.0
[probes.middle]
s = 5.0
"""


def test_static_rollup_writes_probes_and_rotations(tmp_path, capsys):
    """Tip at the root to 1e-9 m (measured 3e-12) with its rotation vector zero (a full turn), mid-span at
    L / pi to 1e-6 m (measured 7e-8 m) turned by pi, in 10 load steps on 4 elements of degree 4; the VTK
    frame's tip vertex, displaced, at the root too."""
    scene = tmp_path / "rollup.toml"
    scene.write_text(ROLLUP)
    out = tmp_path / "out"
    assert main(["static", str(scene), "--model", "beam3d", "--out", str(out)]) == 0
    probes = json.loads((out / "static.json").read_text())["probes"]
    tip, middle = probes["tip"], probes["middle"]
    assert abs(tip["u"] + 10.0) < 1e-9 and abs(tip["w"]) < 1e-9 and np.abs(tip["rotation"]).max() < 1e-9
    assert middle["w"] == pytest.approx(10.0 / np.pi, abs=1e-6) and middle["u"] == pytest.approx(-5.0, abs=1e-6)
    assert np.linalg.norm(middle["rotation"]) == pytest.approx(np.pi, abs=1e-6)
    import meshio  # the equilibrium as a one-frame VTK series: the tip vertex, displaced, at the root

    frame = meshio.read(out / "vtk" / "frame_00000.vtu")
    assert (out / "solution.pvd").exists() and np.abs(frame.points[-1] + frame.point_data["displacement"][-1]).max() < 1e-9
    summary = json.loads((out / "summary.json").read_text())
    assert summary["model"] == "beam3d" and summary["steps"] == 10
    assert "ok" in capsys.readouterr().out


@pytest.mark.parametrize("model", ["beam", "beam3d"])
def test_static_steady_spin_stretch(tmp_path, model):
    """Example 1 at a constant 6 rad/s: tip u = rho Omega^2 L^3 / 3 E = 5.142857e-4 m within 1e-4 relative
    (measured -3e-5 on the beam's Green strain, +6e-5 on beam3d's: the stretch's own centrifugal load)."""
    out = tmp_path / model
    assert main(["static", EX1, "--model", model, "--out", str(out), "--quiet",
                 "--set", 'motion.kind="constant"']) == 0
    tip = json.loads((out / "static.json").read_text())["probes"]["tip"]
    assert tip["u"] == pytest.approx(3000 * 36 * 1000 / (3 * 7e10), rel=1e-4)
    assert ("rotation" in tip) == (model == "beam3d")


def test_static_input_error_exit_2(tmp_path, capsys):
    code = main(["static", EX1, "--model", "beam3d", "--out", str(tmp_path), "--set", "static.steps=0"])
    assert code == 2 and "static.steps" in capsys.readouterr().err


def test_static_from_the_api_on_a_scene_without_time():
    """``flexdyn.static`` is exported, and a scene given as a dict without ``[time]`` (``needs_time=False``,
    as ``flexdyn static`` loads its file) runs it: Example 1's stretch at 6 rad/s, rho Omega^2 L^3 / 3 E,
    as above (measured -3e-5); with the default ``needs_time`` the missing span is exit 2 naming it."""
    import tomllib

    import flexdyn
    from flexdyn.analysis import static
    from flexdyn.errors import SceneError

    assert flexdyn.static is static.static and "static" in flexdyn.__all__ and "StaticResult" in flexdyn.__all__
    with open(EX1, "rb") as file:
        data = tomllib.load(file)
    data.pop("time")
    data["motion"]["kind"] = "constant"
    scene = flexdyn.scene_from_dict(data, base_dir=Path(EX1).parent, needs_time=False)
    tip = flexdyn.static(scene, model="beam").probes["tip"]
    assert tip[0] == pytest.approx(3000 * 36 * 1000 / (3 * 7e10), rel=1e-4)
    with pytest.raises(SceneError, match="time"):
        flexdyn.scene_from_dict(data, base_dir=Path(EX1).parent)


def test_a_failed_static_run_says_nothing_was_written(tmp_path, capsys, monkeypatch):
    """A static run writes its files at the end: a solver failure (exit 3) says so, and leaves none."""
    from flexdyn.analysis import static
    from flexdyn.errors import SolverError

    def fail(*args, **kwargs):
        raise SolverError("Newton did not converge on load step 1 of 10")

    monkeypatch.setattr(static, "stepped_equilibrium", fail)
    out = tmp_path / "static"
    assert main(["static", EX1, "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert err.rstrip().endswith(f"Newton did not converge on load step 1 of 10; nothing was written to {out}/")
    assert not out.exists() or not any(out.iterdir())
