"""``gaitstats controller``: the sloped-walking impedance parameters for one slope and body mass.

Prints K(t), D(t) and theta_ref(t) of the chapter 4 controller (eq. 4.10-4.11 with the
basis functions of table A.3, the weights of table 4.2 and the tuning of section 4.5),
or with ``--reference-angles`` the state reference angles of table 4.1 interpolated
linearly to the slope.  All numbers come from :mod:`gaitstats.impedance.published`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np
import pandas as pd

from gaitstats.impedance import published
from gaitstats.errors import GaitDataError

__all__ = ["HELP", "NAME", "add_arguments", "run"]

NAME = "controller"
HELP = "Sloped-walking impedance parameters K(t), D(t), theta_ref(t) for a slope and body mass (eq. 4.10-4.11)"

_FLOAT = "%.10g"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``controller`` arguments to ``parser``."""
    parser.add_argument("--slope", type=float, required=True, metavar="DEG",
                        help="slope angle, deg, upslope positive; within the tabulated -10 to +10")
    parser.add_argument("--mass", type=float, metavar="KG",
                        help="body mass, kg (the basis functions are per kg); required unless --reference-angles")
    parser.add_argument("--joint", choices=["ankle", "knee", "both"], default="both",
                        help="joint(s) to print (default: both)")
    parser.add_argument("--points", type=int, default=101, metavar="N",
                        help="samples over the gait cycle, 0-100 %% inclusive (default: 101)")
    parser.add_argument("--reference-angles", action="store_true",
                        help="print the table 4.1 state reference angles at the slope instead (post tuning "
                             "and from the optimization, deg)")
    form = parser.add_mutually_exclusive_group()
    form.add_argument("--csv", action="store_true", help="print CSV")
    form.add_argument("--json", action="store_true", help="print JSON")


def _check_slope(slope_deg: float) -> None:
    tabulated = published.coefficients()["slopes"]["reference_angles_deg"]["slopes_deg"]
    low, high = float(min(tabulated)), float(max(tabulated))
    if not (math.isfinite(slope_deg) and low <= slope_deg <= high):
        raise GaitDataError(
            f"--slope {slope_deg:g} deg is outside the tabulated range {low:g} to {high:+g} deg of tables 4.1-4.2; "
            "the controller coefficients are not extrapolated. Give a slope within that range."
        )


def _check_mass(mass_kg: float) -> None:
    if not (math.isfinite(mass_kg) and mass_kg > 0):
        raise GaitDataError(f"--mass must be a positive body mass in kg; got {mass_kg:g}.")


def _reference_angle_table(slope_deg: float, joints) -> pd.DataFrame:
    rows = []
    for joint in joints:
        tuned = published.reference_angles_deg(slope_deg, joint, tuned=True)
        optimized = published.reference_angles_deg(slope_deg, joint, tuned=False)
        for state, (a, b) in enumerate(zip(tuned, optimized), start=1):
            rows.append({"joint": joint, "state": state, "ref_angle_tuned_deg": float(a),
                         "ref_angle_optimized_deg": float(b)})
    return pd.DataFrame(rows)


def _parameter_table(slope_deg: float, mass_kg: float, joints, n_points: int) -> pd.DataFrame:
    t = np.linspace(0.0, 1.0, n_points)
    state = published.slope_state(t, slope_deg=slope_deg)
    frames = []
    for joint in joints:
        stiffness, damping, ref_rad = published.slope_parameters(joint, t, slope_deg=slope_deg, mass_kg=mass_kg)
        frames.append(pd.DataFrame({
            "joint": joint, "cycle_pct": 100.0 * t, "state": state, "stiffness_Nm_per_rad": stiffness,
            "damping_Nms_per_rad": damping, "ref_angle_deg": np.rad2deg(ref_rad),
        }))
    return pd.concat(frames, ignore_index=True)


