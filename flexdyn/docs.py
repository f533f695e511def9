"""Print the generated scene reference: ``python -m flexdyn.docs > docs/scenes.md``."""

from .scene import reference_markdown

if __name__ == "__main__":
    print(reference_markdown(), end="")
