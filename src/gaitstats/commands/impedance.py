"""``gaitstats impedance fit``: fit K(t), D(t), theta_ref to a curves table (thesis sections 3.2-3.3).

The science is in :mod:`gaitstats.impedance` (discrete, continuous, curves, uncertainty); this
module only reads the arguments, calls it and prints the result.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from gaitstats.errors import GaitDataError

__all__ = ["HELP", "NAME", "add_arguments", "parse_bounds", "run"]

NAME = "impedance"
HELP = "Fit impedance functions K(t), D(t), theta_ref to gait curves (discrete eq. 3.2-3.8, continuous eq. 3.11-3.20)"

#: ``--bounds`` keys: short name -> (fit option, kind).  Ranges are LO:HI, constants one number.
BOUND_KEYS = {
    "K": ("K_Nm_per_rad", "range"), "K_Nm_per_rad": ("K_Nm_per_rad", "range"),
    "D": ("D_Nms_per_rad", "range"), "D_Nms_per_rad": ("D_Nms_per_rad", "range"),
    "theta_ref": ("theta_ref_deg", "range"), "theta_ref_deg": ("theta_ref_deg", "range"),
    "slope_c": ("slope_c_rad", "value"), "slope_c_rad": ("slope_c_rad", "value"),
    "lipschitz": ("lipschitz_Nm_per_pct", "value"), "lipschitz_Nm_per_pct": ("lipschitz_Nm_per_pct", "value"),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``impedance fit`` arguments to ``parser``."""
    sub = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    fit = sub.add_parser("fit", help="fit one curves table", description=HELP)
    fit.add_argument("curves", metavar="CURVES.csv",
                     help="cycle_pct and <joint>_angle_*, _velocity_*, _moment_* columns; optional condition, cycle")
    fit.add_argument("--scheme", choices=["discrete", "continuous"], required=True)
    fit.add_argument("--joint", choices=["ankle", "knee"], default="ankle")
    fit.add_argument("--sets", default="A", metavar="SET|PHASES",
                     help="discrete: a table 3.1 set (A-D) or comma-separated section starts, e.g. 0,0.13,0.4,0.63")
    fit.add_argument("--stance-end", type=float, default=0.63, metavar="PHASE", help="toe-off phase (0.63)")
    fit.add_argument("--mass", type=float, metavar="KG",
                     help="continuous, moments per kg: body mass the table 3.4 bounds hold for")
    fit.add_argument("--bounds", action="append", default=[], metavar="FILE|KEY=LO:HI",
                     help="replace a bound: K=LO:HI [N*m/rad], D=LO:HI [N*m*s/rad], theta_ref=LO:HI [deg] "
                          "(discrete: symmetric, |theta_ref| <= HI), slope_c=C [rad, eq. 3.18], "
                          "lipschitz=C [N*m per %, eq. 3.8]; or a YAML/JSON file of these keys. Repeatable; "
                          "per-kg moments: K, D as for a body of --mass KG")
    fit.add_argument("--no-end-constraints", action="store_true",
                     help="continuous: drop eq. 3.16-3.18 (theta_ref pinned to the data at 0 %% and toe off)")
    fit.add_argument("--resamples", type=int, default=50, metavar="N",
                     help="bootstrap resamples for the confidence bands (50; 0: none; 100-200 for a report, "
                          "about 0.1-1 s each)")
    fit.add_argument("--level", type=float, default=0.95, help="confidence level of the bands (0.95)")
    fit.add_argument("--undetermined", type=float, default=0.5, metavar="FRACTION",
                     help="flag 'not determined by the data' where a band spans more than this share of the "
                          "bound range (0.5)")
    fit.add_argument("--seed", type=int, default=0, help="random seed of the bootstrap (0)")
    fit.add_argument("--smoothness", default="off", metavar="off|gcv|WEIGHT",
                     help="continuous: smoothness penalty (off, the thesis; gcv: weight by generalised "
                          "cross-validation; or a weight >= 0)")
    fit.add_argument("--cost-tol", default="1e-4", metavar="SHARE|none",
                     help="also stop when the cost fell by at most this share over five iterations (1e-4; noisy "
                          "curves crawl along the K-D-theta_ref valley where eq. 3.20 takes thousands of "
                          "iterations); none: eq. 3.20 only, as the thesis")
    fit.add_argument("--bands", type=Path, metavar="OUT.csv",
                     help="write the per phase point bands and active bounds to OUT.csv")
    fit.add_argument("--json", action="store_true", help="print JSON")


