"""Shared, print-ready styling of gaitstats figures."""

from __future__ import annotations

import contextlib
from pathlib import Path

__all__ = ["COLORS", "PNG_DPI", "figure_style", "mean_sd_band", "new_figure", "save_figure"]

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
    # savefig: the figure's own colours, the whole figure; a user's matplotlibrc cannot change them
    "savefig.facecolor": "auto",
    "savefig.edgecolor": "auto",
    "savefig.transparent": False,
    "savefig.bbox": None,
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


#: Resolution of the PNG next to each PDF (what the report shows).
PNG_DPI = 200

#: zlib level of the PNG (Pillow's ``compress_level``): level 3 writes the figures' PNGs about
#: twice as fast as matplotlib's 6 and 5 % smaller; the pixels are the same at any level.
PNG_COMPRESS_LEVEL = 3

#: The PDF's metadata: no dates, so that the same figure gives the same bytes.
PDF_METADATA = {"CreationDate": None, "Creator": "gaitstats", "Producer": None}

#: The PNG's metadata: no matplotlib version, so that the bytes depend on the pixels only.
PNG_METADATA = {"Software": None}


def save_figure(fig, pdf_path: Path, png_path: Path | None = None) -> None:
    """Save a figure as vector PDF and 200-dpi PNG, in the style, with deterministic metadata.

    Text in the PDF is TrueType (Type 42, ``pdf.fonttype``), as journals ask.  Both files are
    written by ``fig.savefig``; neither holds a date, so the same figure gives the same bytes.
    The PNG keeps the layout solved for the PDF (at the PDF's 72 points per inch), so that both
    files show one and the same layout; the figure's layout engine is restored afterwards.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    pdf_path : Path
        The PDF to write.
    png_path : Path, optional
        The PNG to write next to it (:data:`PNG_DPI`).
    """
    engine = fig.get_layout_engine()
    try:
        with figure_style():
            fig.savefig(pdf_path, format="pdf", metadata=PDF_METADATA)
            if png_path is not None:
                fig.set_layout_engine("none")   # the PDF's layout, frozen
                fig.savefig(png_path, format="png", dpi=PNG_DPI, metadata=PNG_METADATA,
                            pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    finally:   # outside the style, whose rcParams would give an engine to a figure that had none
        if fig.get_layout_engine() is not engine:
            fig.set_layout_engine(engine)
