"""system.csv a block of rows at a time (flexdyn.models.system.momenta, SystemModel.system_rows) and the
history's inertial positions (SystemView.rows): the same numbers as the readable form row by row.

- each body kind's compiled momenta, kinetic energy, first moment and mass equal its frame_rows' mass
  partials at (cq, cv, ca) = (0, 0, 1), and its compiled strain energy the body's strain_energy (whose
  gradient the model's own tests check against the elastic forces);
- the tree composed once for rows at different times equals its composition row by row (a spinning ground,
  a prescribed joint's angle law, a joint on a flexible parent's deformed tip).

The momenta themselves are checked against numbers the system code did not produce in test_system_records
(Eq. 58 part by part, conservation at the scheme's order), which now read them through this path.
"""

import numpy as np
import pytest
from test_system import EX1, ROOT, body_beam, point
from test_system_records import hub_with_beams

from flexdyn.analysis.system_output import SystemView
from flexdyn.kinematics import motion as motions
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.system import SystemModel, momenta
from flexdyn.models.system.joints import Fixed, Revolute
from flexdyn.scene.scene import load_scene

pytestmark = pytest.mark.skipif(not momenta.available, reason="numba is not installed")

ROTOR = ROOT / "examples" / "rotor3.toml"
ARM = ROOT / "examples" / "flexible_arm.toml"


def states(system, rows, size, seed=3):
    """``rows`` random times in 0-2 s, coordinates of ``size`` and rates of 10 ``size`` (m, ndof)."""
    rng = np.random.default_rng(seed)
    T = np.sort(rng.uniform(0.0, 2.0, rows))
    return T, size * rng.normal(size=(rows, system.ndof)), 10 * size * rng.normal(size=(rows, system.ndof))


def rotor():
    scene = load_scene(ROTOR)
    return build_model(scene, "system", build_motion(scene))


def spun_beams():
    """Two of Example 1's beams, one on a prescribed spin-up joint (Eq. 68), on a ground turning at
    0.3 rad/s: times enter through the ground and through the joint's angle law."""
    scene = load_scene(EX1)
    law = motions.SpinUp(4.0, 3.0)
    members = [("hub", body_beam(scene), Revolute([0, 0, 1], np.eye(3), "spin", law=law), -1, point([0, 0, 0]))]
    members.append(("arm", body_beam(scene), Fixed(motions.axis_rotation([0, 0, 1], 2.0)), -1,
                    point([0.5, 0.2, 0.0])))
    return SystemModel(members, motions.ConstantSpin(0.3))


@pytest.mark.parametrize("make, kinds", [(rotor, {0, 1}), (hub_with_beams, {0, 2}), (spun_beams, {2})])
def test_compiled_rows_are_the_frame_rows_rows(make, kinds):
    """system_rows on the bodies' compiled arrays against every body's frame_rows row by row, 40 random
    states (deflections 1e-2 of the bodies' scale, so the strain energy's nonlinear terms count).
    Measured largest gaps, relative to each column's largest value: 3.8e-15 (rotor), 4.5e-15 (hub with beams),
    3.4e-16 (spun beams); the columns zero in both stay zero."""
    system = make()
    assert {k[0] for k in system.momenta_kernels().values()} == kinds  # every body compiled
    T, Q, V = states(system, 40, 1e-2)
    compiled, readable = system.system_rows(T, Q, V), system.system_rows(T, Q, V, compiled=False)
    scale = np.abs(readable).max(axis=0)
    assert np.all(np.abs(compiled - readable) <= 5e-14 * scale)


@pytest.mark.parametrize("make", [rotor, hub_with_beams])
def test_compiled_strain_energy_is_the_body_strain_energy(make):
    """Each flexible body's compiled strain energy equals its strain_energy at deflections of 5 percent of
    its scale (measured 5.6e-16 relative, reduced; 3.1e-16, beam)."""
    system = make()
    T, Q, V = states(system, 10, 5e-2)
    for m in system.members:
        if not m.body.ndof:
            continue
        Qb = np.ascontiguousarray(Q[:, m.body_slice])
        energy = momenta.body_momenta(system.momenta_kernels()[m.name], Qb, Qb, np.zeros((len(T), 6)))[4]
        expected = np.array([m.body.strain_energy(q) for q in Qb])
        assert np.abs(energy - expected).max() < 1e-13 * np.abs(expected).max()


def test_rows_at_their_times_compose_as_one_row_each():
    """body_frames and system_rows of rows at different times equal each row's own (a spinning ground and
    a prescribed spin-up), and so do the history's inertial positions of the flexible arm (its second link
    on the first one's deformed tip); measured gaps 0 (frames, rows)."""
    system = spun_beams()
    T, Q, V = states(system, 12, 1e-2)
    frames = system.body_frames(T, Q)
    rows = system.system_rows(T, Q, V)
    for k, (t, q, v) in enumerate(zip(T, Q, V)):
        for batch, one in zip(frames, system.body_frames(t, q)):
            assert np.abs(batch.attitude[k] - one.attitude).max() < 1e-15
            assert np.abs(batch.origin[k] - one.origin).max() < 1e-15
        assert np.abs(rows[k] - system.system_history(t, q, v)).max() <= 1e-15 * np.abs(rows[k]).max()
    scene = load_scene(ARM)
    arm = build_model(scene, "system", build_motion(scene))
    view = SystemView(scene, arm)
    T, Q, V = states(arm, 6, 1e-2)
    P = arm.probe_history(Q)
    positions = view.positions(T, Q, P)
    for k in range(len(T)):
        expected, at = [], 0
        for frame, origins in zip(arm.body_frames(T[k], Q[k]), view.origins):  # one row: r + A^T (X0 + u)
            expected += [frame.origin + frame.attitude.T @ (x + u) for x, u in zip(origins, P[k, at:at + len(origins)])]
            at += len(origins)
        assert np.abs(positions[k] - np.array(expected)).max() < 1e-14
