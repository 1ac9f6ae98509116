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
another zlib level).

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


def compare(old_root: Path, new_root: Path) -> dict[str, list[str]]:
    """Classify every file of two results trees.

    Returns
    -------
    dict
        ``identical``, ``same_pixels`` (PNG), ``different``, ``provenance_different``,
        ``only_old``, ``only_new``: sorted relative paths.
    """
    old, new = _products(old_root), _products(new_root)
    out = {key: [] for key in ("identical", "same_pixels", "different", "provenance_different", "only_old",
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
                       ("provenance_different", "provenance records that differ (expected with new code)"),
                       ("different", "PRODUCTS THAT DIFFER"), ("only_old", "ONLY IN OLD"), ("only_new", "ONLY IN NEW")):
        if out[key]:
            print(f"{len(out[key])} {title}:")
            for rel in out[key]:
                print(f"  {rel}")
    return 1 if out["different"] or out["only_old"] or out["only_new"] else 0


if __name__ == "__main__":
    sys.exit(main())
