"""gaitstats.figures._style and _fonts: how figures are saved."""

import contextlib
import io
import re
import zlib

import matplotlib.ticker
import numpy as np
import pytest

from gaitstats.figures import _fonts
from gaitstats.figures._fonts import PDF_DROPPED_FONT_TABLES
from gaitstats.figures._style import PDF_METADATA, figure_style, new_figure, save_figure


def _embedded_fonts(pdf: bytes):
    """The TrueType font programs (FontFile2 streams) of a PDF written by matplotlib."""
    from fontTools.ttLib import TTFont

    fonts = []
    for number in re.findall(rb"/FontFile2 (\d+) 0 R", pdf):
        start = re.search(rb"\n" + number + rb" 0 obj\n.*?stream\n", pdf, re.S).end()
        end = pdf.index(b"endstream", start)
        fonts.append(TTFont(io.BytesIO(zlib.decompress(pdf[start:end]))))
    return fonts


def _labelled_figure(extra_text=""):
    """Regular, bold and math text, and characters beyond code 255 (second subset)."""
    fig, axes = new_figure(1, 2, width_in=4, height_in=2.3)
    axes[0, 0].plot([0, 1], [0, -1], label=r"fit $\theta_{ref}$ ± 1 SD")
    axes[0, 0].set_xlabel("Gait cycle [%]")
    axes[0, 0].set_title("A", fontweight="bold")
    axes[0, 1].set_ylabel("Ankle angle [°] " + extra_text)
    axes[0, 0].legend()
    return fig


def _patched_state():
    from fontTools import subset
    from matplotlib.backends import _backend_pdf_ps

    return subset.load_font, subset.Options.__init__, _backend_pdf_ps.get_glyphs_subset


@contextlib.contextmanager
def _fonttools_drop_tables():
    """The layout tables dropped the way fontTools' own options drop them (the reference)."""
    from fontTools import subset

    original = subset.Options.__init__

    def drop(self, **kwargs):
        original(self, **kwargs)
        self.drop_tables = [*self.drop_tables, *PDF_DROPPED_FONT_TABLES]

    subset.Options.__init__ = drop
    try:
        yield
    finally:
        subset.Options.__init__ = original


def _pdf_bytes(tmp_path, fig, name):
    path = tmp_path / f"{name}.pdf"
    save_figure(fig, path)
    return path.read_bytes()


def test_pdf_embeds_truetype_subsets_without_layout_tables(tmp_path):
    before = _patched_state()
    save_figure(_labelled_figure(), tmp_path / "f.pdf", tmp_path / "f.png")
    fonts = _embedded_fonts((tmp_path / "f.pdf").read_bytes())
    assert len(fonts) >= 3, "regular, bold and the second subset: TrueType (Type 42) fonts embedded"
    for font in fonts:
        assert "glyf" in font and not set(PDF_DROPPED_FONT_TABLES) & set(font.keys())
    assert _patched_state() == before  # fontTools and matplotlib are left as they were


def test_subsetting_is_restored_after_a_failed_save(tmp_path):
    before = _patched_state()
    fig, _ = new_figure(1, 1)
    with pytest.raises(OSError):
        save_figure(fig, tmp_path / "missing" / "f.pdf")
    assert _patched_state() == before


@pytest.mark.parametrize("extra_text", ["", "∮", "ˆ"],
                         ids=["reduced font", "glyph outside it", "glyph only a part of one in it"])
def test_subsets_from_the_reduced_font_are_the_whole_fonts(tmp_path, monkeypatch, extra_text):
    """The same PDF bytes as subsetting the whole font, with the tables dropped by fontTools."""
    assert "∮" not in _fonts.REDUCED_CHARACTERS and "ˆ" not in _fonts.REDUCED_CHARACTERS   # "ˆ" is a part of "â"
    cut = []
    real = _fonts._composed
    monkeypatch.setattr(_fonts, "_composed", lambda *a: cut.append(1) or real(*a))
    fast = _pdf_bytes(tmp_path, _labelled_figure(extra_text), "fast")
    assert cut, "no subset was cut from a reduced font"

    from fontTools import subset
    from matplotlib.backends import _backend_pdf_ps

    whole = _backend_pdf_ps.get_glyphs_subset
    with monkeypatch.context() as patch:   # the whole font, as matplotlib and fontTools do it
        patch.setattr(_fonts, "pdf_font_subsets", _fonttools_drop_tables)
        reference = _pdf_bytes(tmp_path, _labelled_figure(extra_text), "whole")
    assert subset.load_font.__module__ == "fontTools.subset" and _backend_pdf_ps.get_glyphs_subset is whole
    assert fast == reference
    if extra_text:   # the glyph outside the reduced font is embedded, with its character
        assert any(font.getBestCmap() and ord(extra_text) in font.getBestCmap() for font in _embedded_fonts(fast))


