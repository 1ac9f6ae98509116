"""``gaitstats stats``: Shapiro-Wilk, repeated-measures ANOVA and Fisher LSD on a long CSV table."""

from __future__ import annotations

import json

import pandas as pd

from gaitstats import stats
from gaitstats.errors import GaitDataError

__all__ = ["HELP", "NAME", "add_arguments", "run"]

NAME = "stats"
HELP = "Shapiro-Wilk per condition, one-way repeated-measures ANOVA and Fisher LSD of a long CSV table."


def add_arguments(parser):
    """Add the ``stats`` arguments to ``parser``."""
    parser.add_argument("table", metavar="TABLE.csv", help="long table: one row per subject and condition")
    parser.add_argument("--subject", required=True, metavar="COL", help="subject column")
    parser.add_argument("--within", required=True, metavar="COL", help="condition (within-subject) column")
    parser.add_argument("--dv", required=True, metavar="COL", help="dependent-variable column")
    parser.add_argument(
        "--conditions",
        metavar="A,B,...",
        help="comma-separated conditions to analyse, in order (default: all, in order of appearance)",
    )
    parser.add_argument(
        "--lsd",
        choices=sorted(stats.LSD_DEFINITIONS),
        default="paired",
        help="Fisher LSD definition (default: paired)",
    )
    parser.add_argument(
        "--correction",
        choices=list(stats.CORRECTIONS),
        default="none",
        help="omnibus p that protects the LSD (default: none, the uncorrected p)",
    )
    parser.add_argument("--alpha", type=float, default=0.05, help="significance level (default: 0.05)")
    parser.add_argument("--json", action="store_true", help="print the full result as JSON")


def _read_table(path):
    try:
        return pd.read_csv(path)
    except pd.errors.EmptyDataError:
        raise GaitDataError(f"{path}: the file is empty; expected a CSV table with a header line.") from None
    except pd.errors.ParserError as exc:
        raise GaitDataError(f"{path}: not a readable CSV table ({exc}).") from None


def _formatted(table):
    """Cells as text: 4 significant digits for floats, empty for numbers not computed."""
    return table.map(lambda v: "" if v is None else f"{v:.4g}" if isinstance(v, float) else str(v))


def run(args):
    """Run the statistics on ``args.table`` and print them; return 0."""
    try:
        settings = stats.StatsSettings(alpha=args.alpha, lsd=args.lsd, correction=args.correction)
    except ValueError as exc:
        raise GaitDataError(f"--alpha/--lsd/--correction: {exc}") from None
    conditions = [c.strip() for c in args.conditions.split(",")] if args.conditions else None
    report = stats.analyze_repeated_measures(
        _read_table(args.table),
        subject=args.subject,
        within=args.within,
        dv=args.dv,
        settings=settings,
        conditions=conditions,
        source=str(args.table),
    )
    if args.json:
        print(json.dumps(stats.summary_dict(report), indent=1, allow_nan=False))
        return 0
    tables = stats.summary_tables(report)
    used = ", ".join(report.data.subjects)
    print(f"{args.table}: {args.dv} by {args.within}, {report.data.n_subjects} subjects used ({used})")
    for subject, reason in report.data.dropped.items():
        print(f"  dropped {subject}: {reason}")
    sections = {
        "descriptives": None,
        "shapiro": ["label", "n", "w", "p", "normal", "status"],
        "anova": ["n_subjects", "f", "df1", "df2", "p", "partial_eta_sq", "generalized_eta_sq", "status"],
        "posthoc": ["contrast", "estimate", "se", "df", "t", "p", "mark", "flag", "status"],
    }
    for name, columns in sections.items():
        table = tables[name] if columns is None else tables[name][columns]
        print(f"\n{name}\n{_formatted(table).to_string(index=False)}")
    sph = report.anova.sphericity
    if sph is not None:
        print(f"\nsphericity: {sph.status}")
        if sph.status == stats.COMPUTED:
            columns = ["mauchly_w", "mauchly_p", "gg_epsilon", "p_gg", "hf_epsilon_uncapped", "p_hf"]
            print(_formatted(tables["anova"][columns]).to_string(index=False))
    print(f"\nLSD ({report.posthoc.definition}): {report.posthoc.description}")
    return 0
