"""Saved reduced models: ``flexdyn reduce`` writes one, ``--model reduced`` reuses it when it matches.

A file (numpy ``.npz``) holds the basis, the inertia operators, the elastic
tensors, the vibration frequencies, what each basis vector is, the scene it
came from (its path and resolved parameters) with a reference to its mesh,
and three checks:

* a fingerprint of what the model is of: hashes of the mesh (node positions,
  elements, quadrature), the material, the supports, the applied loads (follower and dead) and the
  basis recipe (``reduced.modes``, ``derivatives``, ``speed``, ``quadrature``, the
  directions of the frame's rotation it answers and whether the base translates);
* the version of the code that built it: :data:`FORMAT` (the file layout) and
  :data:`CODE`, a hash of the code of ``basis.py``, ``tensors.py`` and
  ``ecsw.py`` (their syntax trees without docstrings, so that an edited comment
  does not count and any change of what they compute does);
* a hash of its arrays (:func:`array_hash`), so that an edited file is not read
  as the one written.

A file is reused when all three agree with the scene and the code.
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
from pathlib import Path

import numpy as np

from ...errors import SceneError
from ..solid import SolidModel
from .basis import Basis, FrameAxes, translates
from .ecsw import ecsw_warnings
from .estimate import RunEstimate, chooser, excitation, scene_speed
from .tensors import ElasticTensors

__all__ = ["fingerprint", "save", "load", "default_file", "reduced_from_scene", "build_reduced", "array_hash",
           "code_hash", "cache_folder", "FORMAT", "CODE"]

FORMAT = 3  #: version of the file layout (3: the first mode left out, for the error estimate)
#: The modules whose code builds the basis and the projection (:func:`code_hash`).
BUILDERS = ("basis.py", "tensors.py", "ecsw.py")


def code_hash(folder=Path(__file__).parent, names=BUILDERS):
    """A hash of the code of the modules ``names`` in ``folder`` (this package's): their syntax trees
    with the docstrings removed (comments are not in the tree), so that only a change of what they
    compute changes it."""
    h = hashlib.sha256()
    for name in names:
        tree = ast.parse((Path(folder) / name).read_text())
        for node in ast.walk(tree):
            body = getattr(node, "body", None)
            if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                    and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)):
                node.body = body[1:] or [ast.Pass()]
        h.update(ast.dump(tree).encode())
    return h.hexdigest()[:16]


CODE = code_hash()  #: the version of the code that builds a saved model (:func:`code_hash`)


def _hash(*arrays):
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return h.hexdigest()[:16]


def _end(scene):
    """The run's length (s), None for a scene without one (the modes)."""
    return getattr(scene.time, "end", None)


def speed(scene, solid):
    """The speed of the reference state: ``reduced.speed``, or the scene's own
    (:func:`flexdyn.models.reduced.estimate.scene_speed`) when not given."""
    given = scene.reduced.speed
    return float(given) if given is not None else scene_speed(solid.motion, _end(scene), solid.terms)


def fingerprint(scene, solid):
    """What a saved model must share with the scene: part name -> hash."""
    r = scene.reduced
    kernel = solid.kernel
    axes = FrameAxes.of(solid.motion, _end(scene)).describe()
    modes = r.modes or ["chosen", r.tolerance, excitation(solid, _end(scene))]
    recipe = json.dumps([modes, r.derivatives, speed(scene, solid), r.quadrature, axes, translates(solid)])
    return {
        "mesh": _hash(solid.X, kernel.nodes, kernel.w),
        "material": _hash([solid.density, *solid.lame], [scene.terms.strain == "linear"],
                          [type(kernel).__name__ == "SelectiveKernel"]),
        "supports": _hash(solid.field(np.ones(solid.ndof))),
        "loads": _hash(solid.load, *(() if solid.dead_load is None else (solid.dead_load,))),
        "basis recipe": hashlib.sha256(recipe.encode()).hexdigest()[:16],
    }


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


def array_hash(arrays):
    """A hash of the arrays (name -> array) of a saved model: names, shapes and values."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(np.asarray(arrays[name], dtype=float))
        h.update(f"{name}{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()[:16]


def save(model, scene, path):
    """Write ``model`` (a :class:`ReducedModel` built for ``scene``) to ``path`` (.npz)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = _arrays(model)
    meta = {"format": FORMAT, "code": CODE, "arrays": array_hash(arrays), "scene": str(scene.source),
            "mesh": scene.solid.mesh or "generated beam mesh", "parameters": scene.to_dict(),
            "fingerprint": fingerprint(scene, model.solid), "kinds": model.basis.kinds, "recipe": model.recipe,
            "hyper": model.hyper, "next_frequency": model.basis.next_frequency}
    with open(path, "wb") as f:
        np.savez(f, **arrays, meta=np.array(json.dumps(meta)))
    return path


def load(path):
    """``(meta, arrays)`` of a saved model; SceneError when it cannot be read."""
    try:
        with np.load(path) as data:
            arrays = {k: data[k] for k in data.files}
        meta = json.loads(str(arrays.pop("meta")))
    except (OSError, ValueError, KeyError, EOFError) as exc:
        raise SceneError(f"cannot read the reduced model {path}: {exc}", key="reduced.file") from exc
    return meta, arrays


def stale(meta, arrays):
    """Why a file read by :func:`load` cannot be used whatever the scene (empty when it can): another
    layout, another version of the code that builds the basis and the projection, or arrays that are
    not those written."""
    if meta.get("format") != FORMAT:
        return [f"its format is {meta.get('format')}, this version reads {FORMAT}"]
    reasons = []
    if meta.get("code") != CODE:
        reasons.append(f"it was built by another version of the reduction code ({', '.join(BUILDERS)}: "
                       f"{meta.get('code')}, this version's is {CODE})")
    if meta.get("arrays") != array_hash(arrays):
        reasons.append("its arrays are not those written (their hash differs: the file was edited or damaged)")
    return reasons


def _from_arrays(cls, solid, meta, arrays):
    elastic = ElasticTensors(arrays["linear"], arrays["quadratic"], arrays["cubic"])
    model = cls(solid, arrays["basis"], elastic, (arrays["G"], arrays["h"], arrays["b"], arrays["load"]),
                warnings=ecsw_warnings(meta["hyper"]))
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


def with_estimate(model, scene):
    """``model`` with the a-posteriori estimate of its run (:class:`flexdyn.models.reduced.estimate.RunEstimate`)
    in ``model.estimate``, for ``reduced.tolerance``."""
    model.estimate = RunEstimate(model, excitation(model.solid, _end(scene)), scene.reduced.tolerance)
    return model


def reduced_from_scene(cls, scene, motion, frame_terms=None):
    """The reduced model (of class ``cls``) of a scene: its saved file when it matches, else built (see
    the module docstring), with its error estimate (:func:`with_estimate`).  The class is passed in by
    :meth:`ReducedModel.from_scene`, so that this module does not import the model's; ``frame_terms`` as
    :meth:`SolidModel.from_scene`'s."""
    return with_estimate(_saved_or_built(cls, scene, SolidModel.from_scene(scene, motion, frame_terms)), scene)


def _saved_or_built(cls, scene, solid):
    explicit = bool(scene.reduced.file)
    path = Path(scene.reduced.file) if explicit else default_file(scene)
    if not path.is_file():
        if explicit:
            raise SceneError(f"no such file: {path}", source=scene.source, key="reduced.file")
        return build_reduced(cls, scene, solid)
    try:
        meta, arrays = load(path)
    except SceneError as exc:
        if explicit:
            raise SceneError(exc.message, source=scene.source, key="reduced.file") from exc
        return build_reduced(cls, scene, solid, [exc.message + "; rebuilt it in memory (flexdyn reduce updates "
                                                               "the file)"])
    reasons = stale(meta, arrays)
    if not reasons:
        want, have = fingerprint(scene, solid), meta["fingerprint"]
        differ = [part for part in want if want[part] != have.get(part)]
        if differ:
            reasons = [f"it does not match this scene: its {', '.join(differ)} differ"]
    if not reasons:
        model = _from_arrays(cls, solid, meta, arrays)
        model.file = str(path)
        return model
    message = f"the reduced model {path} (from {meta.get('scene')}) cannot be used: {'; '.join(reasons)}"
    if explicit:
        raise SceneError(message + "; rebuild it with flexdyn reduce, or clear reduced.file",
                         source=scene.source, key="reduced.file")
    return build_reduced(cls, scene, solid, [message + "; rebuilt it in memory (flexdyn reduce updates the file)"])
