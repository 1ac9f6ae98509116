"""TrueType font subsets for the PDF figures: the same bytes, cut from a small font.

A PDF with Type 42 text embeds, for every font it uses, a subset holding only the glyphs
on its pages.  matplotlib cuts each subset from the whole font file with fontTools, which
first parses the font's tables in pure Python: for DejaVu Sans (6,000 glyphs) that is
about 0.05 s, paid two to four times a figure (each font, and a second subset for
character codes beyond 255), while the subsetting proper takes a few milliseconds.

:func:`pdf_font_subsets` makes that parse cheap without changing a byte of the PDF:

* each font is reduced once per process to the glyphs of :data:`REDUCED_CHARACTERS`
  (the characters a figure label can reasonably hold) with matplotlib's own subsetting
  options, and kept in memory (:func:`_reduced_font`);
* a figure's subset is then cut from that reduced font, whose glyphs, outlines, hinting
  and names are the whole font's, so the subset is the one the whole font gives
  (``tests/test_figures_style.py`` compares the bytes);
* a figure with a glyph the reduced font was not cut for (a character outside
  :data:`REDUCED_CHARACTERS`, even one whose glyph the reduced font holds as a part of
  another, such as the circumflex of "â") is subset from the whole font, as before.

The reduced fonts need matplotlib's glyph-id subsetting (``SubsetResults``, matplotlib
3.11); with an older matplotlib only the layout tables are dropped.

It also leaves the OpenType layout tables (GSUB, GPOS, GDEF, MATH) out of every subset: a
PDF places each glyph where matplotlib put it, and no viewer applies them.  matplotlib has
no option for either, so both are patched in for the duration of one save.
"""

from __future__ import annotations

import contextlib
import io
import os
from dataclasses import dataclass

__all__ = ["PDF_DROPPED_FONT_TABLES", "REDUCED_CHARACTERS", "pdf_font_subsets", "warm_up"]

#: OpenType tables left out of the TrueType subsets embedded in a PDF.
PDF_DROPPED_FONT_TABLES = ("GPOS", "GSUB", "GDEF", "MATH")

#: The characters of the reduced fonts: printable ASCII, Latin-1, Greek, dashes and quotes,
#: the common mathematical signs and arrows, and the f-ligatures matplotlib's text shaping uses.
REDUCED_CHARACTERS = "".join(
    [chr(c) for c in range(0x20, 0x7F)]
    + [chr(c) for c in range(0xA0, 0x100)]
    + [chr(c) for c in range(0x391, 0x3AA) if c != 0x3A2]
    + [chr(c) for c in range(0x3B1, 0x3CA)]
    + list("ϑϕϵ–—‘’“”•…′″‰€−∓×÷∙√∞∝∂∆∇∑∏∫≈≠≡≤≥←↑→↓↔⇒∈∉∩∪∘⊥∥ℓ") + [chr(c) for c in range(0xFB00, 0xFB05)]
)


@dataclass(frozen=True)
class ReducedFont:
    """One font reduced to :data:`REDUCED_CHARACTERS` (in memory).

    Attributes
    ----------
    data : bytes
        The reduced font file (TrueType, without the dropped tables).
    glyph_ids : dict of int to int
        Glyph id in the whole font -> glyph id in the reduced one, for the glyphs of
        :data:`REDUCED_CHARACTERS` only (not the parts of composite glyphs the reduced
        font also holds, whose characters its cmap lacks).
    face_index : int
        Always 0 (the face a collection's subset keeps); read by matplotlib.
    """

    data: bytes
    glyph_ids: dict
    face_index: int = 0


_REDUCED: dict[tuple[str, int], ReducedFont] = {}


def _font_key(fontfile) -> tuple[str, int]:
    """The cache key of a font: its file and the face in it (a TrueType collection holds several)."""
    return os.fspath(fontfile), getattr(fontfile, "face_index", 0)


def _load_font_lean(load_font):
    """``fontTools.subset.load_font`` that reads :class:`ReducedFont` and drops the layout tables.

    The tables are removed as the font is loaded, not through ``Options.drop_tables``:
    fontTools decompiles GSUB, GPOS and GDEF to normalise their formats before it applies
    ``drop_tables``, and a reduced font would carry them otherwise.
    """

    def lean(font_file, options, *args, **kwargs):
        if isinstance(font_file, ReducedFont):
            font_file = io.BytesIO(font_file.data)
        font = load_font(font_file, options, *args, **kwargs)
        # fontTools drops the legacy 'kern' table of a font that has GPOS; keep doing so
        dropped = (*PDF_DROPPED_FONT_TABLES, "kern") if "GPOS" in font else PDF_DROPPED_FONT_TABLES
        for tag in dropped:
            if tag in font:  # the table directory: nothing is decompiled
                del font[tag]
        return font

    lean.gaitstats_lean = True
    return lean


