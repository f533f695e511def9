"""Sphinx configuration of flexdyn's documentation: ``python -m sphinx -W --keep-going -b html docs docs/_build/html``.

Besides the pages, the build
- checks that ``scenes.md`` is the reference the parameter table generates (``python -m flexdyn.docs``);
- makes every figure of ``figures.json`` (the main job's measured figures, ``docs/main_job.py``) a MyST
  substitution, ``{{ beam_peak_v_m }}``, so that the pages quote them without typing them again;
- copies ``examples/tutorial.ipynb`` into the source tree, where myst-nb executes it;
- runs the gallery (``gallery_src/``, sphinx-gallery), whose scripts' figures are picked up whether they were
  drawn with pyplot or are the result objects' own ``plot()`` figures.
"""

import json
import os
import shutil
import sys
from pathlib import Path

from sphinx.util import logging

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE / "_ext"))
os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))  # the kernels

import flexdyn  # noqa: E402
from flexdyn_sphinx import ResultFigures  # noqa: E402
from flexdyn.scene import reference_markdown  # noqa: E402

project = "flexdyn"
author = "the flexdyn developers"
copyright = "2026, the flexdyn developers"
release = version = flexdyn.__version__

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
    "flexdyn_sphinx",
]
templates_path = ["_templates"]
exclude_patterns = ["_build", "gallery_src", "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip",
                    "gallery/*.json", "**.ipynb_checkpoints", "_ext"]
html_theme = "pydata_sphinx_theme"
html_title = "flexdyn"
html_static_path = []
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "footer_start": ["copyright"],
    "footer_end": [],
    "secondary_sidebar_items": ["page-toc"],
    "header_links_before_dropdown": 4,
}
html_context = {"default_mode": "light"}
html_sidebars = {"index": [], "getting-started": []}
html_show_sourcelink = False

# -- the generated scene reference must be current --------------------------------------------------------
if (HERE / "scenes.md").read_text().strip() != reference_markdown().strip():
    raise RuntimeError("docs/scenes.md is stale: regenerate it with `python -m flexdyn.docs > docs/scenes.md`")


# -- measured figures, quoted from one table ----------------------------------------------------------------
def _flat(table, prefix=""):
    """``{"beam": {"peak_v_m": x}}`` -> ``{"beam_peak_v_m": x}``."""
    out = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        out.update(_flat(value, name + "_") if isinstance(value, dict) else {name: str(value)})
    return out


FIGURES = json.loads((HERE / "figures.json").read_text())
myst_enable_extensions = ["dollarmath", "substitution", "colon_fence", "deflist"]
myst_substitutions = _flat(FIGURES["main_job"])
myst_heading_anchors = 3

# -- the tutorial notebook, executed at build time -------------------------------------------------------------
shutil.copyfile(ROOT / "examples" / "tutorial.ipynb", HERE / "tutorial.ipynb")
nb_execution_mode = "force"
nb_execution_timeout = 600
nb_execution_raise_on_error = True
nb_execution_in_temp = False  # runs in docs/, where the scenes are found by name (flexdyn.scene.shipped)

# -- the API reference ----------------------------------------------------------------------------------
autosummary_generate = True
autodoc_default_options = {"members": True, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "none"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False
napoleon_use_param = False  # the types as text: shapes such as "(nel, size) int array" are no cross-references
napoleon_use_ivar = True  # Attributes sections as fields: no second description of a dataclass field
autodoc_inherit_docstrings = False  # the standard library's (Executor.submit) are not reST

# -- the gallery --------------------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "gallery_src",
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "image_scrapers": ("matplotlib", ResultFigures()),
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "reset_modules": ("matplotlib",),
    "show_memory": False,
    "capture_repr": (),
    "write_computation_times": False,  # each example's page gives its own; the summary page loads from a CDN
}

logging.getLogger(__name__).info("flexdyn %s from %s", release, ROOT)
