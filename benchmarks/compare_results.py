"""Compare two ``results/`` trees file by file: are two runs' products byte-identical?

Used to show that a refactoring leaves behaviour unchanged: run the demo workflow with
the old and the new code (each in its own copy of the repository), then::

    python benchmarks/compare_results.py OLD/results NEW/results

Job logs, Snakemake benchmarks and the run's timing are not products and are skipped.
Provenance files record the code and config hash of the run, so they differ whenever
the code does; they are listed separately and never make the comparison fail.  PDF
and PNG files carry no timestamp (``gaitstats.figures.save_figure`` strips it), so they
are compared byte for byte like the tables.  A PNG whose bytes differ but whose decoded
pixels (as RGBA) and resolution are the same is listed as such and does not fail the
comparison: it is the same image, encoded differently (an RGB file for an opaque figure,
another zlib level).  A PDF whose bytes differ is listed as "the same drawing" when every PDF
object but its embedded TrueType fonts is byte-identical (page content, resources, glyph maps)
and each embedded font holds, for every glyph of the old font, the same name, outline, advance
and character codes; the fonts may differ in OpenType layout tables (GSUB, GPOS, GDEF, MATH),
which a PDF viewer never applies, and in glyphs that no page draws (matplotlib keeps the glyphs
GSUB can reach when it keeps GSUB).

Exit status 0 when every product is byte-identical (a PNG: or holds the same pixels) and
both trees hold the same files.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

#: Folders (relative to ``results/``) whose files are run records, not products.
SKIPPED_DIRS = ("logs", "benchmarks")
#: File names that record the code / config of a run and so differ with every code change.
PROVENANCE_NAMES = ("provenance.json", "methods.txt")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _products(root: Path) -> dict[str, Path]:
    files = {}
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root)
        if path.is_file() and rel.parts[0] not in SKIPPED_DIRS:
            files[rel.as_posix()] = path
    return files


def _same_pixels(old: Path, new: Path) -> bool:
    """Two PNG files hold the same image: size, resolution and every pixel as RGBA."""
    import numpy as np
    from PIL import Image

    try:
        with Image.open(old) as a, Image.open(new) as b:
            if a.size != b.size or a.info.get("dpi") != b.info.get("dpi"):
                return False
            return bool(np.array_equal(np.asarray(a.convert("RGBA")), np.asarray(b.convert("RGBA"))))
    except OSError:   # not a PNG Pillow can read: then it differs
        return False


def _pdf_objects(path: Path) -> dict[int, tuple[bytes, bytes | None]]:
    """A PDF's objects by number: (dictionary, decompressed stream or None)."""
    import re
    import zlib

    objects = {}
    for match in re.finditer(rb"(\d+) 0 obj\n(.*?)\nendobj", path.read_bytes(), re.S):
        body, stream = match.group(2), None
        if b"\nstream\n" in body:
            body, stream = body.split(b"\nstream\n", 1)
            stream = stream.rsplit(b"\nendstream", 1)[0]
            if b"/FlateDecode" in body:
                stream = zlib.decompress(stream)
        objects[int(match.group(1))] = (body, stream)
    return objects


def _same_glyphs(old: bytes, new: bytes) -> bool:
    """Every glyph of TrueType font ``old`` is in ``new`` with the same outline, advance and codes."""
    import io

    from fontTools.ttLib import TTFont

    a, b = TTFont(io.BytesIO(old)), TTFont(io.BytesIO(new))
    names = a.getGlyphOrder()
    if b.getGlyphOrder()[:len(names)] != names:
        return False
    same = all(a["glyf"][n].compile(a["glyf"]) == b["glyf"][n].compile(b["glyf"]) for n in names)
    same &= all(a["hmtx"][n] == b["hmtx"][n] for n in names)
    cmap_a, cmap_b = a.getBestCmap() or {}, b.getBestCmap() or {}
    return same and all(cmap_b.get(code) == name for code, name in cmap_a.items())


def _same_drawing(old: Path, new: Path) -> bool:
    """Two PDFs hold the same objects but for their fonts, which hold the same glyphs (module docstring)."""
    try:
        a, b = _pdf_objects(old), _pdf_objects(new)
        if not a or a.keys() != b.keys():
            return False
        for number, (body, stream) in a.items():
            if (body, stream) == b[number]:
                continue
            fonts = stream is not None and b[number][1] is not None and body.startswith(b"<< /Length1")
            if not (fonts and b[number][0].startswith(b"<< /Length1") and _same_glyphs(stream, b[number][1])):
                return False
        return True
    except Exception:   # not a PDF (or font) this reads: then it differs
        return False


def compare(old_root: Path, new_root: Path) -> dict[str, list[str]]:
    """Classify every file of two results trees.

    Returns
    -------
    dict
        ``identical``, ``same_pixels`` (PNG), ``same_drawing`` (PDF), ``different``, ``provenance_different``,
        ``only_old``, ``only_new``: sorted relative paths.
    """
    old, new = _products(old_root), _products(new_root)
    out = {key: [] for key in ("identical", "same_pixels", "same_drawing", "different", "provenance_different", "only_old",
                               "only_new")}
    for rel in sorted(old.keys() | new.keys()):
        if rel not in new:
            out["only_old"].append(rel)
        elif rel not in old:
            out["only_new"].append(rel)
        elif _digest(old[rel]) == _digest(new[rel]):
            out["identical"].append(rel)
        elif Path(rel).name in PROVENANCE_NAMES:
            out["provenance_different"].append(rel)
        elif rel.endswith(".png") and _same_pixels(old[rel], new[rel]):
            out["same_pixels"].append(rel)
        elif rel.endswith(".pdf") and _same_drawing(old[rel], new[rel]):
            out["same_drawing"].append(rel)
        else:
            out["different"].append(rel)
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path, help="results/ of the reference run")
    parser.add_argument("new", type=Path, help="results/ of the run to check")
    args = parser.parse_args(argv)
    for root in (args.old, args.new):
        if not root.is_dir():
            parser.error(f"{root}: not a directory")
    out = compare(args.old, args.new)
    print(f"{len(out['identical'])} product files byte-identical")
    for key, title in (("same_pixels", "PNG files with the same pixels, encoded differently"),
                       ("same_drawing", "PDF files with the same drawing, their fonts with other OpenType tables"),
                       ("provenance_different", "provenance records that differ (expected with new code)"),
                       ("different", "PRODUCTS THAT DIFFER"), ("only_old", "ONLY IN OLD"), ("only_new", "ONLY IN NEW")):
        if out[key]:
            print(f"{len(out[key])} {title}:")
            for rel in out[key]:
                print(f"  {rel}")
    return 1 if out["different"] or out["only_old"] or out["only_new"] else 0


if __name__ == "__main__":
    sys.exit(main())