def test_a_reduced_font_is_cut_once_per_process(tmp_path):
    _pdf_bytes(tmp_path, _labelled_figure(), "one")
    reduced = dict(_fonts._REDUCED)
    assert len(reduced) >= 2   # regular and bold DejaVu Sans
    _pdf_bytes(tmp_path, _labelled_figure(), "two")
    assert all(_fonts._REDUCED[key] is font for key, font in reduced.items())
    for font in reduced.values():
        assert 250 < len(font.glyph_ids) < 400   # the reduced characters, not the font's 6,000 glyphs


def _matplotlib_png(fig, path):
    """matplotlib's own PNG of a saved figure, with the layout solved for its PDF (as save_figure)."""
    fig.set_layout_engine("none")
    with figure_style():
        fig.savefig(path, dpi=200, metadata={"Software": None})


#: Axes whose ticks depend on more than a plain axis's: where a save that draws once (save_figure)
#: could part from savefig's two draws, and where a memo of the ticks went wrong (benchmarks/README.md).
_TICK_CASES = ["colorbar", "log and minor ticks", "offset text", "twin axes", "inset", "equal aspect",
               "equal aspect by the limits", "auto nbins", "shared inset", "polar",
               "shared formatter, aligned labels", "3d, ticks on both edges"]


def _with_extra(fig, extra):
    """``_labelled_figure`` with one more thing drawn (the cases of the savefig tests)."""
    ax = fig.axes[1]
    if extra == "rasterised":   # drawn at savefig.dpi into the PDF: the dpi the page is printed at
        ax.imshow(np.arange(12.0).reshape(3, 4), rasterized=True)
    elif extra == "animated":   # drawn only by a canvas that is saving
        ax.plot([0, 1], [1, 0], animated=True)
    elif extra == "no layout engine":
        fig.set_layout_engine("none")
        fig.set_layout_engine(None)
        assert fig.get_layout_engine() is None
    elif extra == "colorbar":   # an axes of its own, placed by its own locator at each draw
        fig.colorbar(ax.imshow(np.arange(12.0).reshape(3, 4)), ax=ax, label="K [N·m/rad]")
    elif extra == "log and minor ticks":
        ax.plot([1, 10, 1000], [0.5, 20, 3e4])
        ax.set_yscale("log")
        ax.minorticks_on()
    elif extra == "offset text":   # a y offset (+1.0002e3) and an exponent on x, above and beside the axes
        ax.plot([1.5e-5, 3e-5], [1000.2, 1000.21])
    elif extra == "twin axes":
        ax.plot([0, 1], [0, 1])
        ax.twinx().plot([0, 1], [300, -7], color="C1")
    elif extra == "inset":
        ax.plot([0, 10], [0, 5])
        ax.inset_axes([0.55, 0.55, 0.4, 0.4]).plot([0, 1], [1, 0])
    elif extra == "equal aspect":   # the active position shrinks at each draw (apply_aspect)
        ax.plot([0, 4], [0, 1])
        ax.set_aspect("equal")
    elif extra == "equal aspect by the limits":   # the axes keep their box, their view limits change at each draw
        ax.plot([0, 4], [0, 1])
        ax.set_aspect("equal", adjustable="datalim")
    elif extra == "auto nbins":   # how many ticks depends on the axes' size, which the layout changes
        ax.set_ylabel("A label long enough to narrow the axes when constrained layout makes room " * 2)
        ax.plot([0, 0.37], [0, 1.23])
    elif extra == "shared inset":   # a shared locator gives as many ticks as its owner's axes has room for
        ax.set_xlabel("\n".join(["A label of several lines"] * 8))
        ax.plot([0, 10], [0, 5])
        fig.axes[0].inset_axes([0.05, 0.1, 0.2, 0.6], transform=fig.transFigure, sharey=ax)
    elif extra == "polar":   # its locators wrap the axis without an axes of their own
        fig.add_axes([0.6, 0.55, 0.35, 0.4], projection="polar").plot([0, 3], [1, 2])
    elif extra == "shared formatter, aligned labels":   # one formatter's offset, set by each axis in turn
        formatter = matplotlib.ticker.ScalarFormatter()
        for axes, limits in zip(fig.axes[:2], [(1000.2, 1000.21), (1000.0, 1000.3)]):
            axes.set_xlim(*limits)
            axes.xaxis.set_major_formatter(formatter)
        fig.align_xlabels()
    elif extra == "3d, ticks on both edges":   # the same tick objects measured at each edge in turn
        fig.axes[1].remove()
        ax = fig.add_subplot(1, 2, 2, projection="3d")
        ax.plot([0, 1e3], [0, 1], [0, 1e-3])
        ax.zaxis.set_ticks_position("both")
    return fig


