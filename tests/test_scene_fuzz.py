"""A scene fuzzer: mutants of the shipped scenes end in exit 0, 2 or 3; never a traceback, never a hang.

Each mutant is one of examples/*.toml with one change: a key deleted, a value of the wrong type, NaN
or an infinity, a negative, zero, tiny or huge number, an unknown key, two values swapped, or the
file truncated.  It runs briefly (``time.end`` three of the scene's steps, small meshes) through the
command line's ``main`` in this process, on each model kind, under a time limit.  It must end in

- exit 0;
- exit 2 with one line naming the file and the key (``flexdyn: FILE: KEY: ...``; a file that is
  not TOML: ``flexdyn: FILE: invalid TOML: ...``);
- exit 3 with the solver's message (``flexdyn: solver failed: ...``).

Fixed seed (``derandomize=True``), 25 mutants on each model kind, so that it fits in CI (about a
minute); `FOUND` keeps, as plain tests, the mutants that failed before their fixes.

    python tests/test_scene_fuzz.py 200     # a longer campaign: counts each outcome, prints the failures
"""

import contextlib
import io
import math
import re
import signal
import sys
import tempfile
import warnings
from pathlib import Path

import pytest

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexdyn.cli import main

ROOT = Path(__file__).resolve().parents[1]
SCENES = sorted((ROOT / "examples").glob("*.toml"))
MODELS = ("beam", "solid", "reduced", "rigid")
LIMIT_S = 60  # per run: a hang is a run that has not ended by then
EXAMPLES_PER_MODEL = 25

ODD_VALUES = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 0.0, -1e300, 1e300, 1e-300, -7, 0, 10**18, -(10**18)]),
    st.sampled_from(["", "x", "none", "../missing.csv", True, False, [], [1.0], [1.0, 2.0, 3.0, 4.0], {},
                     {"a": 1.0}, [math.nan, 0.0, 0.0], ["a", "b"]]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.text(max_size=4),
)


def leaves(data, prefix=()):
    """The paths (tuples of names) of the values of nested tables."""
    out = []
    for name, value in data.items():
        if isinstance(value, dict) and value:
            out += leaves(value, prefix + (name,))
        else:
            out.append(prefix + (name,))
    return out


def _get(data, path):
    for name in path:
        data = data[name]
    return data


def _set(data, path, value):
    _get(data, path[:-1])[path[-1]] = value


def _delete(data, path):
    del _get(data, path[:-1])[path[-1]]


def dumps(data):
    """TOML text of nested tables (tomllib reads it back)."""
    plain = {k: v for k, v in data.items() if not isinstance(v, dict)}
    tables = {k: v for k, v in data.items() if isinstance(v, dict)}
    lines = [f"{_key(k)} = {_value(v)}" for k, v in plain.items()]
    for name, table in tables.items():
        lines += _tables(table, (name,))
    return "\n".join(lines) + "\n"


def _tables(table, path):
    plain = {k: v for k, v in table.items() if not isinstance(v, dict)}
    lines = [f"[{'.'.join(map(_key, path))}]"] + [f"{_key(k)} = {_value(v)}" for k, v in plain.items()]
    for name, sub in table.items():
        if isinstance(sub, dict):
            lines += _tables(sub, path + (name,))
    return lines


def _key(name):
    return name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(value):
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else f"\\u{ord(c):04x}" for c in value) + '"'
    if isinstance(value, list):
        return "[" + ", ".join(map(_value, value)) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


@st.composite
def mutants(draw):
    """``(scene path, mutated TOML text, what was done, the scene's own time step)``."""
    path = draw(st.sampled_from(SCENES))
    text = path.read_text()
    data = tomllib.loads(text)
    step = data.get("time", {}).get("step", 0.01)
    paths = leaves(data)
    kind = draw(st.sampled_from(["delete", "odd", "odd", "odd", "odd", "unknown", "swap", "swap", "truncate"]))
    where = draw(st.sampled_from(paths))
    if kind == "delete":
        _delete(data, where)
        what = f"deleted {'.'.join(where)}"
    elif kind == "odd":
        value = draw(ODD_VALUES)
        _set(data, where, value)
        what = f"{'.'.join(where)} = {value!r}"
    elif kind == "unknown":
        name = draw(st.sampled_from(["colour", "lenght", "spinup", "x"]))
        _set(data, where[:-1] + (name,), 1.0)
        what = f"unknown key {'.'.join(where[:-1] + (name,))}"
    elif kind == "swap":
        other = draw(st.sampled_from(paths))
        a, b = _get(data, where), _get(data, other)
        _set(data, where, b)
        _set(data, other, a)
        what = f"swapped {'.'.join(where)} and {'.'.join(other)}"
    else:
        cut = draw(st.integers(min_value=0, max_value=len(text) - 1))
        return path, text[:cut], f"truncated at {cut} of {len(text)}", step
    return path, dumps(data), what, step


class Hang(BaseException):
    """A run past its time limit (BaseException: no ``except Exception`` of the code holds it)."""


def _alarm(signum, frame):
    raise Hang()


