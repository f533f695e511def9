"""Files named in a scene: resolved against the scene file's folder, checked where a run needs them."""

from __future__ import annotations

import os

__all__ = ["FILES", "resolve_paths"]

FILES = ("motion.table", "base.table", "hub.torque_table", "solid.mesh", "reduced.file", "study.reference", "section.file")
"""Keys naming a file, relative to the scene file's folder (absolute after `resolve_paths`)."""

_MUST_EXIST = ("solid.mesh", "study.reference")
"""Files that must exist whenever they are named."""

_TABLES = {  # key -> (the key that asks for the table, {its value: the table's columns})
    "motion.table": ("motion.kind", {"table": "t,omega", "table3": "t,wx,wy,wz"}),
    "hub.torque_table": ("hub.torque", {"table": "t,torque"}),
    "base.table": ("base.kind", {"table": "t,X,Y,Z"}),
}
"""CSV tables that must exist when another key asks for them."""


def resolve_paths(values, base_dir, fail):
    """Make the file keys of ``values`` absolute, in place, and check the files a run needs.

    Parameters
    ----------
    values : dict
        Dotted key -> converted value (`flexdyn.scene.validation.validate`).
    base_dir : str
        Absolute folder of the scene file.
    fail : callable
        ``fail(message, key)`` -> `flexdyn.errors.SceneError` to raise.
    """
    for key in FILES:
        if values[key]:
            values[key] = os.path.abspath(os.path.join(base_dir, values[key]))
    for key in _MUST_EXIST:
        if values[key] and not os.path.isfile(values[key]):
            raise fail(f"no such file: {values[key]}", key)
    for key, (selector, columns) in _TABLES.items():
        wanted = values[selector]
        if wanted not in columns:
            continue
        if not values[key]:
            raise fail(f"required when {selector} = '{wanted}' (CSV file with columns {columns[wanted]})", key)
        if not os.path.isfile(values[key]):
            raise fail(f"no such file: {values[key]}", key)
