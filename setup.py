"""setuptools hook: the shipped scenes (``examples/*.toml``) and the meshes and blade files they read (``meshes/*.msh``,
``blades/*.dat``, ``blades/*.csv``) go
into the wheel as ``flexdyn/examples``, ``flexdyn/meshes`` and ``flexdyn/blades``, side by side as in the source tree, so that their
relative mesh paths hold and an installed flexdyn finds them by name (:mod:`flexdyn.scene.shipped`).
Everything else is declared in pyproject.toml."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

SHIPPED = {"examples": ("*.toml",), "meshes": ("*.msh",), "blades": ("*.dat", "*.csv")}  # source folder: the files that ship


class BuildWithScenes(build_py):
    """``build_py`` that also copies the shipped scenes and meshes into the built package."""

    def run(self):
        super().run()
        if self.editable_mode:  # an editable install reads the source tree's folders
            return
        root = Path(__file__).resolve().parent
        for folder, patterns in SHIPPED.items():
            target = Path(self.build_lib) / "flexdyn" / folder
            target.mkdir(parents=True, exist_ok=True)
            for file in sorted(f for pattern in patterns for f in (root / folder).glob(pattern)):
                shutil.copy2(file, target / file.name)


setup(cmdclass={"build_py": BuildWithScenes})
