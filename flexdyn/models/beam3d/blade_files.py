"""Readers of OpenFAST's blade files: BeamDyn's 6x6 sections and ElastoDyn's distributed properties.

* A BeamDyn blade file (``BEAMDYN ... INDIVIDUAL BLADE INPUT FILE``): ``station_total`` stations, each a
  span fraction ``eta`` and two 6x6 matrices, the stiffness ``K`` and the mass ``M``, in BeamDyn's
  section frame (``z`` along the span, ``x`` flapwise, ``y`` edgewise; strains ``(gamma_x, gamma_y,
  gamma_z, kappa_x, kappa_y, kappa_z)``; BeamDyn user guide, "Blade Input File").
* An ElastoDyn blade file (``ELASTODYN ... INDIVIDUAL BLADE INPUT FILE``): ``NBlInpSt`` rows of
  ``BlFract``, ``StrcTwst`` (deg), ``BMassDen`` (kg/m), ``FlpStff``, ``EdgStff`` (N m^2), columns
  found by their names (older files add ``PitchAxis`` and more), and the factors ``AdjBlMs``,
  ``AdjFlSt``, ``AdjEdSt`` that ElastoDyn multiplies them by.

Both read the numbers by the labels and section titles the files carry, not by line counts, and
raise ValueError saying what is missing or malformed.
"""

import re
from dataclasses import dataclass

import numpy as np

__all__ = ["BeamDynBlade", "ElastoDynBlade", "read_blade_file"]

_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eEdD][-+]?\d+)?$")


@dataclass
class BeamDynBlade:
    """A BeamDyn blade: span fractions ``eta`` (n,), stiffness and mass matrices (n, 6, 6), BeamDyn's frame."""

    eta: np.ndarray
    stiffness: np.ndarray
    mass: np.ndarray


@dataclass
class ElastoDynBlade:
    """An ElastoDyn blade: span fractions, structural twist (deg), mass per length (kg/m) and the flap and
    edge stiffnesses (N m^2) as tabulated, and the adjustment factors ElastoDyn applies to them."""

    fraction: np.ndarray
    twist_deg: np.ndarray
    mass: np.ndarray
    flap_stiffness: np.ndarray
    edge_stiffness: np.ndarray
    adjust_mass: float = 1.0
    adjust_flap: float = 1.0
    adjust_edge: float = 1.0


def _float(token):
    if not _NUMBER.match(token):
        raise ValueError(f"expected a number, got {token!r}")
    return float(token.replace("d", "e").replace("D", "E"))


def _labelled(lines, label):
    """The value before ``label`` on its line (``VALUE  LABEL - meaning``), or None if no line has it."""
    for line in lines:
        words = line.split()
        if len(words) >= 2 and words[1] == label:
            return words[0]
    return None


def _title_index(lines, title):
    """Index of the line holding the section title ``title`` (case-insensitive)."""
    for i, line in enumerate(lines):
        if title.lower() in line.lower():
            return i
    raise ValueError(f"no '{title}' section")


def read_beamdyn(text):
    """The :class:`BeamDynBlade` of a BeamDyn blade file's text."""
    lines = text.splitlines()
    count = _labelled(lines, "station_total")
    if count is None:
        raise ValueError("no station_total line")
    n = int(_float(count))
    tokens = " ".join(lines[_title_index(lines, "Distributed Properties") + 1:]).split()
    if len(tokens) < 73 * n:
        raise ValueError(f"station_total = {n} needs {73 * n} numbers (eta and two 6x6 matrices per station) "
                         f"after 'Distributed Properties', found {len(tokens)}")
    numbers = np.array([_float(t) for t in tokens[:73 * n]]).reshape(n, 73)
    return BeamDynBlade(numbers[:, 0], numbers[:, 1:37].reshape(n, 6, 6), numbers[:, 37:].reshape(n, 6, 6))


_ELASTODYN_COLUMNS = {"blfract": "fraction", "strctwst": "twist_deg", "bmassden": "mass", "flpstff": "flap_stiffness",
                      "edgstff": "edge_stiffness"}


def read_elastodyn(text):
    """The :class:`ElastoDynBlade` of an ElastoDyn blade file's text."""
    lines = text.splitlines()
    count = _labelled(lines, "NBlInpSt")
    if count is None:
        raise ValueError("no NBlInpSt line")
    n = int(_float(count))
    start = _title_index(lines, "DISTRIBUTED BLADE PROPERTIES") + 1
    names = [name.lower() for name in lines[start].split()]
    missing = [name for name in _ELASTODYN_COLUMNS if name not in names]
    if missing:
        raise ValueError(f"the distributed properties have no column {', '.join(missing)} (columns: {lines[start]})")
    rows = []
    for line in lines[start + 2:start + 2 + n]:  # after the names and the units
        words = line.split()
        if len(words) < len(names):
            raise ValueError(f"NBlInpSt = {n} rows of {len(names)} numbers expected, got the line {line!r}")
        rows.append([_float(w) for w in words[:len(names)]])
    if len(rows) < n:
        raise ValueError(f"NBlInpSt = {n} rows expected, the file ends after {len(rows)}")
    table = np.array(rows)
    factors = {}
    for label in ("AdjBlMs", "AdjFlSt", "AdjEdSt"):
        value = _labelled(lines, label)
        factors[label] = 1.0 if value is None else _float(value)
    return ElastoDynBlade(**{field: table[:, names.index(name)] for name, field in _ELASTODYN_COLUMNS.items()},
                          adjust_mass=factors["AdjBlMs"], adjust_flap=factors["AdjFlSt"],
                          adjust_edge=factors["AdjEdSt"])


def read_blade_file(path):
    """A :class:`BeamDynBlade` or :class:`ElastoDynBlade`, by the file's first line; OSError if it cannot be
    read, ValueError if it is neither or malformed."""
    with open(path, encoding="utf-8", errors="replace") as handle:
        text = handle.read()
    first = text.lstrip().splitlines()[0].upper() if text.strip() else ""
    if "BEAMDYN" in first:
        return read_beamdyn(text)
    if "ELASTODYN" in first:
        return read_elastodyn(text)
    raise ValueError("not a BeamDyn or ElastoDyn blade file (its first line names neither)")
