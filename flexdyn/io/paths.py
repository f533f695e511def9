"""Output paths checked before any work: a folder or a file that the outputs can be written to.

A run, a sweep or a study writes its outputs at the end, or as it goes; an ``--out`` that names an
existing file, or a folder under a file or an unwritable folder, would fail only then, after the work
(a modes sweep computed in full and lost).  :func:`output_folder` and :func:`output_file` say so at
the start, as a :class:`flexdyn.errors.SceneError` naming the path and the reason.  They create
nothing.
"""

import os
from pathlib import Path

from ..errors import SceneError

__all__ = ["output_folder", "output_file"]


def output_folder(path, key="--out"):
    """``Path(path)`` when it is a writable folder, or a folder that can be made; else SceneError.

    Parameters
    ----------
    path : path
    key : str
        What the message names as the input (the flag or the argument).
    """
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise SceneError(f"{path} exists and is not a folder (give a folder for the outputs)", key=key)
        if not os.access(path, os.W_OK | os.X_OK):
            raise SceneError(f"{path} is a folder that is not writable", key=key)
        return path
    _creatable(path, key)
    return path


def output_file(path, key="--out"):
    """``Path(path)`` when a file can be written there (its folder made if need be); else SceneError."""
    path = Path(path)
    if path.is_dir():
        raise SceneError(f"{path} is a folder (give a file name)", key=key)
    if path.exists():
        if not os.access(path, os.W_OK):
            raise SceneError(f"{path} exists and is not writable", key=key)
        return path
    _creatable(path, key)
    return path


def _creatable(path, key):
    """SceneError unless the nearest existing ancestor of ``path`` is a writable folder."""
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise SceneError(f"cannot create {path}: {parent} is a file, not a folder", key=key)
    if not os.access(parent, os.W_OK | os.X_OK):
        raise SceneError(f"cannot create {path}: {parent} is not writable", key=key)
