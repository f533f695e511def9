"""`flexdyn modes` on a system of bodies (flexdyn.analysis.modes, model "system"): a hub free to turn with three
clamped arms against the issue's closed form at rest, and, spinning, its non-collective modes against the
single arm's modes on a hub turning at the same constant speed."""

import csv
import json

import numpy as np
import pytest
from scipy.optimize import brentq
from test_system import collective
from test_system_scene import EXAMPLES

from flexdyn.cli import main

EX1 = (EXAMPLES / "weng1992_ex1.toml").as_posix()
ARM = ["beam.basis='fe'", "beam.elements=8", "terms.drop=['shear','rotary_inertia']"]


def hub_with_arms(arms=3, g=1.0, rb=0.5, L=10.0, rhoA=1.2):
    """A rigid hub on an undriven revolute joint, ``I_hub = g N m L^3``, ``N`` of Example 1's arms clamped at
    ``r = rb L``, 120 degrees apart; the ground spins at ``motion.omega``."""
    text = f'''
[motion]
kind = "constant"
omega = 2.0

[[bodies]]
name = "hub"
model = "rigid"
mass = 1.0
inertia = [1.0, 1.0, {g * arms * rhoA * L ** 3}]

[[joints]]
name = "spin"
kind = "revolute"
parent = "ground"
child = "hub"
axis = [0.0, 0.0, 1.0]
drive = {{ kind = "none" }}
'''
    for k in range(arms):
        phi = 2 * np.pi * k / arms
        text += f'''
[[bodies]]
name = "arm{k}"
model = "beam"
scene = "{EX1}"
set = {json.dumps(ARM)}

[[joints]]
name = "root{k}"
kind = "fixed"
parent = "hub"
child = "arm{k}"
at = [{rb * L * np.cos(phi)}, {rb * L * np.sin(phi)}, 0.0]
orientation = {{ axis = [0.0, 0.0, 1.0], angle = {np.degrees(phi)} }}
'''
    return text


def frequencies(folder):
    with open(folder / "modes.csv", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.slow
def test_modes_of_a_free_hub_with_arms(tmp_path):
    """`flexdyn modes HUB.toml --omega 0:2:2`, a hub free to turn (its angle a rigid-body coordinate: its zero
    roots left out) with three clamped Euler-Bernoulli arms of 8 elements, g = 1, rb = 0.5.

    At rest the lowest nine are the collective modes of the closed form (l = 2.16921, 4.79662, 7.90291) and
    twice the clamped arm's (l = 1.8751, 4.6941, 7.8548), ``w = l^2 sqrt(EI / (m L^4))``: measured largest
    relative error 6.1e-4, the 8 Hermite elements' (tests/test_system.py: 4.0e-5 with 16).  At 2 rad/s the
    non-collective pairs, in which the hub keeps its speed, are `flexdyn modes` of one arm clamped at 5 m on a
    hub spinning at 2 rad/s (the single-body path; measured 3e-10 relative); the collective modes stiffen
    with the speed (5.0825 -> 5.7354 rad/s)."""
    scene = tmp_path / "hub.toml"
    scene.write_text(hub_with_arms())
    assert main(["modes", str(scene), "--omega", "0:2:2", "--count", "9", "--out", str(tmp_path / "system"),
                 "--quiet"]) == 0
    header, system = frequencies(tmp_path / "system")
    assert header[:10] == ["omega", *(f"w{k}" for k in range(1, 10))]
    scale = np.sqrt(7.0e10 * 2.0e-7 / (1.2 * 10.0 ** 4))
    roots = [brentq(collective, a, b, args=(0.5, 1.0)) for a, b in ((1.5, 3.0), (4.0, 5.5), (7.0, 8.5))]
    clamped = [1.8751040687, 4.6940911330, 7.8547574382]
    expected = sorted([l * l * scale for l in roots] + [l * l * scale for l in clamped] * 2)
    assert system[0, 1:10] == pytest.approx(expected, rel=1e-3)
    assert system[0, 1] > 3.0  # the hub's free turn is no frequency

    single = [word for key in [*ARM, "body.root_radius=5.0"] for word in ("--set", key)]
    assert main(["modes", EX1, "--omega", "0:2:2", "--count", "3", "--out", str(tmp_path / "single"), "--quiet",
                 *single]) == 0
    _, arm = frequencies(tmp_path / "single")
    pairs = system[1, [1, 2, 4, 5, 7, 8]].reshape(3, 2)
    assert np.abs(pairs / arm[1, 1:4, None] - 1.0).max() < 1e-8
    assert system[1, 3] > system[0, 3] * 1.1
    critical = json.loads((tmp_path / "system" / "critical.json").read_text())
    assert critical["model"] == "system" and critical["critical_omega"] is None
