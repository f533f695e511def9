"""Saved reduced models: ``flexdyn reduce`` writes one, ``--model reduced`` reuses it when it matches.

A file (numpy ``.npz``) holds the basis, the inertia operators, the elastic
tensors, the vibration frequencies, what each basis vector is, the scene it
came from (its path and resolved parameters) with a reference to its mesh,
and three checks:

* a fingerprint of what the model is of, made without building the solid (:func:`fingerprint`):
  the value of every scene key the reduced kind reads that changes what the file holds (the mesh
  file and any other file a key names by the hash of its bytes, not its path), and the version of
  the solid's code (:data:`SOLID_BUILDERS`);
* the version of the code that built it: :data:`FORMAT` (the file layout) and
  :data:`CODE`, a hash of the code of :data:`BUILDERS` (their syntax trees without
  docstrings, so that an edited comment does not count and any change of what they
  compute does; each file's hash kept in the user's cache by the hash of its bytes, so
  that a run parses none of them);
* each array's checksum (the CRC-32 of its data), type and shape (:func:`changed`), so that an
  edited or damaged file is not read as the one written.

Its arrays are aligned in the file and mapped, not read (:mod:`flexdyn.io.npz`): a run reads of them
only what it uses, besides the checksums' one pass over the bytes (on two threads).

A file is reused when all three agree with the scene and the code.  It also holds what a run's
outputs read of the full solid (:data:`SAVED_FACTS`, :class:`~flexdyn.models.reduced.model.Expansion`,
the recovery: :func:`_saved_recovery`, dense on a small mesh, on a large one the moments of the patch
solves and the recovered strain): a run from it builds the solid only when an output needs more
(:class:`SavedSolid`; ``summary.json`` names what, ``reduction.full_solid``), and on a large mesh
solves no global system for the peak stress.
``reduced.file`` empty means the default file in the user's cache
(:func:`default_file`): reused when it matches, rebuilt in memory with a
message saying why when it does not (or cannot be read).  A ``reduced.file``
given in the scene must exist and match (else
:class:`flexdyn.errors.SceneError`, exit 2).
"""

import ast
import hashlib
import json
import os
import zipfile
from fnmatch import fnmatchcase
from functools import lru_cache
from pathlib import Path

import numpy as np

from ...errors import SceneError
from ...io import npz
from ...scene.ledger import KINDS
from ...scene.paths import FILES
from ...scene.schema import PLAIN
from ..solid.frame_factors import FrameFactors
from .basis import Basis, FrameAxes, translates
from .ecsw import ecsw_warnings
from .estimate import LARGEST, RunEstimate, chooser, excitation, scene_speed
from .probe_rows import ProbeRows
from .expansion import Expansion
from .recovery import LocalRows, RecoveredStrain
from .tensors import ElasticTensors

__all__ = ["fingerprint", "save", "load", "default_file", "reduced_from_scene", "build_reduced", "changed",
           "code_hash", "cache_folder", "SavedSolid", "FORMAT", "CODE"]

#: version of the file layout (4: the fingerprint of the scene's inputs, the outputs' arrays; 5: the outputs' arrays
#: on every mesh, and on a large one the recovery's moments and the recovered strain, :func:`_saved_recovery`;
#: 6: the arrays' data aligned, to be mapped (:mod:`flexdyn.io.npz`), and each array's checksum, type and shape)
FORMAT = 6
#: The modules whose code builds the basis and the projection (:func:`code_hash`).
BUILDERS = ("basis.py", "tensors.py", "ecsw.py", "estimate.py", "model.py", "expansion.py")
#: The modules of :mod:`flexdyn.models.solid` whose code makes what the projection is of (its mass, elasticity,
#: mesh and supports): their version is part of the :func:`fingerprint`.
SOLID_BUILDERS = ("model.py", "elasticity.py", "mesh.py", "supports.py", "assembly.py")
#: Keys the reduced kind reads that do not change what a saved model holds: the run's step, integrator,
#: solver, limits, outputs, initial state and damping (applied to the reduced model after it is read); the run's
#: length counts by what it changes of the basis (:func:`_recipe`: the speed, the frame's axes, the excitation).
RUN_ONLY = ("title", "time.step", "time.adaptive", "time.tolerance", "time.end", "integrator.*", "solver.*", "limits.*",
            "output.*", "study.*", "static.*", "initial.*", "damping.*", "reduced.file")


