"""The reduced solid (--model reduced, flexdyn.models.reduced) against the full solid on the same mesh.

* the projection is exact: the reduced elastic force, tangent and energy equal ``Phi^T f(Phi eta)``
  of the full solid's kernel at random ``eta`` to round-off, and every inertia operator of
  Eq. (44) equals the projected full residual and tangents under a spin-up with gravity;
* the vibration modes in the basis are the full solid's: the reduced Campbell diagram at rest
  reproduces the full solid's lowest frequencies (Rayleigh-Ritz with the exact eigenvectors);
* Example 3's critical speed from the reduced model's modes against the full solid's
  3.23801 rad/s at 20 Hex2 (tests/test_modes.py);
* Example 1 against the full solid run on the same mesh, both clamps: the peak tip v within 0.1 %
  with the second-order vectors; without them the body is wrong: modes only lock
  (the membrane strain of a bending mode has no axial shape to relax into), and with the linear
  theory the reduced beam diverges, as the linear theory does;
* the Jacobi integral kept by the energy scheme at constant spin;
  (and its divergence time against the closed-form crossing of the first bending frequency and the
  beam path's linear theory);
* the file contract: flexdyn reduce, reuse when the file matches, rebuild with a message, exit 2,
  the same for a file from another version of the code or with edited arrays;
* ECSW: the element selection is Lawson-Hanson's NNLS (scipy's), capped, and its weighted elements
  reproduce the exact reduced force to its tolerance; a selection above it warns with its residual.
"""

import functools
import json
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.cli import main
from flexdyn.errors import SceneError
from flexdyn.kinematics.motion import SpinUp
from flexdyn.models.reduced import ReducedModel, project
from flexdyn.models.reduced.ecsw import TOLERANCE, sparse_nnls
from flexdyn.models.reduced.store import default_file
from flexdyn.solvers.equilibrium import static_equilibrium
from flexdyn.solvers.integrator import Scheme, StepStats, integrate

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1, EX3 = str(EXAMPLES / "weng1992_ex1.toml"), str(EXAMPLES / "weng1992_ex3.toml")
EX3_SOLID_CRITICAL = 3.23801  #: rad/s, the full solid at 20 hex2 elements, sliding clamp (tests/test_modes.py)


def solid_of(path, **overrides):
    scene = flexdyn.load_scene(path, **overrides)
    return scene, build_model(scene, "solid", build_motion(scene))


@pytest.mark.parametrize("overrides", [{}, {"solid.volumetric": "reduced", "solid.element": "hexs2"},
                                       {"solid.element": "tetp2", "solid.elements": 2}])
def test_projected_elastic_force_is_exact(overrides):
    """``f(eta) = Phi^T f_full(Phi eta)`` and the same for the tangent and energy, at strains up to
    order one, on a random basis (hex2, the selective kernel on hexs2, tetp2)."""
    _, solid = solid_of(EX1, **{"solid.elements": 4, **overrides})
    rng = np.random.default_rng(1)
    n = 7
    Phi = rng.standard_normal((solid.ndof, n)) * 1e-2
    tensors = project(solid.kernel, np.stack([solid.field(Phi[:, j]) for j in range(n)]))
    z, zero = np.zeros(solid.ndof), (np.zeros((3, 3)),) * 3 + (np.zeros(3),)
    rest = solid.evaluate_factors(zero, z, z, z, 0, 0, 0, tangent=False)[0]
    for scale in (0.1, 1.0, 10.0):
        eta = scale * rng.standard_normal(n)
        r, K = solid.evaluate_factors(zero, Phi @ eta, z, z, 1.0, 0.0, 0.0)
        f, Kr = tensors.force(eta)
        full = Phi.T @ (r - rest)
        assert np.abs(f - full).max() < 1e-12 * np.abs(full).max()
        assert np.abs(Kr - Phi.T @ (K @ Phi)).max() < 1e-12 * np.abs(Kr).max()
        assert tensors.energy(eta) == pytest.approx(solid.strain_energy(Phi @ eta), rel=1e-12)


