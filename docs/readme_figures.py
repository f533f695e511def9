"""Draw the README's pictures of the examples: run their gallery pages and save each page's figures.

    python docs/readme_figures.py rotor3 flexible_arm spacecraft_panels

runs ``docs/gallery_src/plot_<name>.py`` for each name given (every page with a README picture when none
is) under the Agg backend and writes its figures as ``docs/img/<name>-<k>.png``, k = 1, 2, ... in the
page's order (the README shows ``rotor3-1``, ``flexible_arm-2`` and ``spacecraft_panels-1``). The pages are
the gallery's, so the README and the site show the same runs.
"""

import runpy
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DOCS = Path(__file__).resolve().parent
PAGES = ("rotor3", "flexible_arm", "spacecraft_panels")  #: the pages with a README picture


def draw(name):
    """Run the gallery page ``plot_<name>.py`` and save its figures; their paths."""
    page = DOCS / "gallery_src" / f"plot_{name}.py"
    if not page.exists():
        raise SystemExit(f"readme_figures: no gallery page {page}")
    plt.close("all")
    runpy.run_path(str(page), run_name="__main__")
    paths = []
    for k, number in enumerate(plt.get_fignums(), 1):
        paths.append(DOCS / "img" / f"{name}-{k}.png")
        plt.figure(number).savefig(paths[-1], dpi=80)
    return paths


if __name__ == "__main__":
    for name in sys.argv[1:] or PAGES:
        for path in draw(name):
            print(path.relative_to(DOCS.parent))