def _sections(text: str):
    from gaitstats.impedance.discrete import sections_of_set

    if text.upper() in ("A", "B", "C", "D"):
        return sections_of_set(text.upper())
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise GaitDataError(f"--sets {text!r}: give a table 3.1 set (A-D) or phases like 0,0.13,0.4,0.63.") from None


def _number(text, where):
    try:
        return float(text)
    except (TypeError, ValueError):
        raise GaitDataError(f"{where}: {text!r} is not a number.") from None


def parse_bounds(items) -> dict:
    """``--bounds`` arguments to ``{option: (lo, hi) or value}``; later items replace earlier ones.

    >>> parse_bounds(["K=10:300", "slope_c=0.01"])
    {'K_Nm_per_rad': (10.0, 300.0), 'slope_c_rad': 0.01}
    """
    out: dict = {}
    for item in items:
        if "=" not in item:
            path = Path(item)
            if not path.is_file():
                raise GaitDataError(f"--bounds {item!r}: neither KEY=LO:HI nor an existing file. Keys: "
                                    f"{sorted(BOUND_KEYS)}.")
            import yaml

            doc = yaml.safe_load(path.read_text()) or {}
            if not isinstance(doc, dict):
                raise GaitDataError(f"{path}: a bounds file maps keys {sorted(BOUND_KEYS)} to [lo, hi] or a number.")
            pairs = [(str(k), v, str(path)) for k, v in doc.items()]
        else:
            key, _, value = item.partition("=")
            pairs = [(key.strip(), value.strip(), f"--bounds {item}")]
        for key, value, where in pairs:
            if key not in BOUND_KEYS:
                raise GaitDataError(f"{where}: unknown bound {key!r}; use one of {sorted(BOUND_KEYS)}.")
            option, kind = BOUND_KEYS[key]
            if kind == "value":
                out[option] = _number(value, f"{where} ({key})")
                continue
            parts = value if isinstance(value, (list, tuple)) else str(value).split(":")
            if len(parts) != 2:
                raise GaitDataError(f"{where}: {key} needs LO:HI (or [lo, hi] in a file); got {value!r}.")
            lo, hi = (_number(v, f"{where} ({key})") for v in parts)
            if not lo < hi:
                raise GaitDataError(f"{where}: {key} lower bound {lo:g} must be below the upper {hi:g}.")
            out[option] = (lo, hi)
    return out


def _fit_function(args, unit, what, overrides):
    """``fit(phase, angle, velocity, moment, **extra) -> FitResult`` with the options of ``args``."""
    from gaitstats.impedance.continuous import TABLE_3_4_BOUNDS, fit_continuous
    from gaitstats.impedance.discrete import fit_discrete

    if args.scheme == "discrete":
        extra = {}
        if "lipschitz_Nm_per_pct" in overrides:
            extra["lipschitz_Nm_per_pct"] = overrides["lipschitz_Nm_per_pct"]
        if "theta_ref_deg" in overrides:
            lo, hi = overrides["theta_ref_deg"]
            if lo != -hi:
                raise GaitDataError(f"--bounds theta_ref={lo:g}:{hi:g}: the discrete fit bounds |theta_ref| <= c_1 "
                                    "(eq. 4.6); give a symmetric range, e.g. theta_ref=-45:45.")
            extra["ref_bound_rad"] = float(__import__("numpy").deg2rad(hi))
        other = sorted(set(overrides) - {"lipschitz_Nm_per_pct", "theta_ref_deg"})
        if other:
            raise GaitDataError(f"--bounds {other}: the discrete fit has K >= 0, D >= 0 (eq. 3.5) and takes only "
                                "theta_ref and lipschitz; use --scheme continuous for K, D and slope_c bounds.")
        if args.no_end_constraints:
            raise GaitDataError("--no-end-constraints: eq. 3.16-3.18 belong to the continuous fit "
                                "(--scheme continuous); the discrete fit has none.")

        def fit(t, a, v, m, **kw):
            return fit_discrete(t, a, v, m, section_starts=_sections(args.sets), stance_end=args.stance_end,
                                what=what, **extra, **kw)
        return fit
    mass = 1.0
    if unit == "N*m/kg":
        if args.mass is None:
            raise GaitDataError(f"{args.curves}: moments are per kg, and the table 3.4 bounds are N*m/rad; "
                                "give --mass KG (the body mass the bounds hold for).")
        mass = float(args.mass)
    b = dict(TABLE_3_4_BOUNDS[args.joint])
    b |= {k: v for k, v in overrides.items() if k in b}
    bounds = {"K_Nm_per_rad": tuple(v / mass for v in b["K_Nm_per_rad"]),
              "D_Nms_per_rad": tuple(v / mass for v in b["D_Nms_per_rad"]), "theta_ref_deg": b["theta_ref_deg"]}
    if "lipschitz_Nm_per_pct" in overrides:
        raise GaitDataError("--bounds lipschitz: eq. 3.8 belongs to the discrete fit (--scheme discrete); the "
                            "continuous fit's constant is slope_c (eq. 3.18).")
    slope_c = overrides.get("slope_c_rad", 0.0035)

    def fit(t, a, v, m, **kw):
        return fit_continuous(t, a, v, m, joint=args.joint, stance_end=args.stance_end, bounds=bounds,
                              slope_c_rad=slope_c, end_constraints=not args.no_end_constraints, what=what, **kw)
    return fit


