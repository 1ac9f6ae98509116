"""Time every thesis figure: data, build, and its PDF and PNG, in one warm process.

    .venv/bin/python benchmarks/bench_figures.py --results /path/to/results   # a finished run's results/
    .venv/bin/python benchmarks/bench_figures.py                              # runs the demo first (~1 min)

Every figure is rendered once per round, ``--repeats`` rounds (5) after a warm-up round (imports,
font caches), exactly as the workflow renders it (``gaitstats.figures._style.save_figure``), and
the best time of each part over the rounds is kept (each round's total in ``total_s_each_round``):

* ``data_s``: reading the input tables and ``figure_data``;
* ``build_s``: ``build`` (artists only);
* ``save_s``: ``save_figure``: the PDF (constrained layout solved, drawn, font subsets embedded)
  and the 200-dpi PNG with the PDF's layout;
* ``artists``: the number of artists drawn, which drives the rest.

Goal (issue #19): median ``total_s`` (data + build + PDF + PNG) ≤ 0.5 s.  The goal is a time, not a
ratio, so the VM's speed decides it as much as the code does (the same figure takes 0.41 s in one
minute and 0.76 s in the next).  The rounds spread each figure's repeats over the whole run, so its
best meets the machine at its usual speed; ``median_of_each_figures_median_s`` is the typical round.
``verdict`` (``speed.py``) is met or not met when both medians agree, else within the noise; a speed
probe closes each round (``noise``).  Prints one JSON document.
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
    # its output (the findings' summary, printed by a job) goes to stderr: stdout is the JSON
    subprocess.run([str(Path(sys.executable).parent / "snakemake"), "--cores", "2", "--quiet"], cwd=work, check=True,
                   stdout=sys.stderr)
    return work / "results"


def _count_artists(fig) -> int:
    return sum(1 for _ in fig.findobj())


def time_figure(spec, out: Path) -> dict:
    """One rendering of a figure as the workflow makes it, timed part by part (module docstring)."""
    import pandas as pd

    from gaitstats.figures import _style, catalog

    mod = importlib.import_module(f"gaitstats.figures.{spec.module}")
    parts = {}
    start = time.perf_counter()
    data = mod.figure_data({n: pd.read_csv(p) for n, p in catalog.figure_inputs(spec).items()} or None)
    parts["data_s"] = time.perf_counter() - start
    start = time.perf_counter()
    fig = mod.build(data)
    parts["build_s"] = time.perf_counter() - start
    start = time.perf_counter()
    _style.save_figure(fig, out / "f.pdf", out / "f.png")
    parts["save_s"] = time.perf_counter() - start
    parts["artists"] = _count_artists(fig)
    parts["total_s"] = parts["data_s"] + parts["build_s"] + parts["save_s"]
    return parts


def time_figures(specs, out: Path, repeats: int) -> list[dict]:
    """Every figure ``repeats`` times, round by round (after one warm-up round), each part's best kept.

    Round by round, not one figure's repeats one after the other: the VM's speed moves by up to
    45 % from one half-minute to the next, so a figure's repeats spread over the whole benchmark
    meet the machine at more than one speed.  A speed probe closes each round.
    """
    rounds: list[list[dict]] = []
    for k in range(repeats + 1):
        rounds.append([time_figure(spec, out) for spec in specs])
        speed_probe("warm-up round" if k == 0 else f"round {k}")
    figures = []
    for i, spec in enumerate(specs):
        timed = [r[i] for r in rounds[1:]]
        best = {key: round(min(t[key] for t in timed), 4) for key in timed[0] if key != "artists"}
        best.update(figure=spec.name, artists=timed[0]["artists"],
                    total_s_each_round=[round(t["total_s"], 4) for t in timed],
                    median_total_s=round(statistics.median(t["total_s"] for t in timed), 4))
        figures.append(best)
    return figures


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, help="results/ of a finished run (default: run the demo first)")
    parser.add_argument("--repeats", type=int, default=5, help="timed rounds (after one warm-up round)")
    args = parser.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="gaitstats-bench-figures-"))
    try:
        results = args.results.resolve() if args.results else demo_results(work / "run")
        os.chdir(results.parent)  # the catalog names inputs relative to the project folder
        from gaitstats.figures import catalog

        out = work / "out"
        out.mkdir()
        figures = time_figures(catalog.FIGURES, out, args.repeats)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    median = statistics.median(f["total_s"] for f in figures)
    typical = statistics.median(f["median_total_s"] for f in figures)
    print(json.dumps({"goal_median_total_s": GOAL_MEDIAN_S, "median_total_s": round(median, 4),
                      "median_of_each_figures_median_s": round(typical, 4),
                      "meets_goal": median <= GOAL_MEDIAN_S,
                      # the best and the typical round agree, or the VM decided it
                      "verdict": verdict([median, typical], GOAL_MEDIAN_S),
                      "noise": noise_summary(), "load_average_1min": round(os.getloadavg()[0], 2),
                      "figures": figures}, indent=1))
    return 0 if median <= GOAL_MEDIAN_S else 1


if __name__ == "__main__":
    sys.exit(main())
