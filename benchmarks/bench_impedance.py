"""Timing of the impedance fits (#20, #35): discrete <= 2 s, continuous <= 10 s, five-condition family <= 30 s,
a fit with 100-resample bootstrap bands <= 30 s per joint and speed group, one core.

Run: ``OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_impedance.py [--coverage N]``.  Cases are the recovery
cases of tests/test_impedance_fit.py (table A.1 set A / table 3.2; table A.2 ankle), the five Schwartz 2008 groups
(the bundled reference, children), and for the bands (#35) 20 noisy cycles of the table A.2 ankle
(``synthetic.noisy_cycles``: 1 % torque noise, 0.5 deg angle error) and the Schwartz Free ankle mean curve.
``--coverage N`` repeats the issue's coverage study on N simulated data sets (100 resamples each, about
20 s a set) and prints, per parameter, the smallest share of stance points whose 95 % band covers the truth
(goal >= 0.9 in every set) and the median band width and error as shares of the bound range.
"""

import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_impedance_fit import _continuous_case, _set_a_case, _widened  # noqa: E402

import numpy as np  # noqa: E402

from gaitstats.impedance import uncertainty  # noqa: E402
from gaitstats.impedance.continuous import fit_continuous  # noqa: E402
from gaitstats.impedance.discrete import fit_discrete  # noqa: E402
from gaitstats.impedance.synthetic import noisy_cycles  # noqa: E402


def _time(label, limit_s, fn):
    t0 = time.perf_counter()
    out = fn()
    elapsed = time.perf_counter() - t0
    print(f"{label:<40} {elapsed:7.2f} s  (limit {limit_s:g} s) {'ok' if elapsed <= limit_s else 'TOO SLOW'}")
    return out


def main():
    t, theta, omega, tau, *_ , starts = _set_a_case()
    _time("discrete fit, set A (eq. 3.2-3.8)", 2.0, lambda: fit_discrete(t, theta, omega, tau, section_starts=starts))
    t, theta, omega, tau = _continuous_case("ankle")
    _time("continuous fit, ankle (eq. 3.11-3.20)", 10.0,
          lambda: fit_continuous(t, theta, omega, tau, joint="ankle", bounds=_widened("ankle")))
    from gaitstats.impedance.reference import family_map, read_reference

    table = read_reference("schwartz2008_children")
    _, _, results = _time("five-condition family, Schwartz ankle", 30.0,
                          lambda: family_map(table, "ankle", theta_ref_deg=(-30.0, 30.0)))
    _time("fit + 100-resample cycle bands, 20 noisy cycles", 30.0, lambda: _noisy_bands(0, 100))
    from gaitstats.impedance.reference import condition_uncertainty, conditions

    free = conditions(table).index("Free")
    _time("Schwartz Free ankle, 100-resample bands", 30.0,
          lambda: condition_uncertainty(table[table["condition"] == "Free"], "ankle", [results[free]],
                                        rng=np.random.default_rng(0), resamples=100, level=0.95, fraction=0.5,
                                        theta_ref_deg=(-30.0, 30.0)))
    if "--coverage" in sys.argv:
        _coverage(int(sys.argv[sys.argv.index("--coverage") + 1]))


def _noisy_bands(seed, resamples):
    rng = np.random.default_rng(100 + seed)
    t, theta, omega, tau, truth = noisy_cycles("ankle", n_cycles=20, rng=rng)
    b = _widened("ankle")
    fit = fit_continuous(t, theta.mean(0), omega.mean(0), tau.mean(0), joint="ankle", bounds=b,
                         cost_tol=uncertainty.BOOTSTRAP_COST_TOL)

    def refit(*c):
        return fit_continuous(*c, joint="ankle", bounds=b, initial_ref_rad=fit.ref_angles_rad,
                              cost_tol=uncertainty.BOOTSTRAP_COST_TOL)
    _, bands = uncertainty.bootstrap_bands(refit, t, theta, omega, tau, rng=rng, resamples=resamples, fit=fit)
    stance = t < 0.63
    return bands, {"K": truth["K"][stance], "D": truth["D"][stance], "theta_ref": np.rad2deg(truth["theta_ref"][stance])}


def _coverage(n_sets):
    stats = {name: {"cover": [], "width": [], "error": []} for name in uncertainty.PARAMETERS}
    for seed in range(n_sets):
        bands, truth = _noisy_bands(seed, 100)
        for name, true in truth.items():
            r = bands.ranges[name]
            stats[name]["cover"].append(np.mean((bands.lower[name] <= true + 1e-9) & (true <= bands.upper[name] + 1e-9)))
            stats[name]["width"].append(np.median(bands.width(name)) / r)
            stats[name]["error"].append(np.max(np.abs(bands.estimate[name] - true)) / r)
    for name, s in stats.items():
        print(f"{name:<10} coverage: smallest {min(s['cover']):.2f}, median {np.median(s['cover']):.2f} over {n_sets} "
              f"sets (goal >= 0.9 each) {'ok' if min(s['cover']) >= 0.9 else 'BELOW GOAL'}; median band width "
              f"{100 * np.median(s['width']):.0f} % of range; largest error of the estimate "
              f"{100 * np.median(s['error']):.0f} % (median over sets)")


if __name__ == "__main__":
    main()
