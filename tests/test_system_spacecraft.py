"""examples/spacecraft_panels.toml (issue 21): a free-floating rigid bus with two reduced flexible panels on
fixed joints, slewed by a constant torque on the bus (bodies.torque, bus components).  Checked against the
balance laws, from the run's own outputs (joints.csv: the bus's attitude and angular velocity; system.csv:
the momenta and energy), each side integrated here by the trapezoidal rule over the recorded steps:

- the linear momentum stays zero (no force);
- the angular momentum about the origin changes by the torque's impulse, int A^T tau dt;
- the energy (kinetic plus the panels' strain energy) changes by the torque's work, int tau . omega dt;

both to the scheme's order: the gaps fall by about 4 when the step halves."""

import csv

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_system_scene import EXAMPLES

from flexdyn.cli import main

TORQUE = np.array([1.0, 0.0, 10.0])  # N m: the example's bodies.torque of the bus


def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def integral(t, f):
    """The running trapezoidal integral of the rows of ``f`` over the times ``t``."""
    steps = 0.5 * (f[1:] + f[:-1]) * np.diff(t).reshape(-1, *([1] * (f.ndim - 1)))
    return np.concatenate([np.zeros((1, *f.shape[1:])), np.cumsum(steps, axis=0)])


def balance_gaps(out, step):
    assert main(["run", str(EXAMPLES / "spacecraft_panels.toml"), "--out", str(out), "--quiet", "--set",
                 "time.end=2.0", "--set", f"time.step={step}"]) == 0
    joints_header, joints = table(out / "joints.csv")
    system_header, system = table(out / "system.csv")
    assert joints_header[4:7] == ["orbit.rx", "orbit.ry", "orbit.rz"]
    assert joints_header[10:13] == ["orbit.wx", "orbit.wy", "orbit.wz"]
    assert system_header == ["t", "px", "py", "pz", "hx", "hy", "hz", "energy"]
    t = joints[:, 0]
    attitude = Rotation.from_rotvec(joints[:, 4:7]).as_matrix()  # bus -> inertial (the ground at rest)
    impulse = integral(t, attitude @ TORQUE)
    work = integral(t, joints[:, 10:13] @ TORQUE)
    dH = system[:, 4:7] - system[0, 4:7]
    dE = system[:, 7] - system[0, 7]
    assert np.abs(impulse[-1]).max() > 19.0 and work[-1] > 1.0  # the slew: 20 N m s, 1.15 J by t = 2 s
    return np.abs(system[:, 1:4]).max(), np.abs(dH - impulse).max(), np.abs(dE - work).max()


@pytest.mark.slow
def test_spacecraft_slew_keeps_the_balance_laws(tmp_path):
    """0-2 s at h = 0.02 and 0.01 s.  Measured: |P| 1.8e-10 N s (the larger of the two; 9.5e-11 before the
    basis solved its second Krylov vectors in one block with the static derivatives, a solve of another
    round-off: |P| is the round-off the steps accumulate, 1e-11 of the slew's impulse); the angular-momentum gap 3.8e-5,
    1.0e-5 N m s (of an impulse of 20 N m s; ratio 3.8); the energy gap 6.7e-8, 1.5e-8 J (of a work of
    1.15 J; ratio 4.3)."""
    coarse = balance_gaps(tmp_path / "coarse", 0.02)
    fine = balance_gaps(tmp_path / "fine", 0.01)
    assert max(coarse[0], fine[0]) < 3e-10
    assert coarse[1] < 4.5e-5 and coarse[2] < 8e-8
    assert coarse[1] / fine[1] == pytest.approx(4.0, rel=0.1)
    assert coarse[2] / fine[2] == pytest.approx(4.0, rel=0.15)
