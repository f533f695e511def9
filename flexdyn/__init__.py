"""flexdyn: elastic bodies in large, non-steady rigid motion (Weng & Greenwood 1992).

The Python API mirrors the command line::

    import flexdyn
    scene = flexdyn.load_scene("examples/weng1992_ex1.toml", overrides=["time.end=10"])
    result = flexdyn.run(scene, model="beam", out="out/ex1")
    result.t, result.probes["tip"], result.summary["status"]
    sweep = flexdyn.modes(scene, model="beam", omegas="0:6:16", count=4, out="out/ex1-modes")
    rest = flexdyn.static(scene, model="solid", out="out/ex1-static")  # -> StaticResult
    sweep.omegas, sweep.frequencies, sweep.critical["critical_omega"]
    both = flexdyn.compare(scene, out="out/ex1-compare")            # -> CompareResult
    ladder = flexdyn.study(scene, model="beam", out="out/ex1-study")  # -> StudyResult
    suite = flexdyn.stress(quick=True, out="out/stress")            # -> StressResult

Each result prints as a few lines (status and key figures) and draws itself: ``result.plot()``
returns a matplotlib Figure (no pyplot, no backend switch: a notebook shows it as it is).
"""

from .errors import FlexdynError, SceneError, SolverError
from .scene.scene import load_scene, scene_from_dict
from .analysis.compare import CompareResult, compare
from .analysis.modes import ModesResult, modes
from .analysis.simulate import Result, run
from .analysis.static import StaticResult, static
from .analysis.stress import StressResult, stress
from .analysis.study import StudyResult, study

__version__ = "0.1.0"

__all__ = ["load_scene", "scene_from_dict", "run", "Result", "static", "StaticResult", "modes", "ModesResult",
           "compare", "CompareResult", "study", "StudyResult", "stress", "StressResult", "FlexdynError", "SceneError",
           "SolverError"]