def _reduced_font(fontfile, get_glyphs_subset) -> ReducedFont:
    """The font of ``fontfile`` reduced to :data:`REDUCED_CHARACTERS`, cut once per process.

    Parameters
    ----------
    fontfile : matplotlib FontPath or str
        The whole font.
    get_glyphs_subset : callable
        matplotlib's own subsetting function (``_backend_pdf_ps.get_glyphs_subset``); the
        lean loader is put in place around it here.

    Returns
    -------
    ReducedFont
    """
    key = _font_key(fontfile)
    reduced = _REDUCED.get(key)
    if reduced is None:
        from matplotlib.backends import _backend_pdf_ps
        from matplotlib.ft2font import FT2Font

        charmap = FT2Font(key[0], face_index=key[1]).get_charmap()
        glyphs = {charmap[ord(c)] for c in REDUCED_CHARACTERS if ord(c) in charmap}
        with _lean_loading(), get_glyphs_subset(fontfile, glyphs) as result:
            data = _backend_pdf_ps.font_as_file(result.font).getvalue()
            reduced = ReducedFont(data, {g: result.glyph_index_map[g] for g in glyphs})
        _REDUCED[key] = reduced
    return reduced


def _subset_from_reduced(get_glyphs_subset):
    """matplotlib's ``get_glyphs_subset``, cutting from the reduced font where it holds the glyphs."""

    def subset(fontfile, glyphs):
        glyphs = set(glyphs)
        reduced = _reduced_font(fontfile, get_glyphs_subset)
        if not glyphs <= reduced.glyph_ids.keys():
            return get_glyphs_subset(fontfile, glyphs)
        return _composed(get_glyphs_subset(reduced, {reduced.glyph_ids[g] for g in glyphs}), reduced)

    return subset


@contextlib.contextmanager
def _composed(results, reduced: ReducedFont):
    """The subset of the reduced font, its glyph ids mapped back to the whole font's."""
    from matplotlib.backends._backend_pdf_ps import SubsetResults

    with results as result:
        index = result.glyph_index_map
        yield SubsetResults(result.font, {whole: index[mid] for whole, mid in reduced.glyph_ids.items()
                                          if mid in index})


@contextlib.contextmanager
def _lean_loading():
    """Inside the block, fontTools loads fonts without their layout tables (:func:`_load_font_lean`)."""
    from fontTools import subset as ft_subset

    load_font = ft_subset.load_font
    if getattr(load_font, "gaitstats_lean", False):   # already inside such a block
        yield
        return
    ft_subset.load_font = _load_font_lean(load_font)
    try:
        yield
    finally:
        ft_subset.load_font = load_font


@contextlib.contextmanager
def pdf_font_subsets():
    """Inside the block, matplotlib's PDF font subsets are cut lean and from reduced fonts."""
    from matplotlib.backends import _backend_pdf_ps

    get_glyphs_subset = _backend_pdf_ps.get_glyphs_subset
    with _lean_loading():
        if _glyph_id_subsetting():
            _backend_pdf_ps.get_glyphs_subset = _subset_from_reduced(get_glyphs_subset)
        try:
            yield
        finally:
            _backend_pdf_ps.get_glyphs_subset = get_glyphs_subset


def _glyph_id_subsetting() -> bool:
    """Whether matplotlib subsets fonts by glyph id with ``SubsetResults`` (3.11), as the reduced fonts need."""
    from matplotlib.backends import _backend_pdf_ps

    return hasattr(_backend_pdf_ps, "SubsetResults") and hasattr(_backend_pdf_ps, "font_as_file")


#: The faces of the figure style's font that the figures use: text, bold panel letters and
#: titles, and mathtext's italic (``mathtext.fontset: dejavusans``).
WARM_FACES = (("normal", "normal"), ("bold", "normal"), ("normal", "oblique"))


def warm_up():
    """Cut the reduced fonts of :data:`WARM_FACES` in the figure style, one font a step.

    For a process that forks the figure jobs (``gaitstats.workflow.worker``): each fork
    then finds them cut, instead of paying ~0.05 s a font in its first figure.  A
    generator, so that the caller can serve a job between two fonts.

    Yields
    ------
    str
        The font file just reduced.
    """
    from matplotlib import font_manager
    from matplotlib.backends import _backend_pdf_ps

    from ._style import figure_style

    if not _glyph_id_subsetting():
        return
    with figure_style():
        fonts = dict.fromkeys(font_manager.findfont(font_manager.FontProperties(weight=weight, style=style))
                              for weight, style in WARM_FACES)
    for fontfile in fonts:
        _reduced_font(fontfile, _backend_pdf_ps.get_glyphs_subset)
        yield os.fspath(fontfile)
