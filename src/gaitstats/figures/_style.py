"""Shared, print-ready styling of gaitstats figures."""

from __future__ import annotations

import contextlib
from pathlib import Path

__all__ = ["COLORS", "figure_style", "mean_sd_band", "new_figure", "save_figure", "warm_up"]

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
    # Titles at the top of their axes, where matplotlib's automatic placement puts them in every
    # thesis figure (no top ticks, top x labels, y offset texts or insets above an axes: the PDFs
    # and PNGs are byte-identical, tests/test_figures_style.py); automatic placement measures every
    # titled axes' y axis again at each layout pass and draw, 0.02-0.14 s a figure.
    "axes.titley": 1.0,
    # what save_figure's one-draw PDF and PNG (_write_pdf, _write_png) assume of savefig:
    # the figure's own colours, the whole figure; a user's matplotlibrc cannot change them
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

#: zlib level of the PNG: level 3 writes the figures' PNGs twice as fast as matplotlib's 6,
#: and 5 % smaller (``benchmarks/bench_figures.py``); the pixels are the same at any level.
PNG_COMPRESS_LEVEL = 3


#: The PDF's metadata: no dates, so that the same figure gives the same bytes.
PDF_METADATA = {"CreationDate": None, "Creator": "gaitstats", "Producer": None}


def save_figure(fig, pdf_path: Path, png_path: Path | None = None) -> None:
    """Save a figure as vector PDF and 200-dpi PNG (deterministic metadata).

    Text in the PDF is TrueType (Type 42, ``pdf.fonttype``), as journals ask, embedded as
    subsets without OpenType layout tables (:func:`gaitstats.figures._fonts.pdf_font_subsets`).
    The figure's layout is solved once, for the PDF (:func:`_write_pdf`), and the PNG keeps it
    (:func:`_write_png`): solving it again costs ~0.3 s a figure.  The files are those
    ``fig.savefig`` writes in the style, the PDF byte for byte and the PNG pixel for pixel
    (``tests/test_figures_style.py``), in about half the time.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; left as it was (layout engine, canvas, dpi).
    pdf_path : Path
        The PDF to write.
    png_path : Path, optional
        The PNG to write next to it (:data:`PNG_DPI`).
    """
    engine = fig.get_layout_engine()
    try:
        _save_pdf(fig, Path(pdf_path))
        if png_path is not None:
            _save_png(fig, Path(png_path))
    finally:
        if fig.get_layout_engine() is not engine:   # frozen by _write_pdf: the figure's own engine back
            fig.set_layout_engine(engine)


def _save_pdf(fig, path) -> None:
    """The PDF of :func:`save_figure`, in the style and with its font subsets (path or file object)."""
    from ._fonts import pdf_font_subsets

    with figure_style(), pdf_font_subsets():
        _write_pdf(fig, path)


def _save_png(fig, path) -> None:
    """The PNG of :func:`save_figure` (after :func:`_save_pdf`, whose layout it keeps), in the style."""
    with figure_style():
        _write_png(fig, path, dpi=PNG_DPI)


def _write_pdf(fig, path) -> None:
    """Solve the layout with a PDF renderer, freeze it, and print the PDF in one draw.

    ``fig.savefig`` draws the figure twice: once without rendering, for the layout engine,
    and once to print.  The layout is all the first draw is needed for, so here the engine
    runs on its own, as it runs inside that draw (a PDF renderer, the figure at 72 dpi),
    and the page is printed with the layout frozen, as ``savefig`` prints it (the figure at
    ``savefig.dpi``, which only the resolution of rasterised artists depends on, and the
    canvas "saving", which draws animated artists too).  Leaves the figure's layout frozen
    ("none") if it had an engine; :func:`save_figure` restores it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : Path or file object
    """
    import matplotlib
    from matplotlib.backends.backend_pdf import FigureCanvasPdf

    canvas, screen_dpi = fig.canvas, fig.dpi
    pdf = FigureCanvasPdf(fig)   # the figure's canvas for now, as savefig's own PDF canvas is
    pdf._is_saving = True        # as savefig's (the flag is matplotlib's own, set by print_figure)
    try:
        engine = fig.get_layout_engine()
        if engine is not None:
            fig.dpi = 72
            engine.execute(fig)   # with fig._get_renderer(): this canvas's PDF renderer
            fig.set_layout_engine("none")
        dpi = matplotlib.rcParams["savefig.dpi"]
        fig.dpi = screen_dpi if dpi == "figure" else dpi
        pdf.print_pdf(path, metadata=PDF_METADATA)
    finally:
        fig.dpi = screen_dpi
        fig.set_canvas(canvas)


