"""The reduced run's full-field outputs (flexdyn.models.reduced.outputs) against brute force on the full mesh.

The largest nodal displacement and the peak stress of a block of reduced states are computed with
bounds that leave out groups of nodes and whole states; each must equal the brute-force value of the
expanded field ``u = Phi eta`` by the full solid's own functions (``SolidModel.field``,
``SolidModel.peak_stress``) to round-off: on random ``eta`` and on the states of Example 1's spin-up,
the same value, the same position, the same first state of a block; and a run's summary
(``max_displacement``, ``max_von_mises`` and where) equals the Python loop's, state by state.
"""

import functools
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.reduced.outputs import BATCH, PeakStress, node_groups
from flexdyn.models.reduced.recovery import SYMMETRIC, LocalRows, RecoveredStrain
from flexdyn.models.solid.elasticity import pk2_stress, von_mises
from flexdyn.models.registry import build_model

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")


@functools.lru_cache(maxsize=None)
def reduced(**overrides):
    # 4 modes about rest whatever time.end (by default the basis is at the speed the run reaches, which the
    # shorter runs below would change)
    scene = flexdyn.load_scene(EX1, **{"output.plot": False, "reduced.modes": 4, "reduced.speed": 0.0, **overrides})
    return scene, build_model(scene, "reduced", build_motion(scene))


@functools.lru_cache(maxsize=None)
def spin_up_states(**overrides):
    """The states of Example 1's spin-up 0-8 s (the peak stress is at 7.59 s), every step."""
    scene, model = reduced(**overrides)
    states = []
    flexdyn.run(scene.replace("time.end=8.0"), model="reduced", progress=False,
                monitor=lambda system, state: states.append(state.q.copy()))
    return np.array(states)


def brute_largest(model, q):
    """The largest nodal displacement of the full field ``Phi q``."""
    return np.linalg.norm(model.solid.field(model.expand(q)), axis=1).max()


def random_states(model, count, seed):
    """Random ``eta`` scaled to tip displacements from 1e-4 to 0.3 of the length."""
    rng = np.random.default_rng(seed)
    Q = rng.standard_normal((count, model.ndof))
    scale = np.geomspace(1e-4, 0.3, count) * model.size
    return Q * (scale / np.array([brute_largest(model, q) for q in Q]))[:, None]


def test_node_groups_partition_the_nodes():
    x = np.random.default_rng(0).random((1000, 3)) * [10.0, 1.0, 0.1]
    order, starts = node_groups(x, 30)
    assert np.array_equal(np.sort(order), np.arange(1000))
    assert np.diff(starts).max() <= 30 and starts[-1] == 1000


@pytest.mark.parametrize("overrides", [{}, {"solid.clamp": "full", "reduced.modes": 2}])
def test_largest_displacement_is_the_full_fields(overrides):
    """Random states and the spin-up's: the grouped maximum is the node-by-node one."""
    _, model = reduced(**overrides)
    Q = random_states(model, 40, 1)
    if not overrides:
        Q = np.vstack([Q, spin_up_states()[::10]])
    brute = np.array([brute_largest(model, q) for q in Q])
    np.testing.assert_allclose(model.max_displacement_history(Q), brute, rtol=1e-13, atol=0)
    assert model.max_displacement(Q[-1]) == pytest.approx(brute[-1], rel=1e-13)


@pytest.mark.parametrize("overrides", [{}, {"terms.strain": "linear"}, {"solid.element": "tetp2", "solid.elements": 2}])
def test_peak_stress_is_the_solids(overrides):
    """One state at a time: the value and the position of ``SolidModel.peak_stress(Phi eta)``, with
    the Green strain and the Cauchy stress, with the linear theory, on quadratic tetrahedra."""
    _, model = reduced(**overrides)
    for q in random_states(model, 6, 2)[:-1]:  # up to a tenth of the length: det F stays well away from 0
        value, position = model.solid.peak_stress(model.expand(q))
        fast = model.peak_stress(q)
        assert fast[0] == pytest.approx(value, rel=1e-11)
        np.testing.assert_array_equal(fast[1], position)