def _tree_hash(text):
    """The hash of a module's syntax tree with the docstrings removed (comments are not in the tree)."""
    tree = ast.parse(text)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return hashlib.sha256(ast.dump(tree).encode()).hexdigest()


def code_hash(folder=Path(__file__).parent, names=BUILDERS):
    """A hash of the code of the modules ``names`` in ``folder`` (this package's): their syntax trees
    with the docstrings removed (comments are not in the tree), so that only a change of what they
    compute changes it.  Parsing costs about 30 ms a module, so each module's tree hash is kept in the
    user's cache (``code.json`` in :func:`cache_folder`) under the hash of its bytes: a module is parsed
    once per edit, not once per run."""
    texts = [(Path(folder) / name).read_bytes() for name in names]
    keys = [hashlib.sha256(t).hexdigest() for t in texts]
    memo_file = cache_folder() / "code.json"
    try:
        memo = json.loads(memo_file.read_text())
    except (OSError, ValueError):
        memo = {}
    missing = {k: _tree_hash(t.decode()) for k, t in zip(keys, texts) if k not in memo}
    if missing:
        memo.update(missing)
        try:  # a cache that cannot be written only costs the parse next time
            memo_file.parent.mkdir(parents=True, exist_ok=True)
            partial = memo_file.with_suffix(f".{os.getpid()}.tmp")
            partial.write_text(json.dumps(memo))
            os.replace(partial, memo_file)
        except OSError:
            pass
    return hashlib.sha256("".join(memo[k] for k in keys).encode()).hexdigest()[:16]


def __getattr__(name):
    """:data:`CODE`, the version of the code that builds a saved model (:func:`code_hash`), made at its
    first use (a run that reads no saved model does not hash the code)."""
    if name == "CODE":
        return _code()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@lru_cache(maxsize=1)
def _code():
    return code_hash()


@lru_cache(maxsize=1)
def _solid_code():
    return code_hash(Path(__file__).parents[1] / "solid", SOLID_BUILDERS)


def _end(scene):
    """The run's length (s), None for a scene without one (the modes)."""
    return getattr(scene.time, "end", None)


def speed(scene, solid):
    """The speed of the reference state: ``reduced.speed``, or the scene's own
    (:func:`flexdyn.models.reduced.estimate.scene_speed`) when not given."""
    given = scene.reduced.speed
    return float(given) if given is not None else scene_speed(solid.motion, _end(scene), solid.terms)


def _file_hash(path):
    """The hash of a file's bytes, or None when it cannot be read (its reader reports that)."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
    except OSError:
        return None


def _recipe(scene, solid):
    """The basis's recipe as the scene and the run's length give it: ``reduced.modes`` (or the tolerance and
    the excitation that choose them), ``derivatives``, the speed, ``quadrature``, the frame's axes and
    whether the base translates; ``solid`` a :class:`~flexdyn.models.solid.SolidModel` or :class:`SavedSolid`
    (its motion, terms, gravity and dead load)."""
    r = scene.reduced
    axes = FrameAxes.of(solid.motion, _end(scene)).describe()
    modes = r.modes or ["chosen", r.tolerance, excitation(solid, _end(scene))]
    return json.loads(json.dumps([modes, r.derivatives, speed(scene, solid), r.quadrature, axes, translates(solid)]))


@lru_cache(maxsize=1)
def _fingerprint_keys():
    """The keys of :func:`fingerprint`: those the reduced kind reads, but :data:`RUN_ONLY`."""
    kind = KINDS["reduced"]
    return tuple(key for key in PLAIN if kind.reads_key(key) and not any(fnmatchcase(key, p) for p in RUN_ONLY))


def fingerprint(scene):
    """What a saved model must share with the scene, without building the solid: key -> value of every
    key the reduced kind reads (:data:`flexdyn.scene.ledger.KINDS`) but the :data:`RUN_ONLY` ones, a
    key naming a file (:data:`flexdyn.scene.paths.FILES`: the mesh, a motion table) by the hash of the
    file's bytes, the probes, and ``solid code``: the version of :data:`SOLID_BUILDERS`."""
    out = {}
    for key in _fingerprint_keys():
        value = scene.value(key)
        out[key] = {"file bytes": _file_hash(value)} if key in FILES and value else value
    out["probes"] = scene.to_dict()["probes"]
    out["solid code"] = _solid_code()
    return json.loads(json.dumps(out))  # as a file holds it: lists, not tuples


