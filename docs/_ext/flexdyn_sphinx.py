"""Sphinx extension of flexdyn's docs: the house docstrings read as reST, and the gallery's figure scraper."""

import re

FIELD_SECTIONS = {"Parameters", "Attributes", "Other Parameters", "Returns", "Yields", "Raises", "Receives"}
LITERAL = re.compile(r"(``.*?``)")


def house_docstrings(app, what, name, obj, options, lines):
    """The house style's docstrings as reST, before napoleon reads them.

    - A paragraph after a numpy field section (``Parameters``, ...), set off by a blank line and not
      itself a field (its next line is not indented), gets a ``Notes`` heading: napoleon would read it
      as one more field.
    - ``|x|`` (an absolute value) outside inline literals is not a reST substitution.
    """
    out, section = [], None
    for i, line in enumerate(lines):
        following = lines[i + 1] if i + 1 < len(lines) else ""
        if following.strip() and set(following.strip()) == {"-"} and line.strip():
            section = line.strip()
        elif (section in FIELD_SECTIONS and line.strip() and not line.startswith(" ") and i > 0
              and not lines[i - 1].strip() and not following.startswith(" ")):
            out += ["Notes", "-----"]
            section = "Notes"
        out.append("".join(part if part.startswith("``") else part.replace("|", r"\|")
                           for part in LITERAL.split(line)))
    lines[:] = out


class ResultFigures:
    """sphinx-gallery scraper of the figures a block left in the example's globals (``fig = result.plot()``):
    the result objects draw without pyplot, which the matplotlib scraper alone would miss."""

    def __init__(self):
        self.seen = set()

    def __call__(self, block, block_vars, gallery_conf):
        from matplotlib.figure import Figure
        from sphinx_gallery.scrapers import figure_rst

        paths = []
        for value in list(block_vars["example_globals"].values()):
            # a pyplot figure has a number: the matplotlib scraper's (else it would show twice)
            if isinstance(value, Figure) and not hasattr(value, "number") and id(value) not in self.seen:
                self.seen.add(id(value))
                path = next(block_vars["image_path_iterator"])
                value.savefig(path, dpi=100)
                paths.append(path)
        return figure_rst(paths, gallery_conf["src_dir"])

    def __repr__(self):  # sphinx-gallery keys its cache on the configuration's repr
        return "ResultFigures()"


def setup(app):
    app.connect("autodoc-process-docstring", house_docstrings, priority=400)  # before napoleon (500)
    return {"parallel_read_safe": True}
