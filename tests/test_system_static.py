"""`flexdyn static` on a system of bodies (flexdyn.analysis.static, model "system"): the two-link arm under a
small gravity against Euler-Bernoulli's cantilever, and a floating body under a load that nothing holds."""

import json

import pytest
from test_system_scene import EXAMPLES, write

from flexdyn.cli import main

ARM = (EXAMPLES / "flexible_arm.toml").read_text().replace(
    'scene = "arm_link.toml"', f'scene = "{(EXAMPLES / "arm_link.toml").as_posix()}"\n'
                               'set = ["terms.drop=[\'shear\',\'rotary_inertia\']"]')


def test_two_link_arm_sags_as_one_cantilever(tmp_path):
    """examples/flexible_arm.toml at t = 0 (both joints' angle laws at rest) under gravity g = 0.01 m/s^2 across
    the links, shear and rotary inertia dropped: the elbow on the upper link's deformed tip makes the two 5 m
    links one 10 m cantilever under ``q = rho A g``, ``w(x) = q x^2 (6 L^2 - 4 L x + x^2) / (24 EI)``: the upper
    tip sags by w(5), the fore tip in its own frame (turned by the upper tip's slope ``theta(5)``) by
    ``w(10) - w(5) - 5 theta(5)`` (measured 5e-10 and 1e-8 relative: Hermite elements are exact at the nodes
    under a uniform load; the rest is the Green strain's axial coupling)."""
    out = tmp_path / "static"
    path = write(tmp_path, ARM.replace("[[bodies]]", "[static]\nsteps = 2\n\n[[bodies]]", 1))
    assert main(["static", path, "--set", "loads.gravity=[0.0, -0.01, 0.0]", "--out", str(out), "--quiet"]) == 0
    probes = json.loads((out / "static.json").read_text())["probes"]
    q, EI, L = 1.2 * 0.01, 7.0e10 * 2.0e-7, 10.0

    def w(x):
        return q * x * x * (6 * L * L - 4 * L * x + x * x) / (24 * EI)

    slope = q * 5.0 * (3 * L * L - 15.0 * L + 25.0) / (6 * EI)
    assert -probes["upper.tip"]["v"] == pytest.approx(w(5.0), rel=1e-8)
    assert -probes["fore.tip"]["v"] == pytest.approx(w(10.0) - w(5.0) - 5.0 * slope, rel=1e-7)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["model"] == "system" and summary["steps"] == 2 and set(summary["bodies"]) == {"upper", "fore"}


FLOATING = """
[loads]
gravity = [0.0, 0.0, -9.81]

[[bodies]]
name = "box"
model = "rigid"
mass = 2.0
inertia = [1.0, 1.0, 1.0]

[[joints]]
name = "float"
kind = "free"
parent = "ground"
child = "box"
"""


def test_floating_body_under_a_load_has_no_static_equilibrium(tmp_path, capsys):
    """A free rigid body under gravity: its six coordinates are rigid-body ones, held; the weight on them is
    unbalanced: exit 3 naming the forces, not a wrong equilibrium."""
    assert main(["static", write(tmp_path, FLOATING), "--out", str(tmp_path / "o"), "--quiet"]) == 3
    err = capsys.readouterr().err
    assert "no static equilibrium with the joints at rest" in err and "19.62" in err