def run_mutant(path, text, model, step, folder, keep=None):
    """``(exit code, the flexdyn: lines of stderr, the mutant's path)`` of ``flexdyn run`` on the mutant,
    briefly (small meshes and three steps, except for the key ``keep``)."""
    scene = folder / "examples" / path.name
    scene.parent.mkdir(parents=True, exist_ok=True)
    if not (folder / "meshes").exists():
        (folder / "meshes").symlink_to(ROOT / "meshes")
    scene.write_text(text)
    if not (isinstance(step, (int, float)) and not isinstance(step, bool) and 0 < step < math.inf):
        step = 0.01
    small = [f"time.end={3 * step!r}", "solid.elements=2", "solid.section_elements=1", "reduced.modes=2",
             "beam.modes=3", "beam.elements=3",
             "output.plot=false"]
    argv = ["run", str(scene), "--model", model, "--out", str(folder / "out"), "--quiet"]
    for override in small:
        if override.partition("=")[0] != keep:
            argv += ["--set", override]
    err = io.StringIO()
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(LIMIT_S)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            code = main(argv)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    return code, [line for line in err.getvalue().splitlines() if line.startswith("flexdyn:")], str(scene)


def check_outcome(code, lines, scene):
    """The contract of the module docstring."""
    assert code in (0, 2, 3), f"exit {code}"
    if code == 2:
        assert len(lines) == 1, lines
        assert re.match(rf"flexdyn: {re.escape(scene)}: (invalid TOML: |[A-Za-z_][\w.<>-]*: )", lines[0]), lines[0]
    if code == 3:
        assert lines and lines[-1].startswith("flexdyn: solver failed: "), lines


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS)
@settings(derandomize=True, max_examples=EXAMPLES_PER_MODEL, deadline=None, database=None,
          suppress_health_check=list(HealthCheck))
@given(mutant=mutants())
def test_a_mutant_scene_ends_in_exit_0_2_or_3(model, mutant):
    path, text, what, step = mutant
    with tempfile.TemporaryDirectory() as folder:
        code, lines, scene = run_mutant(path, text, model, step, Path(folder))
    check_outcome(code, lines, scene)


FOUND = [  # what the fuzzer and its campaigns found before the fixes: (scene, key, value, model, what it did)
    ("weng1992_ex1.toml", "time.step", 1e-300, "beam", "hung: t + h == t"),
    ("weng1992_ex1.toml", "integrator.max_iterations", 10**18, "beam", "MemoryError"),
    ("weng1992_ex1.toml", "beam.quadrature", 10**6, "beam", "MemoryError"),
    ("free_spinning_beam.toml", "hub.initial_speed", 1e300, "beam", "ValueError from the history writer"),
    ("rigid_box_flip.toml", "rigid.angular_velocity", [1e300, 0.0, 0.0], "rigid", "ValueError (overflow)"),
    ("yawing_blade.toml", "motion.precession_rate", 3.093739153440804e16, "solid", "ArithmeticError (polar)"),
    ("weng1992_ex1.toml", "body.length", 1e300, "solid", "IndexError from skfem's element finder"),
    ("weng1992_ex1.toml", "body.root_radius", 1e300, "solid", "skfem: Zero Jacobian determinant"),
    ("weng1992_ex1.toml", "solid.grading", 1e300, "reduced", "LinAlgError: singular tangent"),
    ("weng1992_ex1.toml", "solid.quadrature", 50, "reduced", "over 2 minutes for a 2-element mesh"),
]


@pytest.mark.slow
@pytest.mark.parametrize("name, key, value, model, what", FOUND, ids=[f"{f[1]}={f[2]}-{f[3]}" for f in FOUND])
def test_what_the_fuzzer_found_ends_in_exit_0_2_or_3(name, key, value, model, what, tmp_path):
    path = ROOT / "examples" / name
    data = tomllib.loads(path.read_text())
    section, field = key.split(".")
    data.setdefault(section, {})[field] = value
    step = 0.01 if key == "time.step" else data["time"]["step"]
    code, lines, scene = run_mutant(path, dumps(data), model, step, tmp_path, keep=key)
    check_outcome(code, lines, scene)


def campaign(count):
    """Run ``count`` mutants on every model kind; print the outcomes and the failures."""
    import collections
    import traceback

    outcomes, failures = collections.Counter(), []
    examples = []

    @settings(derandomize=True, max_examples=count, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(mutant=mutants())
    def collect(mutant):
        examples.append(mutant)

    collect()
    for number, (path, text, what, step) in enumerate(examples):
        print(number, path.name, what, flush=True)
        for model in MODELS:
            with tempfile.TemporaryDirectory() as folder:
                try:
                    code, lines, scene = run_mutant(path, text, model, step, Path(folder))
                    check_outcome(code, lines, scene)
                    outcomes[code] += 1
                except (Exception, Hang) as exc:
                    outcomes["fail"] += 1
                    tb = traceback.format_exception(type(exc), exc, exc.__traceback__)[-3:]
                    failures.append((path.name, model, what, type(exc).__name__, "".join(tb)[-600:]))
                    print("  FAIL", model, type(exc).__name__, str(exc)[:300], flush=True)
    print(f"{len(examples)} mutants x {len(MODELS)} models: {dict(outcomes)}")
    for failure in failures:
        print("---", *failure[:4], sep=" | ")
        print(failure[4])


if __name__ == "__main__":
    campaign(int(sys.argv[1]) if len(sys.argv) > 1 else 50)