def test_reduced_residual_is_the_projected_full_residual():
    """Under a spin-up with a tilted axis, base acceleration and gravity, the reduced residual and
    tangents equal ``Phi^T R(Phi q, Phi v, Phi a)`` and ``Phi^T J Phi``: every operator of Eq. (44)."""
    scene, solid = solid_of(EX1, **{"solid.elements": 4, "loads.gravity": [0.0, -9.81, 1.0],
                                    "motion.base_acceleration": [0.3, 0.2, -0.1]})
    solid.motion = SpinUp(6.0, 15.0, axis=(0.2, 0.1, 1.0)).with_base_acceleration((0.3, 0.2, -0.1))
    model = ReducedModel.build(solid, 4)
    rng = np.random.default_rng(2)
    Phi = model.Phi
    q, v, a = (rng.standard_normal(model.ndof) * s for s in (1.0, 3.0, 10.0))
    for t in (3.0, 7.5):
        r, J = model.evaluate(t, q, v, a, 0.3, 0.7, 1.1)
        rf, Jf = solid.evaluate(t, Phi @ q, Phi @ v, Phi @ a, 0.3, 0.7, 1.1)
        assert np.abs(r - Phi.T @ rf).max() < 1e-11 * np.abs(r).max()
        assert np.abs(J - Phi.T @ (Jf @ Phi)).max() < 1e-11 * np.abs(J).max()
    np.testing.assert_allclose(model.mass, np.eye(model.ndof), atol=1e-12)
    np.testing.assert_allclose(model.probe(q), solid.probe(Phi @ q), rtol=1e-12, atol=1e-15)
    assert model.max_displacement(q) == pytest.approx(solid.max_displacement(Phi @ q), rel=1e-12)
    big, small = 1e3 * q, 1e-3 * q  # the points evaluated, and the bound of a small deflection
    assert model.smallest_jacobian(big) == pytest.approx(solid.smallest_jacobian(Phi @ big), rel=1e-12)
    assert 0 < model.smallest_jacobian(small) <= solid.smallest_jacobian(Phi @ small)


def test_campbell_at_rest_has_the_full_solids_frequencies():
    """The basis holds the exact lowest eigenvectors, so the reduced model's lowest frequencies at
    rest are the full solid's (Rayleigh-Ritz), from modes --model reduced: each frequency the full
    solid's sweep finds (its shift-invert Arnoldi may return one of a square section's y/z pair) is
    one of the reduced ones, to the full solid's conditioning floor (eps cond(K) ~ 1e-5, see
    tests/test_modes.py)."""
    scene = flexdyn.load_scene(EX3, **{"solid.elements": 6, "solid.clamp": "sliding", "reduced.modes": 4,
                                       "reduced.speed": 0.0})  # the basis at rest (the default: the scene's speed)
    full = flexdyn.modes(scene, model="solid", omegas="0:0:1", count=4).frequencies[0]
    reduced = flexdyn.modes(scene, model="reduced", omegas="0:0:1", count=4)
    assert reduced.dofs < 20 and reduced.critical["model"] == "reduced"
    w = reduced.frequencies[0]
    assert w[0] == pytest.approx(w[1], rel=1e-8) and w[2] == pytest.approx(w[3], rel=1e-8)  # y and z
    for f in full[full < 1.01 * w[-1]]:
        assert np.abs(w / f - 1).min() < 1e-5


def test_example3_critical_speed_from_the_reduced_modes():
    """Example 3 (20 hex2, sliding clamp): the reduced model's critical speed against the full
    solid's 3.23801 rad/s; a Ritz basis is stiffer, so it lies at or above it."""
    scene = flexdyn.load_scene(EX3, **{"solid.elements": 20, "solid.clamp": "sliding"})
    r = flexdyn.modes(scene, model="reduced", omegas="0:3.5:8", count=6)
    wc = r.critical["critical_omega"]
    assert r.dofs <= 30
    assert 0 <= wc / EX3_SOLID_CRITICAL - 1 < 1e-5
    assert np.all(r.growth[r.omegas < wc] == 0.0)  # a conservative gyroscopic system: neutral oscillations
    assert r.critical["flutter"]["first_omega"] is None


