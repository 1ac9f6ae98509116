"""Shared, print-ready styling of gaitstats figures."""

from __future__ import annotations

import contextlib
from pathlib import Path

__all__ = ["COLORS", "figure_style", "mean_sd_band", "new_figure", "save_figure"]

#: One colour per condition level, colour-blind safe (Okabe-Ito).
COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")

_RC = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": False,
    "lines.linewidth": 1.2,
    "figure.dpi": 100,
    "savefig.dpi": 200,
    "pdf.fonttype": 42,
    "svg.fonttype": "none",
    "figure.constrained_layout.use": True,
}


@contextlib.contextmanager
def figure_style():
    """Apply the gaitstats style inside a ``with`` block only."""
    import matplotlib

    with matplotlib.rc_context(_RC):
        yield


def new_figure(nrows: int = 1, ncols: int = 1, *, width_in: float = 6.5, height_in: float = 4.0, **kwargs):
    """Return ``(figure, axes)`` built with the object API (no pyplot state)."""
    from matplotlib.figure import Figure

    with figure_style():
        fig = Figure(figsize=(width_in, height_in))
        axes = fig.subplots(nrows, ncols, squeeze=False, **kwargs)
    return fig, axes


def mean_sd_band(ax, x, mean, sd, *, color, label=None, alpha=0.2):
    """Draw a mean line with a +-1 SD band."""
    ax.fill_between(x, mean - sd, mean + sd, color=color, alpha=alpha, linewidth=0)
    ax.plot(x, mean, color=color, label=label)


#: OpenType tables left out of the TrueType subsets embedded in a PDF (see :func:`_lean_pdf_font_subsets`).
PDF_DROPPED_FONT_TABLES = ("GPOS", "GSUB", "GDEF", "MATH")


@contextlib.contextmanager
def _lean_pdf_font_subsets():
    """Embed the (Type 42) font subsets of a PDF without their OpenType layout tables.

    A PDF places every glyph where matplotlib put it; viewers never apply a font's
    positioning or substitution tables, so embedding them changes nothing on the page,
    while subsetting them is about a third of the time a figure takes to save
    (``benchmarks/bench_figures.py``).  matplotlib has no option for it: its subsetting
    builds ``fontTools.subset.Options`` itself, so the tables are added to the dropped
    ones for the duration of one save, and put back afterwards.
    """
    from fontTools import subset

    original = subset.Options.__init__

    def lean(self, **kwargs):
        original(self, **kwargs)
        self.drop_tables = [*self.drop_tables, *PDF_DROPPED_FONT_TABLES]

    subset.Options.__init__ = lean
    try:
        yield
    finally:
        subset.Options.__init__ = original


def save_figure(fig, pdf_path: Path, png_path: Path | None = None) -> None:
    """Save a figure as vector PDF and 200-dpi PNG (deterministic PDF metadata).

    Text in the PDF is TrueType (Type 42, ``pdf.fonttype``), as journals ask, embedded as
    subsets without OpenType layout tables (:func:`_lean_pdf_font_subsets`).
    """
    with figure_style(), _lean_pdf_font_subsets():
        fig.savefig(pdf_path, metadata={"CreationDate": None, "Creator": "gaitstats", "Producer": None})
        if png_path is not None:
            # the PNG keeps the layout solved for the PDF: solving it again costs ~0.3 s a figure
            engine = fig.get_layout_engine()
            fig.set_layout_engine("none")
            try:
                fig.savefig(png_path, dpi=200, metadata={"Software": None})
            finally:
                fig.set_layout_engine(engine)
