"""Sphinx configuration: the API reference built from granphon's docstrings.

Build:  pip install ".[docs]" && sphinx-build -b html docs docs/_build/html
"""

project = "granphon"
author = "granphon developers"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.mathjax",
              "sphinx.ext.viewcode"]
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
napoleon_numpy_docstring = True
exclude_patterns = ["_build", "scripts", "figures", "**/*.md"]
html_theme = "alabaster"