def _settings(slope_deg: float, mass_kg: float | None, joints) -> dict:
    """The numbers behind the table: tuning, state bounds, weights (for the header and JSON)."""
    tune = published.coefficients()["slopes"]["tuning"]
    bounds = published.slope_state_bounds(slope_deg=slope_deg)
    return {
        "slope_deg": slope_deg,
        "mass_kg": mass_kg,
        "tuning": {"alpha": tune["alpha_downslope"] if slope_deg < 0 else tune["alpha"], "beta": tune["beta"],
                   "gamma_Nm_per_rad": tune["gamma"]},
        "state_bounds_pct": dict(zip(("flat_foot", "heel_off", "toe_off"), (100.0 * b for b in bounds))),
        "weights": {joint: published.slope_weights(joint, slope_deg=slope_deg) for joint in joints},
    }


def _print_csv(table: pd.DataFrame) -> None:
    sys.stdout.write(table.to_csv(index=False, float_format=_FLOAT, lineterminator="\n"))


def run(args: argparse.Namespace) -> int:
    """Print the controller parameters (or reference angles) for ``args``; return the exit code."""
    _check_slope(args.slope)
    joints = published.JOINTS if args.joint == "both" else (args.joint,)
    if args.mass is not None:
        _check_mass(args.mass)
    if args.reference_angles:
        table = _reference_angle_table(args.slope, joints)
        if args.csv:
            _print_csv(table)
        elif args.json:
            doc = {"slope_deg": args.slope, "source": "table 4.1, linear interpolation in slope",
                   "reference_angles_deg": {
                       joint: {"tuned": table.loc[table["joint"] == joint, "ref_angle_tuned_deg"].tolist(),
                               "optimized": table.loc[table["joint"] == joint, "ref_angle_optimized_deg"].tolist()}
                       for joint in joints}}
            print(json.dumps(doc, indent=1, allow_nan=False))
        else:
            print(f"# reference angles at slope {args.slope:+g} deg, deg (table 4.1, linear interpolation in slope;"
                  " ankle state 4 = swing)")
            print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
        return 0
    if args.mass is None:
        print("gaitstats controller: error: --mass KG is required (unless --reference-angles is given)",
              file=sys.stderr)
        return 2
    if args.points < 2:
        raise GaitDataError(f"--points must be 2 or more; got {args.points}.")
    table = _parameter_table(args.slope, args.mass, joints, args.points)
    settings = _settings(args.slope, args.mass, joints)
    if args.csv:
        _print_csv(table)
        return 0
    if args.json:
        doc = dict(settings)
        doc["reference_angles_deg"] = {j: published.reference_angles_deg(args.slope, j).tolist() for j in joints}
        doc["parameters"] = {
            joint: {col: table.loc[table["joint"] == joint, col].tolist()
                    for col in ("cycle_pct", "state", "stiffness_Nm_per_rad", "damping_Nms_per_rad", "ref_angle_deg")}
            for joint in joints}
        print(json.dumps(doc, indent=1, allow_nan=False))
        return 0
    tune, bounds = settings["tuning"], settings["state_bounds_pct"]
    print(f"# slope {args.slope:+g} deg, body mass {args.mass:g} kg: K = alpha m (w_K1 K_Comp1 + w_K2 K_Comp2) + gamma,"
          f" D = beta m (w_D1 D_Comp1 + w_D2 D_Comp2) (eq. 4.10-4.11, tables A.3, 4.2)")
    print(f"# alpha {tune['alpha']:g}, beta {tune['beta']:g}, gamma {tune['gamma_Nm_per_rad']:g} N·m/rad "
          f"(section 4.5); states 1-3 end at {bounds['flat_foot']:.4g}, {bounds['heel_off']:.4g}, "
          f"{bounds['toe_off']:.4g} %, state 0 = swing")
    for joint, weights in settings["weights"].items():
        print(f"# {joint} weights: " + ", ".join(f"{k} {v:.4g}" for k, v in weights.items()))
    print("# theta_ref: table 4.1 (post tuning) interpolated to the slope; knee swing: cubic bridge to heel strike")
    print(table.to_string(index=False, formatters={
        "cycle_pct": "{:.1f}".format, "stiffness_Nm_per_rad": "{:.3f}".format,
        "damping_Nms_per_rad": "{:.4f}".format, "ref_angle_deg": "{:.3f}".format}))
    return 0
