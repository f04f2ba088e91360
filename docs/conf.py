"""Sphinx configuration: the Markdown pages (MyST) and the API reference from the docstrings.

Build:  pip install ".[docs]" && sphinx-build -W -b html docs docs/_build/html
"""

import re

from docutils import nodes
from sphinx.transforms.post_transforms import SphinxPostTransform

project = "granphon"
author = "granphon developers"
extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
# docs/figures/summary.md is a data file written by `granphon figures`, shown through the
# gallery, not a page of its own.
exclude_patterns = ["_build", "scripts", "figures"]

myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
# numpy's ArrayLike is a long Union; show its name in signatures (every module that uses it
# has ``from __future__ import annotations``, which this option needs).
autodoc_type_aliases = {"ArrayLike": "ArrayLike"}
napoleon_numpy_docstring = True
napoleon_google_docstring = False
# Types in the docstrings are prose ("ndarray (n_beads, 3)", "float, optional"): keep them as
# written rather than turning every word into a cross-reference.
napoleon_preprocess_types = False
nitpicky = False

html_theme = "alabaster"
html_title = "granphon"
html_theme_options = {"page_width": "1200px", "sidebar_width": "230px", "body_max_width": "none"}
html_static_path = ["_static"]
html_css_files = ["granphon.css"]

# Array shapes in the docstrings' types name their axes (``ndarray (n_beads, 3)``,
# ``array (n_layers, 6)``).  Sphinx's Python domain turns every word of a field type into a
# cross-reference and, finding ``n_beads`` as an attribute of four classes, warns "more than
# one target found".  An axis name is not a type: such words are shown as plain text.
SHAPE_SYMBOL = re.compile(r"^(n_[a-z_]+|N|M|K)$")


class ShapeSymbolsAreText(SphinxPostTransform):
    """Unwrap ``py:class`` references to array-axis names before references are resolved."""

    default_priority = 5  # before sphinx.transforms.post_transforms.ReferencesResolver (10)

    def run(self, **kwargs) -> None:
        from sphinx.addnodes import pending_xref

        for node in list(self.document.findall(pending_xref)):
            if (
                node.get("refdomain") == "py"
                and node.get("reftype") in ("class", "obj")
                and SHAPE_SYMBOL.match(node.get("reftarget", ""))
            ):
                node.replace_self(node.children or [nodes.Text(node.astext())])


# Sphinx 9 prints an alias inside a union as "TypeAliasForwardRef('ArrayLike') | None"
# (sphinx-doc/sphinx#14003, open): print the alias's name.
FORWARD_REF = re.compile(r"TypeAliasForwardRef\('([^']*)'\)")


def alias_names(app, what, name, obj, options, signature, return_annotation):
    """``autodoc-process-signature``: undo sphinx-doc/sphinx#14003 in signatures."""
    if signature is None:
        return None
    unwrap = FORWARD_REF.sub
    return unwrap(r"\1", signature), return_annotation and unwrap(r"\1", return_annotation)


def setup(app) -> None:
    app.add_post_transform(ShapeSymbolsAreText)
    app.connect("autodoc-process-signature", alias_names)