def test_largest_peak_stress_of_a_block_is_the_brute_force_one():
    """A block of the spin-up's states: the first state with the largest peak stress, its value and
    position, as the solid finds them state by state; None when nothing exceeds the floor."""
    _, model = reduced()
    Q = spin_up_states()[::3]
    peaks = [model.solid.peak_stress(model.expand(q)) for q in Q]
    values = np.array([p[0] for p in peaks])
    k = int(np.argmax(values))
    found = model.largest_peak_stress(Q, 0.0)
    assert found[0] == k and found[1] == pytest.approx(values[k], rel=1e-12)
    np.testing.assert_array_equal(found[2], peaks[k][1])
    assert model.largest_peak_stress(Q, values[k] * (1 + 1e-9)) is None
    below = model.largest_peak_stress(Q[:k], 0.0)  # the states before the peak: their own largest
    assert below[0] == int(np.argmax(values[:k]))


def screened(model):
    """The model's :class:`PeakStress` as on a large mesh: the recovery not kept dense."""
    stress = model._stress
    return PeakStress(model.solid, stress.gradients.reshape(*stress.shape, 3, 3, -1), dense=False)


def test_recovery_rows_are_the_recovery():
    """A row of ``P`` dotted with a quadrature-point field is that field's recovered value at the node."""
    _, model = reduced()
    solid = model.solid
    field = np.random.default_rng(4).standard_normal((*model._stress.shape, 2))
    nodes = [0, 7, solid.nodes - 1]
    np.testing.assert_allclose(solid.recovery_rows(nodes) @ field.reshape(-1, 2), solid.recovered(field)[nodes],
                               rtol=0, atol=1e-12 * np.abs(field).max())


