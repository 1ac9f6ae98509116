"""gaitstats.figures._style: how figures are saved (savefig, deterministic bytes, one layout for PDF and PNG)."""

import io
import re
import zlib

import numpy as np
import pytest

from gaitstats.figures._style import PNG_DPI, figure_style, new_figure, save_figure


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
    """Regular, bold and math text, and characters beyond code 255 (a second font subset)."""
    fig, axes = new_figure(1, 2, width_in=4, height_in=2.3)
    axes[0, 0].plot([0, 1], [0, -1], label=r"fit $\theta_{ref}$ ± 1 SD")
    axes[0, 0].set_xlabel("Gait cycle [%]")
    axes[0, 0].set_title("A", fontweight="bold")
    axes[0, 1].set_ylabel("Ankle angle [°] " + extra_text)
    axes[0, 0].legend()
    return fig


def test_pdf_embeds_truetype_fonts_and_no_date(tmp_path):
    save_figure(_labelled_figure("∮"), tmp_path / "f.pdf")
    pdf = (tmp_path / "f.pdf").read_bytes()
    assert b"/Subtype /Type3" not in pdf and b"/CIDFontType2" in pdf   # Type 42: TrueType, as journals ask
    assert len(_embedded_fonts(pdf)) >= 2                               # DejaVu Sans (+ bold, math)
    assert b"CreationDate" not in pdf and b"/Producer" not in pdf


def test_the_same_figure_gives_the_same_bytes(tmp_path):
    for name in ("one", "two"):
        save_figure(_labelled_figure(), tmp_path / f"{name}.pdf", tmp_path / f"{name}.png")
    for ext in ("pdf", "png"):
        assert (tmp_path / f"one.{ext}").read_bytes() == (tmp_path / f"two.{ext}").read_bytes()
    assert b"matplotlib" not in (tmp_path / "one.png").read_bytes()   # no version in the PNG's metadata


@pytest.mark.parametrize("layout", ["constrained", None])
def test_save_figure_leaves_the_layout_engine_as_it_was(tmp_path, layout):
    fig = _labelled_figure()
    if layout is None:
        fig.set_layout_engine("none")
        fig.set_layout_engine(None)
    engine = fig.get_layout_engine()
    save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    assert fig.get_layout_engine() is engine and fig.dpi == 100


def test_png_is_the_pdfs_layout_at_200_dpi(tmp_path):
    """The PNG keeps the layout solved for the PDF: the pixels savefig gives with that layout frozen."""
    from PIL import Image

    ours = _labelled_figure()
    save_figure(ours, tmp_path / "ours.pdf", tmp_path / "ours.png")
    reference = _labelled_figure()
    with figure_style():
        reference.savefig(tmp_path / "ref.pdf")
        reference.set_layout_engine("none")
        reference.savefig(tmp_path / "ref.png", dpi=PNG_DPI)
    with Image.open(tmp_path / "ours.png") as a, Image.open(tmp_path / "ref.png") as b:
        assert a.size == (4 * PNG_DPI, round(2.3 * PNG_DPI))
        assert round(a.info["dpi"][0]) == PNG_DPI
        assert np.array_equal(np.asarray(a.convert("RGBA")), np.asarray(b.convert("RGBA")))
