"""
The paper's figures
===================

``examples/paper_figures.py`` regenerates Weng & Greenwood's Figs. 6, 7 (Example 1), 9, 10 (Example 2 at
2.219, 2.0 and 6.0 rad/s) and 11, 12 (Example 3 at the paper's speeds) on the beam path, and Example 3 at
speeds that bracket this model's critical speed (3.2336 rad/s). Every run is the full span of the paper's
figure; on the beam path they take seconds together.
"""

import runpy
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from flexdyn.scene.shipped import shipped_folder

EXAMPLES = shipped_folder()  # examples/ of the source tree
OUT = Path(tempfile.mkdtemp(prefix="flexdyn-gallery-"))
figures = runpy.run_path(str(EXAMPLES / "paper_figures.py"))["main"](["--out", str(OUT)])

# %%
# Each figure as the script writes it (``fig06.png`` ... ``fig12.png``; ``figures.json`` holds their key
# numbers):

for name in ("fig06", "fig07", "fig09", "fig10", "fig11", "fig12", "fig12_bracket"):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.imshow(plt.imread(OUT / f"{name}.png"))
    ax.set_axis_off()