@functools.cache
def _run(model, clamp, overrides=()):
    scene = flexdyn.load_scene(EX1, **{"solid.elements": 8, "time.step": 0.02, "solid.clamp": clamp,
                                       "output.plot": False, **dict(overrides)})
    result = flexdyn.run(scene, model=model)
    return result, result.probes["tip"][:, 1].min()


def _ex1(model, clamp, **overrides):
    """Example 1 on 8 hex2 elements, step 0.02 s: ``(result, peak tip v)``, each case run once."""
    return _run(model, clamp, tuple(sorted(overrides.items())))


@pytest.mark.slow
@pytest.mark.parametrize("clamp", ["sliding", "full"])
def test_example1_peak_against_the_full_solid(clamp):
    """Example 1's spin-up on 8 hex2 elements, step 0.02 s: the reduced peak tip v within 0.1 % of
    the full solid's on the same mesh and step, with the default basis: 6 modes chosen by reduced.tolerance
    about the spin at 6 rad/s, 31 coordinates."""
    full, peak = _ex1("solid", clamp)
    reduced, peak_r = _ex1("reduced", clamp)
    assert full.status == reduced.status == "ok"
    assert reduced.summary["dofs"] <= 31 and reduced.summary["reduction"]["modes"] == 6
    assert abs(peak_r / peak - 1) < 1e-3


#: rad/s, Example 1's first bending frequency, Euler-Bernoulli: 1.8751^2 sqrt(EI / (rho A L^4))
EX1_FIRST_BENDING = 1.8751040687**2 * (7.0e10 * 2.0e-7 / (3.0e3 * 4.0e-4 * 10.0**4)) ** 0.5


@pytest.mark.slow
def test_without_second_order_vectors_the_reduction_fails():
    """The same spin-up (sliding clamp) on the modes alone: with the Green strain the bending modes
    cannot shorten axially, so the membrane strain locks them (peak below a fifth of the full
    solid's); with the linear theory the reduced beam has no geometric stiffness and diverges past
    the first bending frequency, as the linear theory does.  The spin-up's rate reaches the closed
    form 3.7977 rad/s at 8.512 s; from there the lag mode grows, and the displacement passes the
    10 m bound at 9.20 s, within 0.05 s of the beam path's linear theory (an independent model:
    8 modes, Timoshenko; measured 9.18 s)."""
    _, peak = _ex1("solid", "sliding")
    locked, peak_none = _ex1("reduced", "sliding", **{"reduced.derivatives": "none"})
    assert locked.status == "ok" and abs(peak_none) < 0.2 * abs(peak)
    linear, _ = _ex1("reduced", "sliding", **{"reduced.derivatives": "none", "terms.strain": "linear"})
    beam = flexdyn.run(flexdyn.load_scene(EX1, **{"time.step": 0.02, "terms.strain": "linear", "output.plot": False}))
    assert linear.status == beam.status == "diverged"
    crossing = brentq(lambda t: SpinUp(6.0, 15.0).rate(t) - EX1_FIRST_BENDING, 0.0, 15.0)
    assert crossing == pytest.approx(8.512, abs=1e-3)
    assert crossing < linear.t[-1] and abs(linear.t[-1] - beam.t[-1]) < 0.05


@pytest.mark.slow
def test_spinning_disk_steady_state_against_the_full_solid():
    """The steel disk (meshes/disk_hex.msh, 9216 unknowns) at a steady 300 rad/s: not a beam, the
    stretch is the radial and hoop strain of the centrifugal load, which only the load responses
    carry (the lowest modes bend the disk out of plane).  With the basis at rest the reduced rim
    displacement is within 1e-4 of the full solid's (measured 3.3e-5: the load response's own
    nonlinear correction, of the order of the strain 5e-4, is not in the basis); with the basis
    about the steady state at that speed it holds ``u_s`` and is the full solid's to round-off."""
    scene = flexdyn.load_scene(EXAMPLES / "spinning_disk.toml", **{"motion.kind": "constant", "reduced.modes": 4})
    full = build_model(scene, "solid", build_motion(scene))
    rim = full.probe(static_equilibrium(full))[0]
    for speed, tolerance in ((0.0, 1e-4), (300.0, 1e-9)):
        spun = scene.replace(**{"reduced.speed": speed})
        reduced = build_model(spun, "reduced", build_motion(spun))
        assert reduced.ndof <= 30 and reduced.basis.kinds.count("mode") == scene.reduced.modes
        assert abs(reduced.probe(static_equilibrium(reduced))[0][0] / rim[0] - 1) < tolerance


