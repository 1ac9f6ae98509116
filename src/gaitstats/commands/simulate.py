"""``gaitstats simulate``: write the simulated demo (or tiny test) raw data and its ground truth."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["HELP", "NAME", "add_arguments", "run"]

NAME = "simulate"
HELP = "Write simulated raw data of the thesis gait studies (and ground truth) in the gaitstats-raw/1 format."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``gaitstats simulate`` to ``parser``."""
    parser.add_argument("--out", required=True, type=Path, help="raw folder to write, e.g. raw")
    parser.add_argument("--truth-out", type=Path, default=Path("tests/data/truth"),
                        help="folder for <subject>/<trial>.json ground truth (default: tests/data/truth)")
    parser.add_argument("--seed", type=int, default=20240601, help="master random seed (default: 20240601)")
    parser.add_argument("--preset", choices=("demo", "tiny"), default="demo",
                        help="demo: every thesis gait study; tiny: a small set for the workflow tests")


def run(args: argparse.Namespace) -> int:
    """Write the data set; return 0."""
    from gaitstats.simulate import simulate_dataset

    written = simulate_dataset(args.out, args.truth_out, seed=args.seed, preset=args.preset)
    n_trials = sum(len(t) for t in written.values())
    print(f"wrote {len(written)} subjects, {n_trials} trials to {args.out} (truth: {args.truth_out})")
    return 0