def cache_folder():
    """The user's cache folder of flexdyn: ``$XDG_CACHE_HOME/flexdyn``, else ``%LOCALAPPDATA%\\flexdyn\\cache``
    on Windows, else ``~/.cache/flexdyn`` (the XDG base directory rule, as platformdirs has it on Linux)."""
    if os.environ.get("XDG_CACHE_HOME"):
        return Path(os.environ["XDG_CACHE_HOME"]) / "flexdyn"
    if os.name == "nt" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"]) / "flexdyn" / "cache"
    return Path.home() / ".cache" / "flexdyn"


def default_file(scene):
    """``<cache>/<scene stem>-<hash of the scene's absolute path>.reduced.npz`` (:func:`cache_folder`): where
    ``flexdyn reduce`` writes and ``run`` looks.  In the user's cache, not beside the scene: a scene may sit
    where the user cannot or should not write (a shipped example in site-packages, a shared folder); the
    path's hash keeps the files of two scenes of the same name apart."""
    source = Path(str(scene.source))
    key = hashlib.sha256(str(source.resolve()).encode()).hexdigest()[:12]
    return cache_folder() / f"{source.stem}-{key}.reduced.npz"


def _arrays(model):
    """The arrays a file holds, by name."""
    e = model.elastic
    return {"basis": model.Phi, "frequencies": model.basis.frequencies, "steady": model.basis.steady,
            "linear": e.linear, "quadratic": e.quadratic, "cubic": e.cubic, "G": model.G, "h": model.h,
            "b": model.b, "load": model.load}


def _layout(array):
    """``[dtype, shape]`` of an array, as a file's ``meta`` records it beside its data's checksum."""
    array = np.asarray(array)
    return [array.dtype.str, list(array.shape)]


def changed(meta, arrays):
    """The names of the arrays read from a file (:func:`load`) that are not those written: their data's
    CRC-32 (:func:`flexdyn.io.npz.checksums`, every byte read), type or shape differs from what ``meta``
    records, or one is missing or added."""
    written = meta.get("arrays") or {}
    now = {name: [crc, *_layout(arrays[name])] for name, crc in npz.checksums(arrays).items()}
    return sorted(name for name in set(written) | set(now) if written.get(name) != now.get(name))


