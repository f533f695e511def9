"""
The verification report
=======================

``examples/verification_report.py`` regenerates the paper's figures, ``flexdyn compare`` on Examples 1-3
(Example 1 against the solid's refinement and clamp), and work-precision studies of both paths on each
example, and writes the verification record (the Verification page) from that run's numbers. The whole report
takes tens of minutes, so this page shows its stored pictures, made by::

    python examples/verification_report.py --out verification --docs docs/verification.md

(``--quick`` is a one-minute smoke run.) Error against wall time on Example 1, for each path and setting:
"""


import matplotlib.pyplot as plt

from flexdyn.scene.shipped import shipped_folder

STORED = shipped_folder().parent / "docs" / "img" / "verification"
for name in ("study-ex1.png", "compare-ex1-sliding-20-compare.png"):
    fig, ax = plt.subplots(figsize=(9, 6))
    ax.imshow(plt.imread(STORED / name))
    ax.set_axis_off()
