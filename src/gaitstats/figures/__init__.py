"""One module per thesis figure; each exposes ``build(...) -> matplotlib.figure.Figure``.

Modules read no files, call no ``savefig`` and change no global ``rcParams``:
styling comes from :func:`gaitstats.figures._style.figure_style`.  The README maps
thesis figure numbers to module names.
"""

from gaitstats.figures._style import save_figure

__all__ = ["save_figure"]
