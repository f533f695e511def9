"""flexdyn.io.plots: the only module that draws, and it leaves the user's matplotlib backend alone."""

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_writing_plots_keeps_the_backend_and_never_imports_pyplot(tmp_path):
    """Issue 11 item 6: a run, a modes sweep and a comparison write their PNGs with a sentinel backend
    set (a notebook user's choice); afterwards the backend is still the sentinel and flexdyn never
    imported pyplot (a fresh interpreter, so nothing else imported it either)."""
    script = textwrap.dedent(f"""
        import sys
        import matplotlib
        matplotlib.rcParams["backend"] = "template"
        import flexdyn
        scene = flexdyn.load_scene({str(ROOT / 'examples/weng1992_ex1.toml')!r},
                                   overrides=["time.end=0.5", "time.step=0.05", "solid.elements=2"])
        out = {str(tmp_path)!r}
        flexdyn.run(scene, out=out + "/run", progress=False)
        flexdyn.modes(scene, omegas="0:4:3", count=2, out=out + "/modes")
        from flexdyn.analysis.compare import compare
        compare(scene, out=out + "/compare", progress=False)
        assert "matplotlib.pyplot" not in sys.modules, "pyplot imported"
        print(matplotlib.get_backend())
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "template"
    for name in ("run/history.png", "modes/campbell.png", "compare/compare.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
