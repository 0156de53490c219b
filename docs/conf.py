"""Sphinx configuration of the membrane-flutter documentation.

Build (strict, as CI does): ``sphinx-build -W --keep-going -b html docs docs/_build/html``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))  # the solver package, importable without an install
sys.path.insert(0, str(DOCS / "_ext"))

import solver  # noqa: E402

project = "membrane-flutter"
author = "the membrane-flutter developers"
copyright = "2026, " + author
release = solver.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "repo_links",  # docs/_ext: {repo}`path` links to files of the repository, checked to exist
    "paper_check_table",  # docs/_ext: the paper-check page, generated from docs/data/paper_check.csv
]

source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "data", "_ext", "Thumbs.db", ".DS_Store"]
nitpicky = False

# MyST: Markdown pages; $...$ maths, definition lists, heading anchors for #section links
myst_enable_extensions = ["colon_fence", "deflist", "dollarmath"]
myst_heading_anchors = 3

# autodoc + napoleon: the numpy-style (and Google-style) docstrings of the solver
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "show-inheritance": False}
napoleon_numpy_docstring = True
napoleon_google_docstring = True
napoleon_use_rtype = False

# {repo}`path` links: to REPO_URL/<path> when the site is published with one, else relative to
# the checkout (a build in docs/_build/html links straight into the working tree)
repo_url = os.environ.get("DOCS_REPO_URL", "")

html_theme = "pydata_sphinx_theme"
html_title = f"membrane-flutter {release}"
html_theme_options = {
    "navigation_depth": 2,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path: list[str] = []

# Case's docstring groups its fields under these headings, each a Google-style list of
# "name: description" entries
napoleon_custom_sections = [
    ("Physical parameters", "params_style"),
    ("Numerics", "params_style"),
    ("Effects", "params_style"),
    ("Stop rule", "params_style"),
    ("Output", "params_style"),
]


# Plain-text docstrings: |x| (absolute values, as in solver.stability's |mu|, solver.steady's
# |update| or Case's max |z|) would be substitution references and p_+ a link target. Escaped
# here, outside inline literals and tables, for every module of the package instead of in the
# files.
def _escape_plain_text(app, what, name, obj, options, lines):
    import re

    if not name.startswith("solver"):
        return
    for k, line in enumerate(lines):
        s = line.strip()
        if (s.startswith("|") and s.endswith("|") and s.count("|") > 2) or s.startswith(("+-", "+=")):
            continue  # a row of an RST table
        parts = re.split(r"(``.*?``|`[^`]*`)", line)
        for n in range(0, len(parts), 2):
            parts[n] = re.sub(r"(?<=\w)_(?=[+-])", r"\\_", parts[n].replace("|", r"\|"))
        lines[k] = "".join(parts)


def setup(app):
    app.connect("autodoc-process-docstring", _escape_plain_text)
