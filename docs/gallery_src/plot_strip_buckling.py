"""
The literal strip buckles during the spin-up
============================================

``weng1992_ex1_strip.toml`` is Example 1 on Table 1's literal 5.2 mm by 77.5 mm strip, on the solid path.
Spun up edgewise, it buckles laterally and torsionally: ``examples/strip_buckling.py`` measures the
exponential growth of the out-of-plane ``w`` from round-off (10.0 1/s predicted by the frozen modes, 9.2
observed), its onset at 5.4 s and its mode shape. The run takes several minutes on the solid, so this page
shows its stored picture, made by::

    python examples/strip_buckling.py --out strip --set time.end=7.5
"""


import matplotlib.pyplot as plt

from flexdyn.scene.shipped import shipped_folder

fig, ax = plt.subplots(figsize=(9, 5))
ax.imshow(plt.imread(shipped_folder().parent / "docs" / "img" / "strip.png"))
ax.set_axis_off()
