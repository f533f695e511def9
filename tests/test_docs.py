"""Generated documentation stays current."""

import json
from pathlib import Path

from flexdyn.scene import PARAMETERS, reference_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_scene_reference_is_current():
    text = (ROOT / "docs" / "scenes.md").read_text()
    assert text.strip() == reference_markdown().strip(), (
        "docs/scenes.md is stale: regenerate it with `python -m flexdyn.docs > docs/scenes.md`")


FIGURES = json.loads((ROOT / "docs" / "figures.json").read_text())["main_job"]


def test_readme_quotes_the_measured_figures_of_the_main_job():
    """The README's figures of the main job are those of docs/figures.json (docs/main_job.py measures them)."""
    readme = (ROOT / "README.md").read_text()
    beam, solid = FIGURES["beam"], FIGURES["solid"]
    assert f"peak |v| {beam['peak_v_m']} m at t = {beam['peak_t_s']} s" in readme
    assert f"{beam['dofs']} dofs, {beam['steps']} steps" in readme
    assert f"({FIGURES['solid_elements']} Hex2 elements, {solid['dofs']} unknowns) a peak tip v of {solid['peak_v_m']} m, " \
           f"{solid['below_beam_percent']} % below the" in readme
    assert f"in {FIGURES['solid_wall_range_s']} s" in readme


def test_every_example_has_a_gallery_page():
    pages = "".join(path.read_text() for path in (ROOT / "docs" / "gallery_src").glob("plot_*.py"))
    helpers = {"verification_text.py"}  # the report's text, imported by verification_report.py
    examples = [path.name for path in (ROOT / "examples").iterdir()
                if path.suffix in (".py", ".toml") and path.name not in helpers]
    assert examples and not [name for name in examples if name not in pages]
    assert "tutorial" in (ROOT / "docs" / "index.md").read_text()  # the notebook is a page of its own


def test_the_guide_lists_every_scene_table():
    guide = (ROOT / "docs" / "guide" / "scenes.md").read_text()
    tables = {parameter.key.split(".")[0] for parameter in PARAMETERS}
    missing = [name for name in tables if f"`[{name}]`" not in guide and f"`{name}`" not in guide
               and f"`[{name}.NAME]`" not in guide]
    assert not missing
