"""The import graph of flexdyn's subpackages: no cycles, and no lower folder importing a higher one.

Every import in every module counts, the lazy ones inside functions included (parsed with
``ast``, nothing is imported).  The rules (DESIGN.md): models never import the solvers'
integrator or analysis; solvers never import analysis; io never imports analysis.

    python tests/test_imports.py     # prints the graph
"""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "flexdyn"

#: (importing folder, imported module prefix) pairs that must not occur.
FORBIDDEN = (
    ("models", "solvers.integrator"),
    ("models", "analysis"),
    ("solvers", "analysis"),
    ("io", "analysis"),
)


def module_imports():
    """``{module: set of imported flexdyn modules}``, dotted names below ``flexdyn``."""
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        package = parts[:-1] if parts[-1] == "__init__" else parts[:-1]
        found = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = list(package[:len(package) - node.level + 1])
                    if not node.module:  # from . import kernels: the modules named
                        found |= {".".join(base + [a.name]) for a in node.names}
                        continue
                    found.add(".".join(base + [node.module]))
                elif node.module and node.module.startswith("flexdyn."):
                    found.add(node.module[len("flexdyn."):])
            elif isinstance(node, ast.Import):
                found |= {a.name[len("flexdyn."):] for a in node.names if a.name.startswith("flexdyn.")}
        out[name] = found
    return out


def folder(module):
    """The subpackage of a module (``models.beam.model`` -> ``models``), or the module at the top."""
    return module.split(".")[0] if module else "flexdyn"


def folder_graph(imports):
    """``{folder: set of folders it imports}`` without self-edges."""
    graph = {}
    for module, targets in imports.items():
        edges = graph.setdefault(folder(module), set())
        edges |= {folder(t) for t in targets if folder(t) != folder(module)}
    return graph


def cycle(graph):
    """One cycle of the graph as a list of nodes, or None."""
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        state[node] = "done"
        stack.pop()
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_subpackages_import_without_cycles():
    graph = folder_graph(module_imports())
    assert {"scene", "kinematics", "models", "solvers", "analysis", "io"} <= set(graph)
    assert cycle(graph) is None, f"import cycle: {' -> '.join(cycle(graph))}"


def unit(module):
    """A module, or the folder two levels down it lies in (``models.solid.free`` -> ``models.solid``)."""
    return ".".join(module.split(".")[:2])


@pytest.mark.parametrize("granularity", [lambda m: m, unit], ids=["modules", "folders two levels down"])
def test_modules_import_without_cycles(granularity):
    """No cycle among modules, nor among the folders of a subpackage (``models.rigid`` importing
    ``models.solid`` while ``models.solid.free`` imported ``models.rigid`` was one)."""
    imports = module_imports()
    graph = {}
    for module, targets in imports.items():
        edges = graph.setdefault(granularity(module), set())
        edges |= {granularity(t) for t in targets if t in imports and granularity(t) != granularity(module)}
    assert cycle(graph) is None, f"import cycle: {' -> '.join(cycle(graph))}"


def test_lower_folders_never_import_higher_ones():
    bad = [(module, target) for module, targets in module_imports().items() for target in targets
           for low, high in FORBIDDEN if folder(module) == low and (target + ".").startswith(high + ".")]
    assert bad == []


#: The folders in the order of the README's layout: each imports only folders before it (and errors).
LAYERS = ("scene", "kinematics", "solvers", "io", "models", "analysis")


def test_each_folder_imports_only_the_folders_before_it():
    graph = folder_graph(module_imports())
    bad = {low: sorted(graph[low] - {"errors", *LAYERS[:i]}) for i, low in enumerate(LAYERS)
           if graph[low] - {"errors", *LAYERS[:i]}}
    assert bad == {}


if __name__ == "__main__":
    for name, edges in sorted(folder_graph(module_imports()).items()):
        print(f"{name:10s} -> {', '.join(sorted(edges)) or '(nothing)'}")


RUN_FROM_FILE = """
import sys
from flexdyn.cli import main
code = main(["run", {scene!r}, "--model", "reduced", "--quiet", "--out", {out!r}, "--set", "time.end=0.2",
             "--set", "output.plot=false", "--set", 'reduced.file="{file}"'])
print(code, "skfem" in sys.modules, "flexdyn.models.solid.assembly" in sys.modules)
"""


@pytest.mark.slow
def test_a_reduced_run_from_its_file_loads_no_mesh_code(tmp_path):
    """A reduced run from its saved file builds no solid (``reduction.full_solid``), so it loads neither
    scikit-fem nor the solid's assembly kernels (issue 23 item 1: 0.16 s of a 0.3 s process)."""
    root = PACKAGE.parent
    scene, model = str(root / "examples" / "weng1992_ex1.toml"), tmp_path / "m.npz"
    env = {**os.environ, "PYTHONPATH": str(root)}
    subprocess.run([sys.executable, "-m", "flexdyn", "reduce", scene, "--set", "time.end=0.2", "--out", str(model),
                    "--quiet"], check=True, env=env, cwd=tmp_path, capture_output=True)
    done = subprocess.run([sys.executable, "-c", RUN_FROM_FILE.format(scene=scene, out=str(tmp_path / "run"),
                                                                       file=model)],
                          check=True, env=env, cwd=tmp_path, capture_output=True, text=True)
    assert done.stdout.split() == ["0", "False", "False"], done.stdout + done.stderr