def save(model, scene, path):
    """Write ``model`` (a :class:`ReducedModel` built for ``scene``) to ``path`` (.npz)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {**_arrays(model), **_saved_outputs(model)}
    meta = {"format": FORMAT, "code": _code(), "scene": str(scene.source),
            "mesh": scene.solid.mesh or "generated beam mesh", "parameters": scene.to_dict(),
            "fingerprint": {**fingerprint(scene), "basis recipe": _recipe(scene, model.solid)},
            "kinds": model.basis.kinds, "recipe": model.recipe, "hyper": model.hyper,
            "next_frequency": model.basis.next_frequency, "solid": _solid_facts(model)}
    part = path.with_name(path.name + ".part")  # written aside, then renamed: an interrupted save leaves no
    with npz.Writer(part) as out:               # half file, and a run reading the old one keeps it
        meta["arrays"] = {name: [out.add(name, value), *_layout(value)] for name, value in arrays.items()}
        out.add("meta", np.array(json.dumps(meta)))
    os.replace(part, path)
    return path


def load(path):
    """``(meta, arrays)`` of a saved model, its arrays mapped from the file (:func:`flexdyn.io.npz.load`, read
    only); SceneError when it cannot be read."""
    try:
        arrays = npz.load(path)
        meta = json.loads(str(arrays.pop("meta")))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        raise SceneError(f"cannot read the reduced model {path}: {exc}", key="reduced.file") from exc
    return meta, arrays


def stale(meta, arrays):
    """Why a file read by :func:`load` cannot be used whatever the scene (empty when it can): another
    layout, another version of the code that builds the basis and the projection, or arrays that are
    not those written (:func:`changed`, checked last: it reads every byte)."""
    if meta.get("format") != FORMAT:
        return [f"its format is {meta.get('format')}, this version reads {FORMAT}"]
    if meta.get("code") != _code():
        return [f"it was built by another version of the reduction code ({', '.join(BUILDERS)}: "
                f"{meta.get('code')}, this version's is {_code()})"]
    edited = changed(meta, arrays)
    if edited:
        return [f"its arrays are not those written ({', '.join(edited)}: the checksum, type or shape recorded when it "
                f"was written differs, or the array is missing or added: the file was edited or damaged)"]
    return []


#: The solid's facts a run reads that a file holds (:func:`_solid_facts`, :class:`SavedSolid`), besides the
#: arrays of :func:`_saved_outputs`.
SAVED_FACTS = ("terms", "probe_names", "strain", "lame", "gravity", "warnings", "nodes", "ndof")


def _saved_outputs(model):
    """The arrays of the outputs (the model's :class:`~flexdyn.models.reduced.model.Expansion`, the node
    positions, the quadrature points, the recovery (:func:`_saved_recovery`) and the dead load), by name."""
    stress, solid = model._stress, model.solid
    out = {} if solid.dead_load is None else {"solid_dead_load": solid.dead_load}  # the recipe's check reads it
    if solid.probe_names and solid.ndof <= LARGEST:  # the error estimate's rows
        out.update({f"estimate_{name}": value for name, value in ProbeRows.of(model).arrays.items()})
    out.update({f"expansion_{name}": value for name, value in model.expansion._asdict().items()})
    out.update(solid_X=solid.X, solid_points=stress.positions[solid.nodes:], **_saved_recovery(model))
    return out


def _saved_recovery(model):
    """The recovery's arrays: the dense ``P`` when the model keeps it (``solid_recovery``), else (a large mesh)
    what a run's peak stress reads instead of the solid's factorization
    (:mod:`flexdyn.models.reduced.recovery`): ``recovery_moments`` and ``recovery_connectivity``
    (:class:`LocalRows`), ``recovered_strain_linear`` and ``recovered_strain_quadratic`` (float32,
    :class:`RecoveredStrain`, made here with one factorization of the scalar mass)."""
    stress, solid = model._stress, model.solid
    if stress.recovery is not None:
        return {"solid_recovery": stress.recovery}
    strain = stress.recovered_strain or RecoveredStrain.of(solid, model.expansion.gradients)
    return {"recovery_moments": solid.recovery_moments(), "recovery_connectivity": solid._elastic.nodes,
            "recovered_strain_linear": strain.linear, "recovered_strain_quadratic": strain.quadratic}


def _solid_facts(model):
    """The plain facts of :data:`SAVED_FACTS` of the model's solid (for ``meta``)."""
    solid = model.solid
    facts = {name: getattr(solid, name) for name in SAVED_FACTS}
    facts.update(terms=list(facts["terms"]), lame=[float(x) for x in facts["lame"]], gravity=solid.gravity.tolist(),
                 nodes=int(facts["nodes"]), ndof=int(facts["ndof"]))
    return facts


