"""gaitstats: gait-lab analysis and statistics for powered prostheses and knee orthoses.

Importing the package has no side effects: no file access, no network and no
Matplotlib settings.  The science lives in the sub-modules; see ``README.md``.
"""

#: The package version (pyproject.toml reads it from here).  A literal, not
#: ``importlib.metadata``: every workflow job imports the package, and that lookup costs
#: a tenth of a second per process.
__version__ = "0.1.0"

__all__ = ["__version__"]