@pytest.mark.parametrize("overrides", [{}, {"terms.strain": "linear"}])
def test_screened_peak_stress_is_the_brute_force_one(overrides):
    """On a mesh whose recovery is not kept dense: the first state with the largest peak stress of blocks of
    the spin-up's states (every third, the first half, all but the largest, reversed), its value
    and position, as the solid finds them state by state; None above the largest; one random state at a
    time; the watched estimate is the PK2 stress of the recovered Green strain, as the solid recovers it."""
    scene, model = reduced(**overrides)
    stress = screened(model)
    Q = spin_up_states(**overrides)[::3]
    peaks = [model.solid.peak_stress(model.expand(q)) for q in Q]
    values = np.array([p[0] for p in peaks])
    top = int(np.argmax(values))
    for rows in (np.arange(len(Q)), np.arange(len(Q) // 2), np.delete(np.arange(len(Q)), top), np.arange(len(Q))[::-1]):
        k = int(np.argmax(values[rows]))
        found = stress.largest(Q[rows], 0.0)
        assert found[0] == k and found[1] == pytest.approx(values[rows][k], rel=1e-12)
        np.testing.assert_array_equal(found[2], peaks[rows[k]][1])
        assert stress.largest(Q[rows], values[rows][k] * (1 + 1e-9)) is None
    for q in random_states(model, 6, 2)[:-1]:  # as test_peak_stress_is_the_solids
        value, position = model.solid.peak_stress(model.expand(q))
        assert stress.largest(q[None], -np.inf)[1] == pytest.approx(value, rel=1e-11)
    watch, solid = stress._watch, model.solid
    q = Q[len(Q) // 3]
    H = solid._elastic.displacement_gradient(solid.field(model.expand(q)))
    S = pk2_stress(solid.kernel.strain(H), *solid.lame)
    nodes = [w for w in watch.where if w < solid.nodes]
    brute = von_mises(solid.recovered(S.reshape(*S.shape[:2], 9))[nodes].reshape(-1, 3, 3)).max()
    if watch.where[-1] >= solid.nodes:  # a watched point
        brute = max(brute, von_mises(S.reshape(-1, 3, 3)[watch.where[-1] - solid.nodes]))
    assert watch.estimates(q[None])[0] == pytest.approx(brute, rel=1e-6)


def test_the_state_at_rest_is_not_solved_for(monkeypatch):
    """The zero state's stresses are zero, so is their recovery: its peak is the solid's (0 Pa at the first
    node) without a solve, alone or in a block from rest, whose largest is still the brute-force one."""
    _, model = reduced()
    stress, solid = screened(model), model.solid
    rest = np.zeros(model.ndof)
    Q = np.vstack([rest, spin_up_states()[1:BATCH]])  # at most BATCH rows: every live state recovered
    expected, brute = solid.peak_stress(model.expand(rest)), [solid.peak_stress(model.expand(q))[0] for q in Q]
    solves, recovered = [], solid.recovered
    monkeypatch.setattr(solid, "recovered", lambda values: solves.append(values.shape) or recovered(values))
    value, position = stress(rest)
    assert value == expected[0] == 0.0 and not solves
    np.testing.assert_array_equal(position, expected[1])
    assert stress.largest(rest[None], 0.0) is None and not solves
    found = stress.largest(Q, 0.0)
    assert len(solves) == len(Q) - 1
    assert found[0] == int(np.argmax(brute)) and found[1] == pytest.approx(max(brute), rel=1e-12)


def test_stress_bounds_hold():
    """The bound of each state's largest recovered nodal stress is above its exact value, on the spin-up
    and on random states (the fields far from the sampled ones)."""
    _, model = reduced()
    stress = model._stress
    for Q in (spin_up_states()[::2], random_states(model, 30, 3)):
        sigma, _ = stress._qp_stresses(Q)
        exact = stress._nodal(sigma).max(axis=1)
        assert np.all(stress._bounds(sigma) >= exact)


@pytest.mark.slow
def test_run_summary_is_the_python_loops():
    """Example 1, 0-8 s: the compiled loop's summary (outputs over blocks of states) against the Python
    loop's (the outputs state by state) and against the solid's functions on every output state."""
    scene, _ = reduced()
    scene = scene.replace("time.end=8.0", "output.every=2")
    runs = {}
    for compiled in (True, False):
        states = []
        result = flexdyn.run(scene, model="reduced", progress=False, compiled=compiled,
                             monitor=lambda system, state: states.append((state.t, state.q.copy())))
        runs[compiled] = result.summary, states
    (fast, states), (python, _) = runs[True], runs[False]
    assert fast["loop"] == "compiled" and python["loop"].startswith("python")
    for key in ("max_displacement", "max_von_mises"):
        assert fast[key] == pytest.approx(python[key], rel=1e-9)
    assert fast["max_von_mises_at"]["t"] == python["max_von_mises_at"]["t"]
    np.testing.assert_allclose(fast["max_von_mises_at"]["position"], python["max_von_mises_at"]["position"])
    _, model = reduced()
    recorded = states[::2]  # the initial state and every second step
    peaks = [model.solid.peak_stress(model.expand(q)) for _, q in recorded]
    k = int(np.argmax([p[0] for p in peaks]))
    assert fast["max_von_mises"] == pytest.approx(peaks[k][0], rel=1e-9)
    assert fast["max_von_mises_at"]["t"] == pytest.approx(recorded[k][0])
    assert fast["max_displacement"] == pytest.approx(max(brute_largest(model, q) for _, q in states), rel=1e-9)


def test_summary_records_the_reduction():
    """The basis makeup in summary.json: ``reduced.modes`` vibration modes, the rest load vectors and
    static derivatives, as many as the coordinates; the ECSW selection when used."""
    scene, model = reduced(**{"solid.elements": 4, "reduced.modes": 2})
    summary = flexdyn.run(scene.replace("time.end=0.05"), model="reduced", progress=False).summary
    reduction = summary["reduction"]
    assert reduction["kinds"]["mode"] == 2 and sum(reduction["kinds"].values()) == summary["dofs"]
    assert reduction["derivatives"] == "static" and reduction["speed"] == 0.0 and reduction["ecsw"] is None
    hyper = flexdyn.run(scene.replace("time.end=0.05", 'reduced.quadrature="ecsw"'), model="reduced",
                        progress=False).summary["reduction"]["ecsw"]
    assert hyper["of"] == 4 and 0 < hyper["elements"] <= 4


def test_without_numba_the_same_outputs(monkeypatch):
    """The numpy forms (no compiled kernels) give the compiled forms' values."""
    from flexdyn.models.reduced import kernels

    _, model = reduced()
    Q = spin_up_states()[::20]
    largest, peak = model.max_displacement_history(Q), model.largest_peak_stress(Q, 0.0)
    for name in ("largest_in_groups", "stresses", "von_mises"):
        monkeypatch.setattr(kernels, name, None)
    np.testing.assert_allclose(model.max_displacement_history(Q), largest, rtol=1e-13)
    for slow in (model.largest_peak_stress(Q, 0.0), screened(model).largest(Q, 0.0)):
        assert slow[0] == peak[0] and slow[1] == pytest.approx(peak[1], rel=1e-12)


def long_beam():
    """Example 1 on 40 elements along: the patch of a row of the recovery (LocalRows) is a part of the mesh."""
    return reduced(**{"solid.elements": 40})


def test_local_rows_are_the_recovery_rows():
    """Rows of ``P = M^-1 B`` solved on patches of elements are the solid's rows (its factorization of the
    whole mass), at the root, inside and at the tip: within 1e-14 of a row's absolute sum (measured
    1.5e-15, the round-off of the solves)."""
    _, model = long_beam()
    solid = model.solid
    rows = LocalRows(solid.recovery_moments(), solid._elastic.nodes, solid.nodes)
    nodes = [0, 5, solid.nodes // 2, solid.nodes - 1]
    local, exact = rows.rows(nodes), solid.recovery_rows(nodes)
    assert np.all(np.abs(local - exact).sum(axis=1) <= 1e-14 * np.abs(exact).sum(axis=1))
    assert rows.rows(nodes[::-1]).tolist() == local[::-1].tolist()  # from the cache, in the order asked


def test_recovered_strain_is_the_solids():
    """The polynomial in ``eta`` of the recovered Green strain is the solid's recovery of the strain of the
    expanded field, at a state of the spin-up and at a random one: within 1e-5 of its largest entry (float32;
    measured 2.5e-6)."""
    _, model = long_beam()
    solid = model.solid
    strain = RecoveredStrain.of(solid, model.expansion.gradients)
    for q in (spin_up_states(**{"solid.elements": 40})[400], random_states(model, 3, 5)[1]):
        E = solid.kernel.strain(solid._elastic.displacement_gradient(solid.field(model.expand(q))))
        brute = solid.recovered(E.reshape(*E.shape[:2], 9))[:, SYMMETRIC]
        np.testing.assert_allclose(strain.strains(q[None])[0], brute, rtol=0, atol=1e-5 * np.abs(brute).max())


@pytest.mark.parametrize("overrides", [{}, {"terms.strain": "linear"}])
def test_checked_peak_stress_is_the_brute_force_one(overrides, monkeypatch):
    """As a run from a large mesh's file computes it (no factorization: the rows by patches, every state's
    peak checked by the recovered strain, the solid's recovery made to raise): the first state with the
    largest peak stress of blocks of the spin-up's states, its value and position, as the solid finds them
    state by state; None above the largest; the state at rest; random states one at a time (strains up to
    0.1, far beyond the assumption's: recovered in full where the checks cannot decide)."""
    overrides = {"solid.elements": 40, **overrides}
    _, model = reduced(**overrides)
    solid = model.solid
    Q = spin_up_states(**overrides)[::3]
    peaks = [solid.peak_stress(model.expand(q)) for q in Q]
    randoms = random_states(model, 6, 2)[:-1]
    brute_randoms = [solid.peak_stress(model.expand(q)) for q in randoms]
    rest = np.zeros(model.ndof)
    at_rest = solid.peak_stress(model.expand(rest))
    stress = screened(model)
    stress.use_recovered_strain(RecoveredStrain.of(solid, model.expansion.gradients))
    monkeypatch.setattr(solid, "recovery_rows", LocalRows(solid.recovery_moments(), solid._elastic.nodes,
                                                          solid.nodes).rows)
    monkeypatch.setattr(solid, "recovered", lambda values: pytest.fail("a full recovery"))
    values = np.array([p[0] for p in peaks])
    top = int(np.argmax(values))
    for rows in (np.arange(len(Q)), np.arange(len(Q) // 2), np.delete(np.arange(len(Q)), top), np.arange(len(Q))[::-1],
                 np.arange(BATCH)):
        k = int(np.argmax(values[rows]))
        found = stress.largest(Q[rows], 0.0)
        assert found[0] == k and found[1] == pytest.approx(values[rows][k], rel=1e-12)
        np.testing.assert_array_equal(found[2], peaks[rows[k]][1])
        assert stress.largest(Q[rows], values[rows][k] * (1 + 1e-9)) is None
    assert stress(rest)[0] == at_rest[0] == 0.0 and np.array_equal(stress(rest)[1], at_rest[1])
    monkeypatch.undo()  # random states of strains up to 0.1: widening the watch may end in full recoveries
    for q, (value, position) in zip(randoms, brute_randoms):
        fast = stress(q)
        assert fast[0] == pytest.approx(value, rel=1e-11)
        np.testing.assert_array_equal(fast[1], position)