def _blocks(table, source):
    """(condition, DataFrame of one condition) in file order; each block's cycles checked."""
    from gaitstats.impedance.curves import check_order

    groups = table.groupby("condition", sort=False) if "condition" in table.columns else [(None, table)]
    for condition, part in groups:
        part = part.copy()
        part.attrs["source"] = source
        within = "" if condition is None else f" of condition {condition!r}"
        if "cycle" in part.columns:
            for cycle, rows in part.groupby("cycle", sort=False):
                rows.attrs["source"] = source
                check_order(rows, within=f"{within} cycle {cycle!r}")
        else:
            check_order(part, within=within)
        yield condition, part


def _curves(part, joint, source, within):
    """Phase and (mean or per-cycle) angle, velocity, moment of one condition."""
    import numpy as np

    from gaitstats.impedance.curves import joint_curves

    if "cycle" not in part.columns:
        *curves, unit = joint_curves(part, joint)
        return curves, unit, 0
    per = []
    for _, rows in part.groupby("cycle", sort=False):
        rows = rows.copy()
        rows.attrs["source"] = source
        per.append(joint_curves(rows, joint))
    phase = per[0][0]
    for k, c in enumerate(per[1:], start=1):
        if c[0].shape != phase.shape or not np.allclose(c[0], phase):
            raise GaitDataError(f"{source}{within}: cycle {k + 1} has other cycle_pct values than the first; every "
                                "cycle must be sampled at the same % of the gait cycle.")
    return [phase, *(np.array([c[i] for c in per]) for i in (1, 2, 3))], per[0][4], len(per)


def _fit_one(args, part, condition, overrides, rng):
    import numpy as np

    from gaitstats.impedance import uncertainty

    source = str(args.curves)
    within = "" if condition is None else f" condition {condition}"
    curves, unit, n_cycles = _curves(part, args.joint, source, within)
    what = f"{source} ({args.joint}{',' + within if within else ''})"
    base = _fit_function(args, unit, what, overrides)
    cost_tol = None if args.cost_tol == "none" else _number(args.cost_tol, "--cost-tol")

    def fit_fn(*c, **kw):
        return base(*c, **({"cost_tol": cost_tol} | kw))
    t, angle, velocity, moment = curves
    mean = [a.mean(axis=0) for a in (angle, velocity, moment)] if n_cycles else [angle, velocity, moment]
    smoothness = None
    if args.smoothness != "off":
        if args.scheme != "continuous":
            raise GaitDataError("--smoothness: the penalty is defined for the continuous fit (--scheme continuous).")
        if args.smoothness == "gcv":
            stance = t < args.stance_end
            smoothness, gcv = uncertainty.choose_smoothness(lambda lam: fit_fn(t, *mean, smoothness=lam),
                                                            mean[0][stance], mean[1][stance])
            smoothness = {"rule": "generalised cross-validation", "weight": smoothness,
                          "candidates": gcv.to_dict(orient="records")}
        else:
            weight = _number(args.smoothness, "--smoothness")
            smoothness = {"rule": "given", "weight": weight}
    kw = {"smoothness": smoothness["weight"]} if smoothness else {}
    fit = fit_fn(t, *mean, **kw)
    doc = fit.to_dict()
    doc.update({"condition": condition, "joint": args.joint, "moment_unit": unit, "source": source,
                "cycles": n_cycles, "options": {"bounds": overrides, "end_constraints": not args.no_end_constraints,
                                                 "smoothness": smoothness or {"rule": "off", "weight": 0.0}}})
    stance = fit.phase
    sel = np.isin(t, stance)
    doc["sensitivity"] = uncertainty.sensitivity(fit, mean[0][sel], mean[1][sel])
    active = uncertainty.active_constraints(fit)
    doc["active_constraints"] = uncertainty.constraint_summary(fit, active)
    table = active
    if args.resamples > 0:
        if args.scheme == "discrete":
            def refit(*c):
                return fit_fn(*c, cost_tol=uncertainty.BOOTSTRAP_COST_TOL)
        else:
            def refit(*c):
                return fit_fn(*c, initial_ref_rad=fit.ref_angles_rad, cost_tol=uncertainty.BOOTSTRAP_COST_TOL, **kw)
        _, bands = uncertainty.bootstrap_bands(refit, t, angle, velocity, moment, rng=rng,
                                               resamples=args.resamples, level=args.level,
                                               fraction=args.undetermined, fit=fit, what=what)
        doc["bands"] = bands.summary()
        table = bands.table().merge(active, on="cycle_pct")
    table.insert(0, "condition", "" if condition is None else condition)
    return doc, table


