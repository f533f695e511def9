"""The scene reference (docs/scenes.md), generated from the parameter table."""

from __future__ import annotations

from .schema import PARAMETERS, REQUIRED

__all__ = ["reference_markdown"]


def reference_markdown() -> str:
    """Return the Markdown reference of all scene parameters, by section.

    Returns
    -------
    str
        One table per section: key, type, default, unit, meaning, constraint.
    """
    lines = [
        "# Scene file reference",
        "",
        "Generated from `flexdyn.scene.PARAMETERS` (`python -m flexdyn.docs`). "
        "A scene is a TOML file with one table per section. Numbers of type float "
        "may be written as integers. Any key can be overridden with `--set KEY=VALUE` "
        "(VALUE in TOML syntax; a bare word counts as a string).",
    ]
    for section in dict.fromkeys(p.section for p in PARAMETERS):
        lines += ["", f"## `[{section}]`" if section else "## Top level", "",
                  "| Key | Type | Default | Unit | Meaning | Constraint |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| `{p.key}` | {p.type} | {_literal(p.default)} | {p.unit} | {p.meaning} "
                  f"| {_constraint(p)} |" for p in PARAMETERS if p.section == section]
    return "\n".join(lines) + "\n"


def _literal(value):
    """Default value as shown in the reference."""
    if value is REQUIRED:
        return "required"
    if value is None:
        return "unset"
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, str):
        return f'`"{value}"`'
    if isinstance(value, tuple):
        return f"`[{', '.join(map(repr, value))}]`"
    return f"`{value!r}`"


def _constraint(param):
    """Constraint column of the reference."""
    parts = [str(param.check)] if param.check else []
    if param.choices:
        listed = ", ".join(f"`{choice}`" for choice in param.choices)
        parts.append(f"each one of {listed}" if param.type == "list of str" else f"one of {listed}")
    if param.size:
        sizes = (param.size,) if isinstance(param.size, int) else param.size
        parts.append(f"{' or '.join(map(str, sizes))} entries")
    return "; ".join(parts)