def _write_png(fig, path, *, dpi: float) -> None:
    """Write the figure's Agg pixels as PNG: RGB where every pixel is opaque, else RGBA.

    The pixels are those of ``fig.savefig(path, dpi=dpi)`` with the layout frozen
    (``tests/test_figures_style.py``), drawn once: ``savefig`` first draws the whole
    figure without rendering whenever the figure has a layout engine, which it still has
    when the layout is frozen ("none" leaves a placeholder engine), so a PNG cost two
    draws.  A figure on its opaque face colour has alpha 255 everywhere, and its RGB PNG
    holds the same pixels in three quarters of the data; with :data:`PNG_COMPRESS_LEVEL`
    it is encoded in half the time.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : Path or file object
    dpi : float
    """
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    canvas, screen_dpi = fig.canvas, fig.dpi
    agg = FigureCanvasAgg(fig)   # becomes the figure's canvas, as savefig's own Agg canvas does
    agg._is_saving = True        # as savefig's: animated artists are drawn
    fig.dpi = dpi
    try:
        agg.draw()
        rgba = np.asarray(agg.buffer_rgba())
        opaque = bool((rgba[..., 3] == 255).all())
        # uint8 (h, w, 3) is RGB to Pillow, (h, w, 4) RGBA
        image = Image.fromarray(np.ascontiguousarray(rgba[..., :3]) if opaque else rgba.copy())
    finally:
        fig.dpi = screen_dpi
        fig.set_canvas(canvas)
    image.save(path, format="png", dpi=(dpi, dpi), compress_level=PNG_COMPRESS_LEVEL)


def warm_up():
    """Do, once in a process that forks the figure jobs, what each job's first figure would.

    ``gaitstats.workflow.worker`` runs it while no job is waiting (:data:`WARM_UP
    <gaitstats.workflow.worker.WARM_UP>`), so each fork finds it done: the reduced fonts
    (:func:`gaitstats.figures._fonts.warm_up`), the figure modules imported, and a small
    figure in the style (:func:`_warm_up_figure`) saved as PDF and PNG into memory, which
    builds matplotlib's mathtext parser, PDF backend and font objects.  Nothing it does
    changes a figure's bytes (``tests/test_worker.py`` compares a run's products with and
    without the worker), and no step leaves the style's rcParams set for a job forked
    after it.  A generator: one step a ``next``.

    Yields
    ------
    str
        What the step did.
    """
    import importlib
    import io

    from . import catalog
    from ._fonts import warm_up as warm_fonts

    yield from warm_fonts()
    for module in dict.fromkeys(spec.module for spec in catalog.FIGURES):
        importlib.import_module(f"gaitstats.figures.{module}")
    yield "figure modules"
    fig = _warm_up_figure()
    _save_pdf(fig, io.BytesIO())
    yield "PDF"
    _save_png(fig, io.BytesIO())
    yield "PNG"


def _warm_up_figure():
    """A small figure with what the thesis figures hold: regular, bold and math text, a legend, a band, error bars."""
    import numpy as np

    fig, axes = new_figure(1, 2, width_in=4.0, height_in=2.5)
    with figure_style():
        mean_sd_band(axes[0, 0], np.array([0.0, 50.0, 100.0]), np.array([0.0, -1.0, 0.5]),
                     np.array([0.2, 0.3, 0.2]), color=COLORS[0], label=r"$\theta_{ref}$ ± 1 SD")
        axes[0, 0].set_title("A", loc="left", fontweight="bold")
        axes[0, 0].set_xlabel("Gait cycle [%]")
        axes[0, 0].legend()
        axes[0, 1].errorbar([1, 2], [1.0, 2.0], yerr=[0.1, 0.2], fmt="o", color=COLORS[1])
        axes[0, 1].set_ylabel(r"Stiffness $K$ [N·m/rad]")
    return fig