def run(args: argparse.Namespace) -> int:
    """Fit and print; return the exit code."""
    import numpy as np
    import pandas as pd

    from gaitstats.impedance.curves import read_curves

    overrides = parse_bounds(args.bounds)
    table = read_curves(args.curves)
    rng = np.random.default_rng(args.seed)
    results, tables = [], []
    for condition, part in _blocks(table, str(args.curves)):
        doc, bands = _fit_one(args, part, condition, overrides, rng)
        results.append(doc)
        tables.append(bands)
    if args.bands is not None:
        pd.concat(tables, ignore_index=True).to_csv(args.bands, index=False)
    if args.json:
        print(json.dumps(results if len(results) > 1 else results[0], indent=1, allow_nan=False, default=_plain))
        return 0
    for doc in results:
        label = "" if doc["condition"] is None else f" condition {doc['condition']}"
        print(f"# {doc['source']} {doc['joint']}{label}: {doc['scheme']} fit, {doc['iterations']} iterations, "
              f"torque RMS error {doc['torque_rms_error_pct_of_peak']:.3g} % of peak")
        print("k_i (t^0..):", " ".join(f"{v:.6g}" for v in doc["stiffness_coeffs_Nm_per_rad"]))
        print("d_i (t^0..):", " ".join(f"{v:.6g}" for v in doc["damping_coeffs_Nms_per_rad"]))
        key = "ref_angles_rad" if doc["scheme"] == "discrete" else "theta_ref_coeffs_rad"
        print(f"{key}:", " ".join(f"{v:.6g}" for v in doc[key]))
        opts = doc["options"]
        print(f"options: bounds {doc['settings'].get('bounds', {}) or opts['bounds']}, end constraints "
              f"{'on' if opts['end_constraints'] else 'off'}, smoothness {opts['smoothness']['rule']} "
              f"({opts['smoothness']['weight']:g})")
        sens = doc["sensitivity"]
        print(f"conditioning: condition number {sens['condition_number']:.3g} (column-normalised Jacobian)")
        for u in sens["unresolved"][:1]:
            share = ", ".join(f"{k} {100 * v:.0f} %" for k, v in u["share"].items())
            print(f"  least resolved direction ({share}): 10 % of the bound ranges moves the torque by "
                  f"{u['torque_change_pct_of_peak_per_10pct_range']:.3g} % of peak")
        on = [k for k, v in doc["active_constraints"].items() if v["active"]]
        print("active bounds / constraints:", "; ".join(on) if on else "none")
        if "bands" in doc:
            b = doc["bands"]
            print(f"{100 * b['level']:g} % bands ({b['method']}, {b['resamples']} resamples, {b['failed']} failed):")
            for name, p in b["parameters"].items():
                flag = (f", NOT DETERMINED by the data over {100 * p['undetermined_share_of_stance']:.0f} % of stance"
                        if p["undetermined_share_of_stance"] else "")
                print(f"  {name}: median width {p['median_width']:.3g} "
                      f"({100 * p['median_width'] / p['bound_range']:.0f} % of the bound range){flag}")
    return 0


def _plain(value):
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)