def test_energy_scheme_keeps_the_jacobi_integral():
    """Example 3's beam turned outward at a constant 3 rad/s, released from 0.2 m: the energy scheme
    keeps the reduced Jacobi integral to the Newton tolerance over 6 s, where the trapezoidal rule
    does not."""
    scene = flexdyn.load_scene(EX3, overrides=["integrator.kind=energy", "body.root_radius=0",
                                               "body.pointing=outward", "motion.omega=3.0",
                                               "initial.amplitude=0.2", "solid.elements=4"])
    model = build_model(scene, "reduced", build_motion(scene))
    q0 = model.initial_displacement("cantilever", 0.2)
    v0 = np.zeros_like(q0)

    def drift(scheme):
        J = [model.jacobi_integral(q0, v0, 3.0)]
        for s in integrate(model, scheme, q0, v0, 0.0, 6.0, 0.05, 1e-12, stats=StepStats()):
            J.append(model.jacobi_integral(s.q, s.v, 3.0))
        assert len(J) == 121
        return np.abs(np.array(J) / J[0] - 1).max()

    assert drift(Scheme.energy()) < 1e-9  # measured 2.8e-13
    assert drift(Scheme.newmark()) > 1e-5  # the trapezoidal rule: measured 1.7e-3


# -- files and the command line ----------------------------------------------------------------


@pytest.fixture
def scene_copy(tmp_path):
    path = tmp_path / "ex3.toml"
    path.write_text(Path(EX3).read_text() + '\n[solid]\nelements = 4\nclamp = "sliding"\n'
                    "[reduced]\nmodes = 3\n")
    return path