class SavedSolid(FrameFactors):
    """The full solid (:class:`~flexdyn.models.solid.SolidModel`) of a model read from its file, as a run reads it.

    It answers from the file what a run's outputs read of the solid (:data:`SAVED_FACTS` and the arrays of
    :func:`_saved_outputs`: the node positions, the quadrature points, the dense recovery's rows, the dead
    load) and the frame factors (the solid's own methods, which read the terms and gravity only); anything
    else builds the solid (``build()``, once) and is read from it.  :attr:`built_for` names what first
    needed it (None while it is not built), :attr:`full_solid` says so for ``summary.json``'s
    ``reduction.full_solid``.

    Parameters
    ----------
    meta, arrays : dict
        The file's (:func:`load`).
    motion : flexdyn.kinematics.motion.RigidMotion
        The run's motion.
    build : callable
        ``build()`` -> the :class:`~flexdyn.models.solid.SolidModel`.
    """

    def __init__(self, meta, arrays, motion, build):
        self.__dict__.update(meta["solid"], _built=None, _build=build, built_for=None, motion=motion)
        self.terms, self.lame, self.gravity = tuple(self.terms), tuple(self.lame), np.asarray(self.gravity)
        self._on = set(self.terms)
        self.dead_load = arrays.get("solid_dead_load")
        self.X, self._qp_positions = arrays["solid_X"], arrays["solid_points"]
        if "solid_recovery" in arrays:  # the dense recovery
            self.recovery_rows = self._saved_rows
            self._recovery = arrays["solid_recovery"]
        else:  # a large mesh: rows by patch solves
            self.recovery_rows = LocalRows(arrays["recovery_moments"], arrays["recovery_connectivity"], self.nodes).rows

    def _saved_rows(self, nodes):
        """The rows ``nodes`` of the solid's dense recovery (:meth:`SolidModel.recovery_rows`)."""
        return np.ascontiguousarray(self._recovery[np.asarray(nodes, dtype=int)])

    def __getattr__(self, name):  # only for what the file does not hold
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.solid(name), name)

    @property
    def full_solid(self):
        """``"not built"``, or ``"built, first for SolidModel.<what>"`` (``reduction.full_solid``)."""
        return "not built" if self.built_for is None else f"built, first for SolidModel.{self.built_for}"

    def solid(self, what):
        """The full solid, built at the first call (``what`` needed it: :attr:`built_for`)."""
        if self._built is None:
            self.built_for = what
            self._built = self._build()
        return self._built


def _from_arrays(cls, solid, meta, arrays):
    elastic = ElasticTensors(arrays["linear"], arrays["quadratic"], arrays["cubic"])
    expansion = Expansion(*(arrays[f"expansion_{name}"] for name in Expansion._fields))
    model = cls(solid, arrays["basis"], elastic, (arrays["G"], arrays["h"], arrays["b"], arrays["load"]),
                warnings=ecsw_warnings(meta["hyper"]), expansion=expansion)
    if "recovered_strain_linear" in arrays:
        model._stress.use_recovered_strain(RecoveredStrain(arrays["recovered_strain_linear"],
                                                           arrays["recovered_strain_quadratic"], meta["solid"]["lame"][1]))
    model.basis = Basis(arrays["basis"], arrays["frequencies"], meta["kinds"], arrays["steady"], meta["next_frequency"])
    model.recipe, model.hyper = meta["recipe"], meta["hyper"]
    return model


def build_reduced(cls, scene, solid, warnings=(), progress=None):
    """A reduced model (of class ``cls``, :class:`~flexdyn.models.reduced.ReducedModel`) built anew from
    the full solid and the scene's ``[reduced]`` table, its basis answering the directions the frame's
    rotation takes over ``[0, time.end]`` (:meth:`FrameAxes.of`); ``progress(message)`` after each long stage."""
    r = scene.reduced
    modes = r.modes or chooser(excitation(solid, _end(scene)), r.tolerance, r.derivatives)
    return cls.build(solid, modes, r.derivatives, speed(scene, solid), warnings, r.quadrature,
                     FrameAxes.of(solid.motion, _end(scene)), r.solver, progress)


