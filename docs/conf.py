"""Sphinx configuration of the sb3_hindsight documentation.

Build with ``sphinx-build -W -b html docs docs/_build/html`` (``pip install -e ".[docs]"`` first).
"""

from __future__ import annotations

import os
import sys
from importlib.metadata import PackageNotFoundError, version

# The source tree, for a build from a checkout whose package is not installed in editable mode.
sys.path.insert(0, os.path.abspath(".."))

project = "sb3_hindsight"
author = "sb3_hindsight contributors"
copyright = "sb3_hindsight contributors"  # noqa: A001 - the name Sphinx reads
try:
    release = version("sb3_hindsight")
except PackageNotFoundError:  # pragma: no cover - building from an uninstalled tree
    release = "0.0.0"
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]

# The optional extras are not needed to build the documentation: their modules are imported lazily by the code,
# and mocked here in case anything touches them at import time.
autodoc_mock_imports = ["gymnasium_robotics", "mujoco", "ale_py", "ray", "rl_zoo3"]
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_class_signature = "mixed"
autoclass_content = "class"
autodoc_inherit_docstrings = True

nitpicky = False
templates_path: list[str] = []
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "dev_conventions.md"]
source_suffix = {".rst": "restructuredtext"}
root_doc = "index"
default_role = "literal"
pygments_style = "sphinx"

html_theme = "sphinx_rtd_theme"
html_title = f"sb3_hindsight {release}"
html_show_sourcelink = False
html_theme_options = {"navigation_depth": 3, "collapse_navigation": False}
