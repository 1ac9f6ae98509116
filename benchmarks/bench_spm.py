"""SPM cost per study: :func:`gaitstats.stats.spm.spm_tables` on cycle tables of the demo studies' shape.

Goal: ≤ 5 s per study on one core with the parametric tests (config ``spm.nonparametric: never``);
the spm1d import (once per study job) is reported apart.  The studies are the demo's as config/config.yaml tests them:
reference-angle sets (one subject, 4 sets × 20 cycles, 3 signals, one-way ANOVA + 6 post-hoc),
continuous vs discrete (one subject, 2 × 30 cycles, 5 signals, two-sample t) and slopes (3 subject /
device groups of 3-5 slopes × 10 cycles, 4 signals, one-way ANOVA + post-hoc).  The curves are
smooth Gaussian noise (FWHM 20 %) around a sine; the cost does not depend on their shape.  The
nonparametric time (``auto``'s alternative, 1000 permutations) is reported beside it, without a goal.
Prints one JSON line; exit status 1 when the goal is missed.  Pin to one core with ``taskset -c 0``.

    taskset -c 0 .venv/bin/python benchmarks/bench_spm.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np
import pandas as pd

#: Seconds one study's SPM may take on one core, parametric.
GOAL_S_PER_STUDY = 5.0

#: study -> (groups as [(subject, device, levels)], cycles per level, signals)
STUDIES = {
    "reference_angle_sets": ([("AB01", "L-shape simulator", ["A", "B", "C", "D"])], 20,
                             ["ankle_angle_deg", "ankle_moment_Nm_per_kg", "ankle_power_W_per_kg"]),
    "continuous_vs_discrete": ([("AMP01", "AMPRO II", ["discrete", "continuous"])], 30,
                               ["ankle_angle_deg", "ankle_moment_Nm_per_kg", "ankle_power_W_per_kg",
                                "knee_angle_deg", "knee_moment_Nm_per_kg"]),
    "slopes": ([("AB02", "AMPRO II", [-10.0, -5.0, 0.0, 5.0, 10.0]), ("AMP01", "AMPRO II", [-5.0, 0.0, 5.0]),
                ("AMP01", "microprocessor knee", [-5.0, 0.0, 5.0])], 10,
               ["ankle_angle_deg", "ankle_moment_Nm_per_kg", "knee_angle_deg", "knee_moment_Nm_per_kg"]),
}


def cycle_table(groups, n_cycles: int, signals, rng) -> pd.DataFrame:
    """A study's long cycle table: subject, trial, side, device, condition, cycle, cycle_pct, signals."""
    from scipy.ndimage import gaussian_filter1d

    pct = np.arange(101.0)
    frames = []
    for subject, device, levels in groups:
        for level in levels:
            n = n_cycles * 101
            frame = {"subject": subject, "trial": f"{device}_{level}", "side": "right", "device": device,
                     "condition": level, "cycle": np.repeat(np.arange(n_cycles), 101), "cycle_pct": np.tile(pct, n_cycles)}
            for s in signals:
                noise = gaussian_filter1d(rng.standard_normal((n_cycles, 181)), 20 / 2.355, axis=1)[:, 40:141]
                frame[s] = (np.sin(2 * np.pi * pct / 100) + noise).ravel()
            frames.append(pd.DataFrame(frame))
            assert len(frames[-1]) == n
    return pd.concat(frames, ignore_index=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    import spm1d  # noqa: F401  (its import is paid once per study job)
    from gaitstats.stats.spm import SpmSettings, spm_tables
    import_s = time.perf_counter() - t0
    rng = np.random.default_rng(0)
    out = {"goal_s_per_study": GOAL_S_PER_STUDY, "import_spm1d_s": round(import_s, 3),
           "cpus": sorted(os.sched_getaffinity(0)), "load_1min": os.getloadavg()[0], "studies": {}}
    ok = True
    for study, (groups, n_cycles, signals) in STUDIES.items():
        table = cycle_table(groups, n_cycles, signals, rng)
        levels = list(dict.fromkeys(lvl for _, _, lv in groups for lvl in lv))
        times = {}
        for rule in ("never", "always"):
            settings = SpmSettings(nonparametric=rule, min_subjects=6)
            best = np.inf
            for _ in range(args.repeats):
                t = time.perf_counter()
                tables = spm_tables(table, signals=signals, within="condition", levels=levels, by=["device"],
                                    settings=settings, source=study)
                best = min(best, time.perf_counter() - t)
            times["parametric" if rule == "never" else "nonparametric"] = round(best, 3)
        n_tests = int((tables["tests"]["status"] == "computed").sum())
        verdict = times["parametric"] <= GOAL_S_PER_STUDY   # the import is reported apart: the job pays it once
        ok &= verdict
        out["studies"][study] = {**{f"{k}_s": v for k, v in times.items()}, "tests": n_tests,
                                 "parametric_with_import_s": round(times["parametric"] + import_s, 3),
                                 "meets_goal": bool(verdict)}
    print(json.dumps(out))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
