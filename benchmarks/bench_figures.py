"""Time every thesis figure: data, build, PDF and PNG, in one warm process.

    .venv/bin/python benchmarks/bench_figures.py --results /path/to/results   # a finished run's results/
    .venv/bin/python benchmarks/bench_figures.py                              # runs the demo first (~1 min)

Each figure is rendered ``--repeats`` times (first pass excluded: imports, font caches)
exactly as the workflow does (``gaitstats.figures._style.save_figure``), and the best
time of each part is kept:

* ``data_s``: reading the input tables and ``figure_data``;
* ``build_s``: ``build`` (artists only);
* ``pdf_s``: the PDF save, which solves the constrained layout, draws once and embeds font subsets;
* ``png_s``: the 200-dpi PNG, which reuses the solved layout (Agg draw, then encoding);
* ``pdf_no_subsetting_s``: the same PDF with Type 3 fonts, which need no TrueType
  subsetting: the difference to ``pdf_s`` bounds what font embedding costs;
* ``artists``: the number of artists drawn, which drives the rest.

Goal (issue #19): median ``total_s`` (data + build + PDF + PNG) ≤ 0.5 s.  The goal is a time, not
a ratio, so the VM's speed decides it as much as the code does: a speed probe (``speed.py``) is timed
after each figure's repeats (``speed_probe_s``; ``noise``: all probes, and their spread, slowest /
fastest - 1), and ``verdict`` is met or not met only when the median is further from the goal than
that spread, else within the noise.
Prints one JSON document.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from speed import noise_summary, speed_probe, verdict

ROOT = Path(__file__).resolve().parents[1]
GOAL_MEDIAN_S = 0.5


def demo_results(work: Path) -> Path:
    """Run the demo workflow in a copy of the project and return its results folder."""
    sys.path.insert(0, str(ROOT / "tests"))
    from conftest import copy_workflow  # the copy the tests use

    copy_workflow(work, ROOT / "raw")
    subprocess.run([str(Path(sys.executable).parent / "snakemake"), "--cores", "2", "--quiet"], cwd=work, check=True)
    return work / "results"


def _count_artists(fig) -> int:
    return sum(1 for _ in fig.findobj())


def time_figure(spec, out: Path, repeats: int) -> dict:
    import matplotlib
    import pandas as pd

    from gaitstats.figures import _style, catalog

    mod = importlib.import_module(f"gaitstats.figures.{spec.module}")
    best = {}
    for _ in range(repeats + 1):
        parts = {}
        start = time.perf_counter()
        data = mod.figure_data({n: pd.read_csv(p) for n, p in catalog.figure_inputs(spec).items()} or None)
        parts["data_s"] = time.perf_counter() - start
        start = time.perf_counter()
        fig = mod.build(data)
        parts["build_s"] = time.perf_counter() - start
        start = time.perf_counter()
        _style.save_figure(fig, out / "f.pdf")
        parts["pdf_s"] = time.perf_counter() - start
        start = time.perf_counter()
        fig.set_layout_engine("none")   # the layout solved for the PDF, as save_figure keeps it
        _style._save_png(fig, out / "f.png")
        parts["png_s"] = time.perf_counter() - start
        fig = mod.build(data)
        start = time.perf_counter()
        with _style.figure_style(), matplotlib.rc_context({"pdf.fonttype": 3}):
            _style._write_pdf(fig, out / "f3.pdf")   # as save_figure writes it, but Type 3 fonts
        parts["pdf_no_subsetting_s"] = time.perf_counter() - start
        parts["total_s"] = parts["data_s"] + parts["build_s"] + parts["pdf_s"] + parts["png_s"]
        if _ == 0:
            continue  # warm-up
        best = {k: min(v, best.get(k, v)) for k, v in parts.items()}
    best = {k: round(v, 4) for k, v in best.items()}
    best.update(figure=spec.name, artists=_count_artists(fig))
    best["speed_probe_s"] = round(speed_probe(spec.name), 4)   # right after its repeats
    return best


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, help="results/ of a finished run (default: run the demo first)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="gaitstats-bench-figures-"))
    try:
        results = args.results.resolve() if args.results else demo_results(work / "run")
        os.chdir(results.parent)  # the catalog names inputs relative to the project folder
        from gaitstats.figures import catalog

        out = work / "out"
        out.mkdir()
        figures = [time_figure(spec, out, args.repeats) for spec in catalog.FIGURES]
    finally:
        shutil.rmtree(work, ignore_errors=True)
    median = statistics.median(f["total_s"] for f in figures)
    noise = noise_summary()
    # the bound: the same figures with fonts that need no TrueType subsetting (two draw passes remain)
    bound = statistics.median(f["total_s"] - f["pdf_s"] + f["pdf_no_subsetting_s"] for f in figures)
    print(json.dumps({"goal_median_total_s": GOAL_MEDIAN_S, "median_total_s": round(median, 4),
                      "median_total_without_font_embedding_s": round(bound, 4),
                      "meets_goal": median <= GOAL_MEDIAN_S,
                      # undecided when the VM's speed moved by more than the median's distance to the goal
                      "verdict": verdict([median], GOAL_MEDIAN_S, spread=noise["spread"]),
                      "noise": noise, "load_average_1min": round(os.getloadavg()[0], 2),
                      "figures": figures}, indent=1))
    return 0 if median <= GOAL_MEDIAN_S else 1


if __name__ == "__main__":
    sys.exit(main())
