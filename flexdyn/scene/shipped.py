"""The shipped example scenes, found by name from any folder.

``flexdyn run weng1992_ex1.toml`` and ``flexdyn.load_scene("weng1992_ex1.toml")`` read the path as
given when it names a file, and otherwise, for a bare file name, the scene of that name shipped with
flexdyn: ``flexdyn/examples`` in an installed wheel (with the meshes the scenes read in
``flexdyn/meshes``, so that their relative paths hold; ``setup.py`` copies both there), or the
source tree's ``examples/`` folder.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import SceneError

__all__ = ["shipped_folder", "shipped_names", "scene_path"]

_PACKAGE = Path(__file__).resolve().parents[1]


def shipped_folder() -> Path | None:
    """The folder of the shipped scenes: the installed package's, else the source tree's; None if neither."""
    for folder in (_PACKAGE / "examples", _PACKAGE.parent / "examples"):
        if folder.is_dir() and any(folder.glob("*.toml")):
            return folder
    return None


def shipped_names() -> list[str]:
    """File names of the shipped scenes, sorted."""
    folder = shipped_folder()
    return sorted(path.name for path in folder.glob("*.toml")) if folder is not None else []


def scene_path(path) -> str:
    """The file a scene argument names: ``path`` itself when it is a file, else the shipped scene of that name.

    Raises
    ------
    SceneError
        When ``path`` is no file and no shipped scene has that name; the message lists the shipped names.
    """
    given = os.fspath(path)
    if os.path.isfile(given) or os.path.dirname(given):
        return given
    folder = shipped_folder()
    if folder is not None and (folder / given).is_file():
        return str(folder / given)
    names = ", ".join(shipped_names()) or "none installed"
    raise SceneError(f"no such scene file, nor a shipped scene of that name (shipped: {names})", source=given)
