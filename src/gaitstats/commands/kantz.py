"""``gaitstats kantz SERIES``: Kantz's stretching function S(dn), as TISEAN ``lyap_k`` prints it."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from gaitstats.errors import GaitDataError

NAME = "kantz"
HELP = "Kantz stretching function S(dn) of a scalar series (same definition and output as TISEAN lyap_k)"

_FIELD_SEPARATOR = re.compile(r"[,\s]+")


def _fit_range(text: str) -> tuple[int, int]:
    try:
        first, last = (int(part) for part in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected FIRST:LAST (integers, dn), got {text!r}") from None
    return first, last


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("series", type=Path,
                        help="text file, one sample per line; fields split by spaces or commas, '#' lines skipped")
    parser.add_argument("--column", type=int, default=1, metavar="N", help="column to read, 1-based (default: 1)")
    parser.add_argument("--dim-min", type=int, default=2, metavar="m", help="smallest embedding dimension (default: 2)")
    parser.add_argument("--dim-max", type=int, default=2, metavar="M", help="largest embedding dimension (default: 2)")
    parser.add_argument("--delay", type=int, default=1, metavar="d", help="embedding delay, samples (default: 1)")
    parser.add_argument("--steps", type=int, default=50, metavar="s", help="largest dn, samples (default: 50)")
    parser.add_argument("--theiler", type=int, default=0, metavar="w",
                        help="Theiler window, samples: neighbours need |i-j| > w (default: 0)")
    parser.add_argument("--eps-min", type=float, metavar="E", help="smallest radius, data units (default: range/1000)")
    parser.add_argument("--eps-max", type=float, metavar="E", help="largest radius, data units (default: range/100)")
    parser.add_argument("--n-eps", type=int, default=5, metavar="K", help="number of radii, log-spaced (default: 5)")
    parser.add_argument("--fit", type=_fit_range, metavar="a:b",
                        help="also print the least-squares slope of S over dn = a..b (inclusive) per block, 1/sample")
    parser.add_argument("--csv", action="store_true",
                        help="print CSV rows epsilon,dim,dn,S,count instead of lyap_k's text format")


def read_series(path: Path, *, column: int):
    """Return column `column` (1-based) of a numeric text file as a float array."""
    import numpy as np

    if column < 1:
        raise GaitDataError(f"--column must be 1 or more, got {column}.")
    values = []
    with open(path, encoding="utf-8", errors="replace") as handle:
        for line_number, line in enumerate(handle, start=1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            fields = [f for f in _FIELD_SEPARATOR.split(text) if f]
            if len(fields) < column:
                raise GaitDataError(
                    f"{path}: line {line_number} has {len(fields)} field(s); column {column} was asked for."
                )
            try:
                values.append(float(fields[column - 1]))
            except ValueError:
                raise GaitDataError(
                    f"{path}: line {line_number}, column {column}: expected a number, found "
                    f"{fields[column - 1]!r}."
                ) from None
    if not values:
        raise GaitDataError(f"{path}: no samples (the file is empty or holds only comments).")
    return np.array(values)


def run(args: argparse.Namespace) -> int:
    from gaitstats.nonlinear import kantz_slopes, kantz_stretching, lyap_k_radii

    series = read_series(args.series, column=args.column)
    radii = lyap_k_radii(series, eps_min=args.eps_min, eps_max=args.eps_max, n_eps=args.n_eps)
    table = kantz_stretching(series, dim_min=args.dim_min, dim_max=args.dim_max, delay=args.delay,
                             steps=args.steps, theiler_window=args.theiler, radii=radii)
    slopes = None if args.fit is None else kantz_slopes(table, dn_first=args.fit[0], dn_last=args.fit[1])
    if args.csv:
        print("epsilon,dim,dn,S,count")
        for row in table.itertuples(index=False):
            print(f"{row.epsilon!r},{row.dim},{row.dn},{row.S!r},{row.count}")
        if slopes is not None:
            print()
            print("epsilon,dim,dn_first,dn_last,slope_per_sample,count")
            for row in slopes.itertuples(index=False):
                print(f"{row.epsilon!r},{row.dim},{args.fit[0]},{args.fit[1]},{row.slope_per_sample!r},{row.count}")
        return 0
    # lyap_k's own layout: one block per radius and dimension, blank line after each.
    for radius in radii:
        for dim in range(args.dim_min, args.dim_max + 1):
            print(f"#epsilon= {radius:e}  dim= {dim}")
            block = table[(table["epsilon"] == radius) & (table["dim"] == dim)]
            for row in block.itertuples(index=False):
                print(f"{row.dn} {row.S:e} {row.count}")
            print()
    if slopes is not None:
        for row in slopes.itertuples(index=False):
            print(f"#slope epsilon= {row.epsilon:e}  dim= {row.dim}  dn= {args.fit[0]}..{args.fit[1]}  "
                  f"slope= {row.slope_per_sample:e}")
    return 0
