"""benchmarks/compare_results.py: which two results trees hold the same products (the refactoring check)."""

import io
import re
import zlib
from pathlib import Path

import pytest

from conftest import load_script
from gaitstats.figures._style import new_figure, save_figure

compare_results = load_script(Path(__file__).resolve().parents[1] / "benchmarks" / "compare_results.py",
                              "compare_results")


def _figure(label="Gait cycle [%]"):
    fig, axes = new_figure(1, 1, width_in=2.5, height_in=2.0)
    axes[0, 0].plot([0, 1], [0, 1])
    axes[0, 0].set_xlabel(label)
    return fig


def _without_layout_tables(pdf: bytes) -> bytes:
    """The PDF with GSUB / GPOS / GDEF dropped from every embedded font (what an older gaitstats wrote)."""
    from fontTools.ttLib import TTFont

    def strip(match):
        font = TTFont(io.BytesIO(zlib.decompress(match.group(3))))
        for tag in ("GSUB", "GPOS", "GDEF", "MATH"):
            if tag in font:
                del font[tag]
        out = io.BytesIO()
        font.save(out)
        raw, packed = out.getvalue(), zlib.compress(out.getvalue())
        return b"<< /Length1 %d /Length %d%s\nstream\n%s\nendstream" % (len(raw), len(packed), match.group(2), packed)

    return re.sub(rb"<< /Length1 (\d+) /Length \d+( /Filter /FlateDecode >>)\nstream\n(.*?)\nendstream", strip,
                  pdf, flags=re.S)


@pytest.fixture()
def trees(tmp_path):
    old, new = tmp_path / "old", tmp_path / "new"
    for root in (old, new):
        (root / "figures").mkdir(parents=True)
        (root / "metrics").mkdir()
        (root / "metrics" / "a.csv").write_text("x\n1\n")
        save_figure(_figure(), root / "figures" / "f.pdf", root / "figures" / "f.png")
    return old, new


def test_identical_trees(trees):
    out = compare_results.compare(*trees)
    assert out["identical"] == ["figures/f.pdf", "figures/f.png", "metrics/a.csv"]
    assert out["different"] == out["same_drawing"] == []


def test_a_pdf_whose_fonts_lost_their_layout_tables_is_the_same_drawing(trees):
    old, new = trees
    pdf = (old / "figures" / "f.pdf").read_bytes()
    stripped = _without_layout_tables(pdf)
    assert stripped != pdf
    (old / "figures" / "f.pdf").write_bytes(stripped)
    out = compare_results.compare(old, new)
    assert out["same_drawing"] == ["figures/f.pdf"] and out["different"] == []


def test_a_pdf_with_other_text_or_a_changed_table_differs(trees):
    old, new = trees
    save_figure(_figure("Gait cycle [s]"), new / "figures" / "f.pdf")
    (new / "metrics" / "a.csv").write_text("x\n2\n")
    out = compare_results.compare(old, new)
    assert out["different"] == ["figures/f.pdf", "metrics/a.csv"]
    assert compare_results.main([str(old), str(new)]) == 1
