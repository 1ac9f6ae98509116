"""``gaitstats toe-off-lyapunov POINTS.csv``: Lyapunov exponent of the toe-off points of one trial."""

from __future__ import annotations

import argparse
import csv
import json
import math
from dataclasses import asdict
from pathlib import Path

from gaitstats.errors import GaitDataError

NAME = "toe-off-lyapunov"
HELP = ("Lyapunov exponent per gait cycle from toe-off points, the trial split into two "
        "trajectories (dissertation 3.3.4)")

#: Columns the points file must have, in cycle order.
COLUMNS = ("toe_off_index", "angle_deg", "velocity_deg_per_s")


def _window(text: str) -> tuple[int, int]:
    try:
        first, last = (int(part) for part in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected FIRST:LAST (0-based pair indices), got {text!r}") from None
    return first, last


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("points", type=Path,
                        help=f"CSV of toe-off points in cycle order, columns {', '.join(COLUMNS)}")
    scaling = parser.add_mutually_exclusive_group(required=True)
    scaling.add_argument("--scale", nargs=2, type=float, metavar=("SA", "SV"),
                         help="standard deviations of the continuous ankle angle (deg) and angular "
                              "velocity (deg/s) over the analysed cycles; each axis is divided by its own")
    scaling.add_argument("--raw", action="store_true", help="use the points unscaled (rad and rad/s)")
    parser.add_argument("--fit-window", type=_window, metavar="a:b",
                        help="fit pairs a..b only (0-based, inclusive; default: all pairs)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def read_points(path: Path):
    """Return the toe-off points of a CSV as an array (n, 2) of angle (rad) and velocity (rad/s).

    The header is line 1.  The ``toe_off_index`` column must increase strictly (cycle order).
    """
    import numpy as np

    with open(path, newline="", encoding="utf-8") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if header is None:
            raise GaitDataError(f"{path}: empty file; expected a header with columns {list(COLUMNS)}.")
        header = [name.strip() for name in header]
        missing = [name for name in COLUMNS if name not in header]
        if missing:
            raise GaitDataError(
                f"{path}: missing column(s) {missing}. Expected {list(COLUMNS)}; found {header}."
            )
        where = [header.index(name) for name in COLUMNS]
        rows, previous = [], None
        for line_number, fields in enumerate(reader, start=2):
            if not fields or all(not f.strip() for f in fields):
                continue
            if len(fields) != len(header):
                raise GaitDataError(
                    f"{path}: line {line_number} has {len(fields)} field(s); the header has {len(header)}."
                )
            try:
                index, angle, velocity = (float(fields[k]) for k in where)
            except ValueError:
                raise GaitDataError(
                    f"{path}: line {line_number}: expected numbers in {list(COLUMNS)}, found "
                    f"{[fields[k] for k in where]}."
                ) from None
            if not all(math.isfinite(v) for v in (index, angle, velocity)):
                raise GaitDataError(
                    f"{path}: line {line_number}: NaN or inf in {list(COLUMNS)}, found "
                    f"{[fields[k] for k in where]}. Drop the cycle or fix the event detection."
                )
            if previous is not None and not index > previous:
                raise GaitDataError(
                    f"{path}: line {line_number}: toe_off_index {fields[where[0]]} does not increase "
                    f"(previous {previous:g}); the points must be in cycle order."
                )
            previous = index
            rows.append((angle, velocity))
    if not rows:
        raise GaitDataError(f"{path}: no toe-off points after the header.")
    return np.deg2rad(np.array(rows, dtype=float))


def run(args: argparse.Namespace) -> int:
    from gaitstats.nonlinear import lyapunov_kantz_toe_off

    points = read_points(args.points)
    if args.raw:
        result = lyapunov_kantz_toe_off(points, raw_units=True, fit_window=args.fit_window)
    else:
        sd_rad = [math.radians(value) for value in args.scale]
        result = lyapunov_kantz_toe_off(points, axis_sd=sd_rad, fit_window=args.fit_window)
    if args.json:
        print(json.dumps(asdict(result), indent=1))
        return 0
    low, high = result.ci95_per_cycle
    print(f"{args.points}: lambda = {result.exponent_per_cycle:.4f} per gait cycle "
          f"(SE {result.standard_error:.4f}, 95% CI {low:.4f} to {high:.4f})")
    print(f"multiplier exp(lambda) = {result.multiplier_per_cycle:.4f} per cycle, intercept "
          f"{result.intercept:.4f}, R^2 = {result.r_squared:.3f}, pairs {result.fit_window[0]}..{result.fit_window[1]} "
          f"({result.n_pairs} used), {'scaled by SD' if result.scaled else 'raw units'}")
    print("d_k: " + " ".join(f"{value:.4g}" for value in result.separations))
    return 0
