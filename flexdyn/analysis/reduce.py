"""``flexdyn reduce``: build a scene's reduced solid and save it (:mod:`flexdyn.models.reduced.store`)."""

import time

from ..errors import SceneError
from ..io.paths import output_file
from ..kinematics.scene_motion import build_motion
from ..models.reduced import ReducedModel
from ..models.reduced.store import build_reduced, default_file, save
from ..models.registry import build_model

__all__ = ["reduce"]


def reduce(scene, out=None, progress=None):
    """Build the reduced model of ``scene``'s solid and write it to ``out`` (default
    :func:`flexdyn.models.reduced.store.default_file`); ``progress(line)``, when given, takes a line
    after each long stage (the wall and processor seconds since the start, then what was done).

    Returns
    -------
    dict
        ``file``, ``coordinates`` (reduced), ``dofs`` (the solid's), ``kinds`` (count of each kind of
        basis vector), ``frequencies`` (rad/s, of the modes at the reference state) and ``wall_s``.
    """
    start, cpu = time.perf_counter(), time.process_time()
    say = (lambda message: progress(f"[{time.perf_counter() - start:7.1f} s, cpu {time.process_time() - cpu:7.1f} s] "
                                    f"{message}")) if progress else None
    out = output_file(out or default_file(scene), "out")  # before the basis is built, not after
    solid = build_model(scene, "solid", build_motion(scene))
    if say:
        say(f"the solid: {solid.ndof} free coordinates")
    try:
        model = build_reduced(ReducedModel, scene, solid, progress=say)
    except SceneError as exc:
        raise SceneError(exc.message, source=scene.source, key=exc.key) from exc
    if say:
        say(f"the reduced model: {model.ndof} coordinates, its tensors and inertia operators")
    path = save(model, scene, out)
    if say:
        say(f"wrote {path}")
    return {"file": str(path), "coordinates": model.ndof, "dofs": solid.ndof,
            "kinds": model.reduction["kinds"], "frequencies": model.basis.frequencies.tolist(),
            "wall_s": time.perf_counter() - start}
