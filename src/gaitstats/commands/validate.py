"""``gaitstats validate [RAW_DIR]``: check subject folders and every file against the format."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

NAME = "validate"
HELP = "check subject folders and their files against the raw-data format (docs/raw-data.md)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("raw_dir", nargs="?", default="raw", type=Path,
                        help="folder of subject folders, or one subject folder (default: raw)")
    parser.add_argument("--config", type=Path, default=Path("config/config.yaml"),
                        help="config with the declared studies and reader settings (default: config/config.yaml)")
    parser.add_argument("--metadata-only", action="store_true",
                        help="check subject.yaml files only, without opening the data files")
    parser.add_argument("--quiet", action="store_true", help="print problems only")


def run(args: argparse.Namespace) -> int:
    from gaitstats.config import load_config
    from gaitstats.manifest import subject_folders, subject_problems
    from gaitstats.workflow.validation import validate_raw

    config = load_config(args.config)
    if args.metadata_only:
        folders = [args.raw_dir] if (args.raw_dir / "subject.yaml").is_file() else subject_folders(args.raw_dir)
        problems = [m for f in folders for m in subject_problems(f, studies=config["studies"])]
        notes: list[str] = []
    else:
        problems, notes = validate_raw(args.raw_dir, config=config)
    for note in notes:
        print(f"warning: {note}", file=sys.stderr)
    for problem in problems:
        print(f"error: {problem}", file=sys.stderr)
    if problems:
        print(f"{args.raw_dir}: {len(problems)} problem(s).", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"{args.raw_dir}: ok")
    return 0