def with_estimate(model, scene, rows=None):
    """``model`` with the a-posteriori estimate of its run (:class:`flexdyn.models.reduced.estimate.RunEstimate`)
    in ``model.estimate``, for ``reduced.tolerance`` and the full solid's damping (``damping.alpha``,
    ``damping.beta``); ``rows``: its :class:`~flexdyn.models.reduced.probe_rows.ProbeRows`, a saved model's."""
    damping = (float(scene.damping.alpha), float(scene.damping.beta))
    model.estimate = RunEstimate(model, excitation(model.solid, _end(scene)), scene.reduced.tolerance, damping, rows)
    return model


def reduced_from_scene(cls, scene, motion, frame_terms=None):
    """The reduced model (of class ``cls``) of a scene: its saved file when it matches, else built (see
    the module docstring), with its error estimate (:func:`with_estimate`).  The class is passed in by
    :meth:`ReducedModel.from_scene`, so that this module does not import the model's; ``frame_terms`` as
    :meth:`SolidModel.from_scene`'s.  A file that holds the outputs' arrays (:func:`_saved_outputs`) gives
    a :class:`SavedSolid` on a plain run (a system's body, ``frame_terms`` given, builds its solid)."""
    def build():
        from ..solid import SolidModel

        return SolidModel.from_scene(scene, motion, frame_terms)

    model, arrays = _saved_or_built(cls, scene, motion, build, frame_terms is None)
    rows = ProbeRows({name: arrays[f"estimate_{name}"] for name in ProbeRows.NAMES}) \
        if "estimate_G" in arrays else None
    return with_estimate(model, scene, rows)


def _saved_or_built(cls, scene, motion, build, plain):
    """``(model, arrays)``: the model read from its file and the file's arrays, or built (``build()`` the
    solid) and no arrays; ``plain``: a plain run's, which a :class:`SavedSolid` serves."""
    explicit = bool(scene.reduced.file)
    path = Path(scene.reduced.file) if explicit else default_file(scene)
    if not path.is_file():
        if explicit:
            raise SceneError(f"no such file: {path}", source=scene.source, key="reduced.file")
        return build_reduced(cls, scene, build()), {}
    try:
        meta, arrays = load(path)
    except SceneError as exc:
        if explicit:
            raise SceneError(exc.message, source=scene.source, key="reduced.file") from exc
        return build_reduced(cls, scene, build(), [exc.message + "; rebuilt it in memory (flexdyn reduce updates "
                                                                 "the file)"]), {}
    reasons, solid = stale(meta, arrays), None
    if not reasons:
        want, have = fingerprint(scene), dict(meta["fingerprint"])
        recipe = have.pop("basis recipe", None)
        differ = [key for key in sorted(set(want) | set(have)) if want.get(key) != have.get(key)]
        if not differ:  # the run's length by what it changes of the basis
            solid = SavedSolid(meta, arrays, motion, build) if plain else build()
            differ = [] if _recipe(scene, solid) == recipe else ["basis recipe (the speed, the frame's axes or "
                                                                 "the excitation over time.end)"]
        if differ:
            reasons = [f"it does not match this scene: its {', '.join(differ)} differ"]
    if not reasons:
        model = _from_arrays(cls, solid, meta, arrays)
        model.file = str(path)
        return model, arrays
    message = f"the reduced model {path} (from {meta.get('scene')}) cannot be used: {'; '.join(reasons)}"
    if explicit:
        raise SceneError(message + "; rebuild it with flexdyn reduce, or clear reduced.file",
                         source=scene.source, key="reduced.file")
    rebuilt = message + "; rebuilt it in memory (flexdyn reduce updates the file)"
    return build_reduced(cls, scene, build(), [rebuilt]), {}
