"""gaitstats: gait-lab analysis and statistics for powered prostheses and knee orthoses.

Importing the package has no side effects: no file access, no network and no
Matplotlib settings.  The science lives in the sub-modules; see ``README.md``.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("gaitstats")
except PackageNotFoundError:  # running from a source tree that was not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