@pytest.mark.parametrize("extra", ["", "rasterised", "animated", "no layout engine", *_TICK_CASES])
def test_pdf_is_the_one_savefig_writes(tmp_path, extra):
    """The layout solved on its own and one draw give savefig's bytes (savefig draws twice)."""
    def figure():
        return _with_extra(_labelled_figure(), extra)

    ours = _pdf_bytes(tmp_path, figure(), "ours")
    reference = figure()   # built as that one: its labels take the style's sizes from new_figure only
    with figure_style(), _fonts.pdf_font_subsets():
        reference.savefig(tmp_path / "savefig.pdf", metadata=PDF_METADATA)
    assert ours == (tmp_path / "savefig.pdf").read_bytes()
    assert (b"/Subtype /Image" in ours) == (extra in ("rasterised", "colorbar"))   # the colorbar is of an image


@pytest.mark.parametrize("layout", ["constrained", None])
def test_save_figure_leaves_the_figure_as_it_was(tmp_path, layout):
    fig = _labelled_figure()
    if layout is None:
        fig.set_layout_engine("none")
        fig.set_layout_engine(None)
    engine, canvas = fig.get_layout_engine(), fig.canvas
    save_figure(fig, tmp_path / "one.pdf", tmp_path / "f.png")
    assert fig.get_layout_engine() is engine and fig.canvas is canvas and fig.dpi == 100
    if layout is None:   # saved again, the same file (a constrained layout starts from its last solution,
        save_figure(fig, tmp_path / "two.pdf")   # in savefig too, so there a second save may differ)
        assert (tmp_path / "one.pdf").read_bytes() == (tmp_path / "two.pdf").read_bytes()


def test_a_figure_saved_twice_is_the_one_savefig_writes_the_second_time(tmp_path):
    """A constrained layout starts from its last solution, so a second save may differ from the first: it is
    still savefig's second save (here the axes move A, B, A with their ticks changed at B, which a memo of
    the ticks by place got wrong; benchmarks/README.md)."""
    def figure():
        fig, axes = new_figure(1, 1, width_in=1.0, height_in=2.0)
        axes[0, 0].plot([0, 3.1], [0, 1.55])
        axes[0, 0].tick_params(axis="x", labelrotation=90)
        return fig

    ours = figure()
    save_figure(ours, tmp_path / "ours-1.pdf")
    save_figure(ours, tmp_path / "ours-2.pdf")
    reference = figure()
    with figure_style(), _fonts.pdf_font_subsets():
        for name in ("savefig-1.pdf", "savefig-2.pdf"):
            reference.savefig(tmp_path / name, metadata=PDF_METADATA)
    for name in ("1.pdf", "2.pdf"):
        assert (tmp_path / f"ours-{name}").read_bytes() == (tmp_path / f"savefig-{name}").read_bytes()


def _pixels(path):
    from PIL import Image

    with Image.open(path) as image:
        return image.mode, image.info.get("dpi"), np.asarray(image.convert("RGBA"))


