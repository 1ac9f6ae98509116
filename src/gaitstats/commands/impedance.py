"""``gaitstats impedance fit``: fit K(t), D(t), theta_ref to a curves table (thesis sections 3.2-3.3).

The science is in :mod:`gaitstats.impedance` (discrete, continuous, curves); this module only
reads the arguments, calls it and prints the result.
"""

from __future__ import annotations

import argparse
import json

from gaitstats.errors import GaitDataError

__all__ = ["HELP", "NAME", "add_arguments", "run"]

NAME = "impedance"
HELP = "Fit impedance functions K(t), D(t), theta_ref to gait curves (discrete eq. 3.2-3.8, continuous eq. 3.11-3.20)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``impedance fit`` arguments to ``parser``."""
    sub = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    fit = sub.add_parser("fit", help="fit one curves table", description=HELP)
    fit.add_argument("curves", metavar="CURVES.csv", help="cycle_pct and <joint>_angle_*, _velocity_*, _moment_* columns")
    fit.add_argument("--scheme", choices=["discrete", "continuous"], required=True)
    fit.add_argument("--joint", choices=["ankle", "knee"], default="ankle")
    fit.add_argument("--sets", default="A", metavar="SET|PHASES",
                     help="discrete: a table 3.1 set (A-D) or comma-separated section starts, e.g. 0,0.13,0.4,0.63")
    fit.add_argument("--stance-end", type=float, default=0.63, metavar="PHASE", help="toe-off phase (0.63)")
    fit.add_argument("--mass", type=float, metavar="KG",
                     help="continuous, moments per kg: body mass the table 3.4 bounds hold for")
    fit.add_argument("--json", action="store_true", help="print JSON")


def _sections(text: str):
    from gaitstats.impedance.discrete import sections_of_set

    if text.upper() in ("A", "B", "C", "D"):
        return sections_of_set(text.upper())
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise GaitDataError(f"--sets {text!r}: give a table 3.1 set (A-D) or phases like 0,0.13,0.4,0.63.") from None


def _fit(args, phase, angle, velocity, moment, unit):
    from gaitstats.impedance.continuous import fit_continuous, scaled_bounds
    from gaitstats.impedance.discrete import fit_discrete

    what = f"{args.curves} ({args.joint})"
    if args.scheme == "discrete":
        return fit_discrete(phase, angle, velocity, moment, section_starts=_sections(args.sets),
                            stance_end=args.stance_end, what=what)
    bounds = None
    if unit == "N*m/kg":
        if args.mass is None:
            raise GaitDataError(f"{args.curves}: moments are per kg, and the table 3.4 bounds are N*m/rad; "
                                "give --mass KG (the body mass the bounds hold for).")
        bounds = scaled_bounds(args.joint, mass_kg=args.mass)
    return fit_continuous(phase, angle, velocity, moment, joint=args.joint, stance_end=args.stance_end,
                          bounds=bounds, what=what)


def run(args: argparse.Namespace) -> int:
    """Fit and print; return the exit code."""
    from gaitstats.impedance.curves import joint_curves, read_curves

    table = read_curves(args.curves)
    groups = table.groupby("condition", sort=True) if "condition" in table.columns else [(None, table)]
    results = []
    for condition, part in groups:
        part = part.sort_values("cycle_pct")
        part.attrs["source"] = args.curves
        *curves, unit = joint_curves(part, args.joint)
        doc = _fit(args, *curves, unit).to_dict()
        doc.update({"condition": condition, "joint": args.joint, "moment_unit": unit, "source": args.curves})
        results.append(doc)
    if args.json:
        print(json.dumps(results if len(results) > 1 else results[0], indent=1, allow_nan=False, default=str))
        return 0
    for doc in results:
        label = "" if doc["condition"] is None else f" condition {doc['condition']}"
        print(f"# {doc['source']} {doc['joint']}{label}: {doc['scheme']} fit, {doc['iterations']} iterations, "
              f"torque RMS error {doc['torque_rms_error_pct_of_peak']:.3g} % of peak")
        print("k_i (t^0..):", " ".join(f"{v:.6g}" for v in doc["stiffness_coeffs_Nm_per_rad"]))
        print("d_i (t^0..):", " ".join(f"{v:.6g}" for v in doc["damping_coeffs_Nms_per_rad"]))
        key = "ref_angles_rad" if doc["scheme"] == "discrete" else "theta_ref_coeffs_rad"
        print(f"{key}:", " ".join(f"{v:.6g}" for v in doc[key]))
    return 0
