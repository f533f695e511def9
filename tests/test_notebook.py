"""examples/tutorial.ipynb runs top to bottom (nbclient), in this Python, with this checkout's flexdyn, and draws
its three pictures under MPLBACKEND=Agg, as CI and batch machines set it."""

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "examples" / "tutorial.ipynb"


@pytest.mark.slow
def test_tutorial_notebook_runs(tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("ipykernel")
    # a kernel spec of this very interpreter, found first on JUPYTER_PATH: not whatever "python3" is
    spec = tmp_path / "kernels" / "flexdyn-test"
    spec.mkdir(parents=True)
    spec.joinpath("kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "flexdyn test", "language": "python",
        "env": {"PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}}))  # under Agg, plt.show() would draw nothing
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path))
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(notebook, kernel_name="flexdyn-test", timeout=600,
                                     resources={"metadata": {"path": str(NOTEBOOK.parent)}})
    client.execute()  # raises CellExecutionError on any failing cell
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "critical speed 3.23" in text  # Example 3's, 3.2336478 rad/s
    assert text.count("MPa at t =") == 2
    pictures = [o for o in outputs if "image/png" in o.get("data", {})]
    viewer = pytest.importorskip("flexdyn.io.view")
    problem = viewer.offscreen_problem() if importlib.util.find_spec("pyvista") else "pyvista is not installed"
    if problem:  # the 3D view says why it draws nothing
        assert len(pictures) == 2 and "no 3D view" in text, problem
    else:  # the comparison of the paths, the Campbell diagram, the solid's stresses in 3D
        assert len(pictures) == 3
    assert "<table>" in "".join(o.get("data", {}).get("text/html", "") for o in outputs)  # the result's summary