@pytest.mark.parametrize("extra", ["", *_TICK_CASES])
def test_png_has_matplotlibs_pixels_as_rgb(tmp_path, extra):
    fig = _with_extra(_labelled_figure(), extra)
    save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    _matplotlib_png(fig, tmp_path / "matplotlib.png")
    mode, dpi, ours = _pixels(tmp_path / "f.png")
    ref_mode, ref_dpi, reference = _pixels(tmp_path / "matplotlib.png")
    assert (mode, ref_mode) == ("RGB", "RGBA") and dpi == ref_dpi
    assert ours.shape == reference.shape == (460, 800, 4)   # 4 x 2.3 in at 200 dpi (2.3 * 200 = 459.99...)
    assert fig.dpi == 100 and type(fig.canvas).__name__ == "FigureCanvasBase"   # the figure is left as it was
    np.testing.assert_array_equal(ours, reference)


def test_png_of_a_transparent_figure_keeps_its_alpha(tmp_path):
    fig = _labelled_figure()
    fig.patch.set_alpha(0.0)
    save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    _matplotlib_png(fig, tmp_path / "matplotlib.png")
    mode, _, ours = _pixels(tmp_path / "f.png")
    _, _, reference = _pixels(tmp_path / "matplotlib.png")
    assert mode == "RGBA" and reference[..., 3].min() == 0
    np.testing.assert_array_equal(ours, reference)


def test_the_warm_up_cuts_the_reduced_fonts_the_figures_use(tmp_path, monkeypatch):
    monkeypatch.setattr(_fonts, "_REDUCED", {})
    warmed = list(_fonts.warm_up())
    assert len(warmed) == 3 and len(_fonts._REDUCED) == 3   # regular, bold, oblique
    before = dict(_fonts._REDUCED)
    _pdf_bytes(tmp_path, _labelled_figure(), "warm")   # text, bold title, math italic
    assert _fonts._REDUCED == before, "a figure needed a font the warm-up did not cut"
    assert _patched_state()[0].__module__ == "fontTools.subset"


def test_the_figure_warm_up_in_a_fresh_process():
    """What the worker's forks inherit: fonts, figure modules, the PDF backend; no thread, no style."""
    import os
    import subprocess
    import sys

    from gaitstats.workflow import worker

    code = ("import sys, matplotlib\n"
            "from gaitstats.figures import _fonts, _style, catalog\n"
            "from gaitstats.workflow import worker\n"
            "default = dict(matplotlib.rcParams)\n"
            "steps = []\n"
            "for step in _style.warm_up():\n"
            "    steps.append(step)\n"
            "    changed = [k for k, v in default.items() if matplotlib.rcParams[k] != v]\n"
            "    assert not changed, (step, changed)   # a job forked now would draw in the style\n"
            "assert steps[-3:] == ['figure modules', 'PDF', 'PNG'], steps\n"
            "assert len(_fonts._REDUCED) == 3\n"
            "missing = [s.module for s in catalog.FIGURES if 'gaitstats.figures.' + s.module not in sys.modules]\n"
            "assert not missing and 'matplotlib.backends.backend_pdf' in sys.modules, missing\n"
            "assert worker._other_threads() == [], worker._other_threads()\n")
    env = dict(os.environ, **{name: "1" for name in worker._THREAD_VARIABLES},   # as worker.start sets them
               **{worker._ARROW_JEMALLOC: "background_thread:false"})
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr


def test_titles_sit_where_matplotlib_would_place_them_in_every_thesis_figure(tiny_run, tmp_path, monkeypatch):
    """The style fixes axes.titley at 1.0 (no automatic placement, which re-measures each titled axes'
    y axis): every figure of a run must be byte for byte the one automatic placement gives, so a figure
    that gets a y offset text, top ticks or an inset above its axes (where a title would move) fails here."""
    import importlib

    import pandas as pd

    from gaitstats.figures import _style, catalog

    work, _ = tiny_run
    monkeypatch.chdir(work)   # the catalog names inputs relative to the project folder
    drawn = [spec for spec in catalog.FIGURES if (work / catalog.figure_files(spec)["pdf"]).exists()]
    assert len(drawn) >= 8, [spec.name for spec in drawn]

    def pdf(spec, titley):
        mod = importlib.import_module(f"gaitstats.figures.{spec.module}")
        data = mod.figure_data({n: pd.read_csv(p) for n, p in catalog.figure_inputs(spec).items()} or None)
        monkeypatch.setitem(_style._RC, "axes.titley", titley)
        out = io.BytesIO()
        _style._save_pdf(mod.build(data), out)
        return out.getvalue()

    moved = [spec.name for spec in drawn if pdf(spec, 1.0) != pdf(spec, None)]
    assert moved == []