def test_reduce_then_run_reuses_the_file(scene_copy, tmp_path, capsys):
    assert main(["reduce", str(scene_copy), "--quiet"]) == 0
    path = default_file(flexdyn.load_scene(scene_copy))
    assert path.is_file()
    out = tmp_path / "run"
    assert main(["run", str(scene_copy), "--model", "reduced", "--out", str(out), "--vtk", "--quiet",
                 "--set", "time.end=0.5"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    built = ReducedModel.from_scene(flexdyn.load_scene(scene_copy), build_motion(flexdyn.load_scene(scene_copy)))
    assert summary["dofs"] == built.ndof and summary["status"] == "ok"
    assert "does not match" not in summary["message"]
    assert (out / "history.csv").read_text().startswith("t,tip.u,tip.v,tip.w")
    vtu = sorted((out / "vtk").glob("*.vtu"))[-1].read_text()
    assert all(name in vtu for name in ("displacement", "cauchy_stress", "von_mises"))


def test_a_file_that_does_not_match(scene_copy, tmp_path):
    """The default file from another mesh is rebuilt with a message; given explicitly, exit 2."""
    other = tmp_path / "other.npz"
    assert main(["reduce", str(scene_copy), "--out", str(other), "--quiet", "--set", "solid.elements=5"]) == 0
    default_file(flexdyn.load_scene(scene_copy)).write_bytes(other.read_bytes())
    scene = flexdyn.load_scene(scene_copy)
    model = build_model(scene, "reduced", build_motion(scene))
    assert any("does not match this scene: its solid.elements differ" in w and "rebuilt" in w for w in model.warnings)
    with pytest.raises(SceneError, match="reduced.file.*does not match.*solid.elements"):
        build_model(scene.replace(f'reduced.file="{other}"'), "reduced", build_motion(scene))
    assert main(["run", str(scene_copy), "--model", "reduced", "--quiet", "--out", str(tmp_path / "o"),
                 "--set", f'reduced.file="{other}"']) == 2


def test_more_modes_than_the_mesh_has_is_exit_2(scene_copy, capsys):
    assert main(["reduce", str(scene_copy), "--modes", "100000", "--quiet"]) == 2
    assert "reduced.modes" in capsys.readouterr().err


def test_sparse_nnls_is_lawson_hanson():
    """Run to a zero tolerance, the early-stopped active set is scipy's NNLS solution."""
    from scipy.optimize import nnls

    rng = np.random.default_rng(3)
    G, b = rng.random((40, 25)), rng.random(40) - 0.2
    x, residual = sparse_nnls(G, b, 0.0)
    reference, norm = nnls(G, b)
    np.testing.assert_allclose(x, reference, atol=1e-10)
    assert residual == pytest.approx(norm / np.linalg.norm(b), rel=1e-9)


def test_ecsw_weighted_elements_reproduce_the_force():
    """ECSW on 40 elements with a small basis: fewer elements, the reduced force at a 3 % deflection
    within 10 times the training tolerance of the exact projection, and non-negative weights."""
    _, solid = solid_of(EX1, **{"solid.elements": 40, "solid.clamp": "sliding"})
    exact = ReducedModel.build(solid, 2, "loads")
    hyper = ReducedModel.build(solid, 2, "loads", quadrature="ecsw")
    assert hyper.hyper["elements"] < 40 and hyper.hyper["residual"] <= TOLERANCE
    rng = np.random.default_rng(4)
    for _ in range(3):
        eta = rng.standard_normal(exact.ndof)
        eta *= 0.03 * solid.size / exact.max_displacement(eta)
        f, f_ecsw = exact.elastic.force(eta)[0], hyper.elastic.force(eta)[0]
        assert np.linalg.norm(f_ecsw - f) < 10 * TOLERANCE * np.linalg.norm(f)


def test_a_saved_model_is_the_built_one(scene_copy, tmp_path):
    """Read back from its file, the model evaluates as the one built (basis, operators, tensors)."""
    path = tmp_path / "m.npz"
    assert main(["reduce", str(scene_copy), "--out", str(path), "--quiet"]) == 0
    scene = flexdyn.load_scene(scene_copy)
    built = build_model(scene, "reduced", build_motion(scene))
    loaded = build_model(scene.replace(f'reduced.file="{path}"'), "reduced", build_motion(scene))
    assert loaded.basis.kinds == built.basis.kinds
    # the recipe and ECSW choice kept; the solid not built for the model read from its file
    assert loaded.reduction == {**built.reduction, "file": str(path), "full_solid": "not built"}
    rng = np.random.default_rng(6)
    q, v, a = rng.standard_normal((3, built.ndof))
    for x, y in zip(built.evaluate(1.0, q, v, a, 0.2, 0.3, 1.0), loaded.evaluate(1.0, q, v, a, 0.2, 0.3, 1.0)):
        np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-12 * np.abs(x).max())


def test_a_spinning_basis_needs_a_spinning_motion(scene_copy, capsys):
    assert main(["reduce", str(scene_copy), "--quiet", "--set", "motion.kind=none", "--set", "reduced.speed=3"]) == 2
    assert "reduced.speed" in capsys.readouterr().err


def test_dead_loads_are_projected_as_the_solid_turns_them():
    """A dead load (loads.frame = "inertial"): the reduced applied forces at any attitude A are the
    projection Phi^T of the solid's nodal forces turned by A (SolidModel.applied_load), to round-off, and
    the basis holds the load's static responses along every body axis."""
    from scipy.spatial.transform import Rotation

    scene = flexdyn.load_scene(EX1, **{"solid.elements": 4, "loads.tip_force": [0.0, 1.0, 0.5],
                                       "loads.frame": "inertial", "reduced.speed": 0.0})  # K at rest, as x below
    model = ReducedModel.from_scene(scene, build_motion(scene))
    assert model.solid.dead_load is not None and not np.any(model.load)
    for A in Rotation.random(3, random_state=4).as_matrix():
        full = model.solid.evaluate_factors((np.zeros((3, 3)),) * 3 + (np.zeros(3),), *np.zeros((3, model.solid.ndof)),
                                            0, 0, 0, tangent=False, load=model.solid.applied_load(A))[0]
        np.testing.assert_allclose(model.applied_load(A), -model.Phi.T @ full, atol=1e-12)
        # the turned load lies in the basis: its M-orthogonal remainder is round-off
        x = np.linalg.solve(model.solid.evaluate(0.0, *np.zeros((3, model.solid.ndof)), 1.0, 0, 0)[1].toarray(), -full)
        M = model.solid.evaluate(0.0, *np.zeros((3, model.solid.ndof)), 0, 0, 1.0)[1]
        rest = x - model.Phi @ (model.Phi.T @ (M @ x))
        assert np.sqrt(rest @ (M @ rest)) < 1e-8 * np.sqrt(x @ (M @ x))


def test_a_saved_model_without_the_dead_load_does_not_match_a_scene_with_it():
    """The fingerprint holds the loads and their frame: a file of the unloaded scene is not reused for
    one with an inertial tip force (whose follower load is zero too); nor one of another mesh file (by its
    bytes, not its path), while the run's step does not count."""
    from flexdyn.models.reduced.store import fingerprint

    def loads(**overrides):
        part = fingerprint(flexdyn.load_scene(EX1, **{"solid.elements": 2, **overrides}))
        return part["loads.tip_force"], part["loads.frame"]

    dead = {"loads.tip_force": [0.0, 1.0, 0.0], "loads.frame": "inertial"}
    assert loads(**dead) != loads()
    assert loads(**{**dead, "loads.frame": "body"}) not in (loads(), loads(**dead))
    assert fingerprint(flexdyn.load_scene(EX1, **{"time.step": 0.1})) == fingerprint(flexdyn.load_scene(EX1))


def test_the_code_version_follows_what_the_builders_compute(tmp_path):
    """The version a saved model records changes with the code of basis.py, tensors.py and ecsw.py,
    and not with their docstrings or comments."""
    from flexdyn.models.reduced import store

    source = Path(store.__file__).parent
    for name in store.BUILDERS:
        (tmp_path / name).write_text((source / name).read_text())
    assert store.code_hash(tmp_path) == store.CODE
    basis = tmp_path / "basis.py"
    text = basis.read_text()
    basis.write_text(text.replace('"""The reduction basis of a solid', '"""The basis of a solid', 1)
                     .replace("DEFLATION = 1e-8", "DEFLATION = 1e-8  # a comment"))
    assert store.code_hash(tmp_path) == store.CODE
    basis.write_text(text.replace("DEFLATION = 1e-8", "DEFLATION = 2e-8"))
    assert store.code_hash(tmp_path) != store.CODE


def _rewrite(path, edit):
    """Rewrite the saved model at ``path`` with ``edit(meta, arrays)`` applied."""
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(str(arrays.pop("meta")))
    edit(meta, arrays)
    with open(path, "wb") as f:
        np.savez(f, **arrays, meta=np.array(json.dumps(meta)))


@pytest.mark.parametrize("edit, reason", [
    (lambda meta, arrays: meta.update(code="0123456789abcdef"), "another version of the reduction code"),
    (lambda meta, arrays: arrays["G"].flat.__setitem__(0, arrays["G"].flat[0] * (1 + 1e-9)), "arrays are not"),
    (lambda meta, arrays: meta.update(format=3), "format is 3"),
])
def test_a_stale_or_edited_file(scene_copy, tmp_path, edit, reason):
    """A file from another version of the code, or whose arrays were edited after it was written: the
    default file is rebuilt with a message saying why, an explicit reduced.file is exit 2."""
    assert main(["reduce", str(scene_copy), "--quiet"]) == 0
    scene = flexdyn.load_scene(scene_copy)
    path = default_file(scene)
    assert build_model(scene, "reduced", build_motion(scene)).file == str(path)  # as written, reused
    _rewrite(path, edit)
    model = build_model(scene, "reduced", build_motion(scene))
    assert model.file is None and any(reason in w and "rebuilt it in memory" in w for w in model.warnings)
    with pytest.raises(SceneError, match=reason) as error:
        build_model(scene.replace(f'reduced.file="{path}"'), "reduced", build_motion(scene))
    assert error.value.key == "reduced.file"
    assert main(["run", str(scene_copy), "--model", "reduced", "--quiet", "--out", str(tmp_path / "o"),
                 "--set", f'reduced.file="{path}"']) == 2


def test_a_damaged_file(scene_copy, tmp_path):
    """A byte of an array's data changed in place (as a damaged disk would), the file's layout and its zip
    directory untouched: the array's checksum names it, and an explicit reduced.file is exit 2."""
    from flexdyn.io import npz

    assert main(["reduce", str(scene_copy), "--quiet"]) == 0
    scene = flexdyn.load_scene(scene_copy)
    path = default_file(scene)
    G = np.array(npz.load(path)["G"])
    data = bytearray(path.read_bytes())
    start = data.find(G.tobytes())  # where G's data lies in the file
    assert start > 0 and start % npz.ALIGN == 0
    data[start + 3] ^= 0x10
    path.write_bytes(bytes(data))
    with pytest.raises(SceneError, match=r"its arrays are not those written \(G: the checksum"):
        build_model(scene.replace(f'reduced.file="{path}"'), "reduced", build_motion(scene))
    assert main(["run", str(scene_copy), "--model", "reduced", "--quiet", "--out", str(tmp_path / "o"),
                 "--set", f'reduced.file="{path}"']) == 2


def test_sparse_nnls_is_capped():
    """The iteration cap stops the active set where it is: feasible, at most that many elements, and
    the residual it reached returned (here far above the tolerance) for the caller to check."""
    rng = np.random.default_rng(5)
    G = rng.random((60, 40))
    b = G @ rng.random(40)
    x, residual = sparse_nnls(G, b, 1e-12, max_iterations=3)
    assert np.count_nonzero(x) <= 3 and np.all(x >= 0)
    assert residual == pytest.approx(np.linalg.norm(G @ x - b) / np.linalg.norm(b), rel=1e-12)
    assert residual > 1e-3


def test_ecsw_above_its_tolerance_warns_with_the_figure(monkeypatch, tmp_path):
    """An element selection that stops above its tolerance (here one asked for below round-off) is kept
    with a warning that gives the residual reached, in the run's summary with reduction.ecsw."""
    from flexdyn.models.reduced import model as reduced_model
    from flexdyn.models.reduced.ecsw import ecsw_kernel

    monkeypatch.setattr(reduced_model, "ecsw_kernel", lambda *args: ecsw_kernel(*args, tolerance=1e-30))
    scene = flexdyn.load_scene(EX1, **{"solid.elements": 6, "solid.clamp": "sliding", "reduced.modes": 2,
                                       "reduced.derivatives": "loads", "reduced.quadrature": "ecsw",
                                       "time.end": 0.04, "output.plot": False})
    result = flexdyn.run(scene, model="reduced", out=tmp_path / "run")
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    ecsw = summary["reduction"]["ecsw"]
    assert ecsw["tolerance"] == 1e-30 and ecsw["residual"] > ecsw["tolerance"]
    assert any(f"{ecsw['residual']:.3g}" in w and "ECSW" in w for w in summary["warnings"])
    assert result.status == "ok"


def test_the_default_file_is_in_the_user_cache(scene_copy, tmp_path, monkeypatch):
    """flexdyn reduce writes its default file in $XDG_CACHE_HOME/flexdyn, not beside the scene (a read-only
    folder here, as a shipped scene in site-packages may be), and run finds it there; two scenes of the
    same name in different folders get different files."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(cache))
    scene_copy.parent.chmod(0o555)
    try:
        assert main(["reduce", str(scene_copy), "--quiet"]) == 0
    finally:
        scene_copy.parent.chmod(0o755)
    path = default_file(flexdyn.load_scene(scene_copy))
    assert path.parent == cache / "flexdyn" and path.is_file() and not list(scene_copy.parent.glob("*.npz"))
    scene = flexdyn.load_scene(scene_copy)
    assert build_model(scene, "reduced", build_motion(scene)).file == str(path)
    twin = tmp_path / "twin" / scene_copy.name
    twin.parent.mkdir()
    twin.write_text(scene_copy.read_text())
    assert default_file(flexdyn.load_scene(twin)) != path
