"""Generated documentation stays current."""

from pathlib import Path

from flexdyn.scene import reference_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_scene_reference_is_current():
    text = (ROOT / "docs" / "scenes.md").read_text()
    assert text.strip() == reference_markdown().strip(), (
        "docs/scenes.md is stale: regenerate it with `python -m flexdyn.docs > docs/scenes.md`")
