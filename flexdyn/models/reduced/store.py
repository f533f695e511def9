"""Saved reduced models: ``flexdyn reduce`` writes one, ``--model reduced`` reuses it when it matches.

A file (numpy ``.npz``) holds the basis, the inertia operators, the elastic
tensors, the vibration frequencies, what each basis vector is, the scene it
came from (its path and resolved parameters) with a reference to its mesh,
and a fingerprint: hashes of the mesh (node positions, elements, quadrature),
the material, the supports, the applied loads and the basis recipe
(``reduced.modes``, ``derivatives``, ``speed``, ``quadrature``, the spin axis and whether
the base translates).  A file matches a scene when every hash agrees.

``reduced.file`` empty means the default file next to the scene
(:func:`default_file`): reused when it matches, rebuilt in memory with a
message when it does not.  A ``reduced.file`` given in the scene must exist and
match (else :class:`flexdyn.errors.SceneError`, exit 2).
"""

import hashlib
import json
from pathlib import Path

import numpy as np

from ...errors import SceneError
from ..solid import SolidModel
from .basis import Basis, translates
from .tensors import ElasticTensors

__all__ = ["fingerprint", "save", "load", "default_file", "reduced_from_scene", "build_reduced"]

FORMAT = 1  #: version of the file layout


def _hash(*arrays):
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return h.hexdigest()[:16]


def fingerprint(scene, solid):
    """What a saved model must share with the scene: part name -> hash."""
    r = scene.reduced
    kernel = solid.kernel
    recipe = json.dumps([r.modes, r.derivatives, r.speed, r.quadrature, list(solid.motion.axis), translates(solid)])
    return {
        "mesh": _hash(solid.X, kernel.nodes, kernel.w),
        "material": _hash([solid.density, *solid.lame], [scene.terms.strain == "linear"],
                          [type(kernel).__name__ == "SelectiveKernel"]),
        "supports": _hash(solid.field(np.ones(solid.ndof))),
        "loads": _hash(solid.load),
        "basis recipe": hashlib.sha256(recipe.encode()).hexdigest()[:16],
    }


def default_file(scene):
    """``<scene folder>/<scene stem>.reduced.npz``: where ``flexdyn reduce`` writes and ``run`` looks."""
    source = Path(str(scene.source))
    return Path(scene.base_dir) / f"{source.stem}.reduced.npz"


def save(model, scene, path):
    """Write ``model`` (a :class:`ReducedModel` built for ``scene``) to ``path`` (.npz)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = {"format": FORMAT, "scene": str(scene.source), "mesh": scene.solid.mesh or "generated beam mesh",
            "parameters": scene.to_dict(), "fingerprint": fingerprint(scene, model.solid),
            "kinds": model.basis.kinds, "recipe": model.recipe, "hyper": model.hyper}
    e = model.elastic
    with open(path, "wb") as f:
        np.savez(f, basis=model.Phi, frequencies=model.basis.frequencies, steady=model.basis.steady,
                 linear=e.linear, quadratic=e.quadratic, cubic=e.cubic, G=model.G, h=model.h, b=model.b,
                 load=model.load, meta=np.array(json.dumps(meta)))
    return path


def load(path):
    """``(meta, arrays)`` of a saved model; SceneError when it cannot be read."""
    try:
        with np.load(path) as data:
            arrays = {k: data[k] for k in data.files}
        meta = json.loads(str(arrays.pop("meta")))
    except (OSError, ValueError, KeyError) as exc:
        raise SceneError(f"cannot read the reduced model {path}: {exc}", key="reduced.file") from exc
    if meta.get("format") != FORMAT:
        raise SceneError(f"{path} is not a reduced model of format {FORMAT}", key="reduced.file")
    return meta, arrays


def _from_arrays(cls, solid, meta, arrays):
    elastic = ElasticTensors(arrays["linear"], arrays["quadratic"], arrays["cubic"])
    model = cls(solid, arrays["basis"], elastic, (arrays["G"], arrays["h"], arrays["b"], arrays["load"]))
    model.basis = Basis(arrays["basis"], arrays["frequencies"], meta["kinds"], arrays["steady"])
    model.recipe, model.hyper = meta.get("recipe"), meta.get("hyper")  # None in files written before they were kept
    return model


def build_reduced(cls, scene, solid, warnings=()):
    """A reduced model (of class ``cls``, :class:`~flexdyn.models.reduced.ReducedModel`) built anew from
    the full solid and the scene's ``[reduced]`` table."""
    r = scene.reduced
    return cls.build(solid, r.modes, r.derivatives, r.speed, warnings, r.quadrature)


def reduced_from_scene(cls, scene, motion, frame_terms=None):
    """The reduced model (of class ``cls``) of a scene: its saved file when it matches, else built (see
    the module docstring).  The class is passed in by :meth:`ReducedModel.from_scene`, so that this
    module does not import the model's; ``frame_terms`` as :meth:`SolidModel.from_scene`'s."""
    solid = SolidModel.from_scene(scene, motion, frame_terms)
    explicit = bool(scene.reduced.file)
    path = Path(scene.reduced.file) if explicit else default_file(scene)
    if not path.is_file():
        if explicit:
            raise SceneError(f"no such file: {path}", source=scene.source, key="reduced.file")
        return build_reduced(cls, scene, solid)
    meta, arrays = load(path)
    want, have = fingerprint(scene, solid), meta["fingerprint"]
    differ = [part for part in want if want[part] != have.get(part)]
    if not differ:
        model = _from_arrays(cls, solid, meta, arrays)
        model.file = str(path)
        return model
    message = (f"the reduced model {path} (from {meta['scene']}) does not match this scene: its "
               f"{', '.join(differ)} differ")
    if explicit:
        raise SceneError(message + "; rebuild it with flexdyn reduce, or clear reduced.file",
                         source=scene.source, key="reduced.file")
    return build_reduced(cls, scene, solid, [message + "; rebuilt it in memory (flexdyn reduce updates the file)"])
