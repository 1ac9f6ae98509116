"""gaitstats.figures._style: how figures are saved."""

import io
import re
import zlib

import pytest

from gaitstats.figures._style import PDF_DROPPED_FONT_TABLES, new_figure, save_figure


def _embedded_fonts(pdf: bytes):
    """The TrueType font programs (FontFile2 streams) of a PDF written by matplotlib."""
    from fontTools.ttLib import TTFont

    fonts = []
    for number in re.findall(rb"/FontFile2 (\d+) 0 R", pdf):
        start = re.search(rb"\n" + number + rb" 0 obj\n.*?stream\n", pdf, re.S).end()
        end = pdf.index(b"endstream", start)
        fonts.append(TTFont(io.BytesIO(zlib.decompress(pdf[start:end]))))
    return fonts


def test_pdf_embeds_truetype_subsets_without_layout_tables(tmp_path):
    from fontTools import subset

    before = subset.Options.__init__
    fig, axes = new_figure(1, 1, width_in=3, height_in=2)
    axes[0, 0].plot([0, 1], [0, 1], label=r"fit $\theta_{ref}$")
    axes[0, 0].set_xlabel("Gait cycle [%]")
    axes[0, 0].legend()
    save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    fonts = _embedded_fonts((tmp_path / "f.pdf").read_bytes())
    assert fonts, "no TrueType (Type 42) font embedded"
    for font in fonts:
        assert "glyf" in font and not set(PDF_DROPPED_FONT_TABLES) & set(font.keys())
    assert subset.Options.__init__ is before  # fontTools is left as it was


def test_subsetting_is_restored_after_a_failed_save(tmp_path):
    from fontTools import subset

    before = subset.Options.__init__
    fig, _ = new_figure(1, 1)
    with pytest.raises(OSError):
        save_figure(fig, tmp_path / "missing" / "f.pdf")
    assert subset.Options.__init__ is before
