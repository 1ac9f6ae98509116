"""Time :func:`gaitstats.nonlinear.kantz_stretching` against a plain-NumPy evaluation of the same definition.

Run from the project root::

    .venv/bin/python benchmarks/bench_kantz.py            # N = 1e3, 1e4, 1e5
    .venv/bin/python benchmarks/bench_kantz.py --sizes 1000 10000 --repeats 5

Each case is a Hénon x series (a = 1.4, b = 0.3, from (0.1, 0.1), 1000 iterates
discarded) embedded in m = 2..3 with delay 1, steps 20, Theiler window 0 and the five
default ``lyap_k`` radii (range/1000 .. range/100).  The kernel is timed warm (first call
excluded, best of ``--repeats``).  The plain-NumPy reference loops over reference points
in Python with vectorised distances to all others (O(N^2)); above ``--plain-max-n`` it
runs on the first ``--plain-sample`` reference points only and its time is extrapolated
linearly (marked ``"plain_extrapolated": true``).  Where the reference runs in full,
the two results are compared (largest |dS| and whether every count agrees).

The speed targets live here, not in the tests: at N = 1e4 the kernel should be at least 8x
faster than the plain-NumPy reference (``meets_speedup_goal``), and take at most twice TISEAN
3.0.1 ``lyap_k`` (0.14 s on the development machine for this case; ``meets_target``).
Prints one JSON document.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time

import numpy as np

from gaitstats.nonlinear import kantz_stretching, lyap_k_radii

#: lyap_k -m2 -M3 -d1 -s20 -t0 on the N = 1e4 Hénon series, seconds (development machine).
TISEAN_SECONDS_N10K = 0.14
TARGET_FACTOR = 2.0
#: Issue goal: at N = 1e4 at least this many times faster than the plain-NumPy reference.
SPEEDUP_GOAL_N10K = 8.0
OPTIONS = {"dim_min": 2, "dim_max": 3, "delay": 1, "steps": 20, "theiler_window": 0}


def henon_x(n: int) -> np.ndarray:
    x, y, out = 0.1, 0.1, np.empty(n)
    for k in range(n + 1000):
        x, y = 1.0 - 1.4 * x * x + y, 0.3 * x
        if k >= 1000:
            out[k - 1000] = x
    return out


def plain_numpy(x, *, dim_min, dim_max, delay, steps, theiler_window, radii, n_reference=None):
    """The lyap_k definition with one Python iteration per reference point (the slow baseline)."""
    y = (x - x.min()) / (x.max() - x.min())
    n_ref = len(y) - steps - (dim_max - 1) * delay
    eps2 = (np.asarray(radii) / (x.max() - x.min())) ** 2
    vectors = np.column_stack([y[k * delay:k * delay + n_ref + steps] for k in range(dim_max)])
    dims = range(dim_min, dim_max + 1)
    log_sum = np.zeros((len(radii), len(dims), steps + 1))
    count = np.zeros((len(radii), len(dims), steps + 1), dtype=np.int64)
    index = np.arange(n_ref)
    for i in range(n_ref if n_reference is None else n_reference):
        cum = np.cumsum((vectors[:n_ref] - vectors[i]) ** 2, axis=1)
        allowed = np.abs(index - i) > theiler_window
        for a, m in enumerate(dims):
            for e, limit in enumerate(eps2):
                nbrs = np.flatnonzero(allowed & (cum[:, m - 1] <= limit))
                if nbrs.size == 0:
                    continue
                shift = np.arange(steps + 1)
                future = ((vectors[i + shift, None, :m] - vectors[nbrs[None, :] + shift[:, None], :m]) ** 2).sum(-1)
                positive = future > 0
                n = positive.sum(axis=1)
                ok = n > 0
                mean = np.where(positive, future, 0.0).sum(axis=1)[ok] / n[ok]
                log_sum[e, a, ok] += 0.5 * np.log(mean)
                count[e, a, ok] += 1
    return log_sum, count


def _as_arrays(table, radii, dims, steps):
    s = np.full((len(radii), len(dims), steps + 1), np.nan)
    c = np.zeros(s.shape, dtype=np.int64)
    for row in table.itertuples(index=False):
        e, a = list(radii).index(row.epsilon), row.dim - dims[0]
        s[e, a, row.dn], c[e, a, row.dn] = row.S, row.count
    return s, c


def bench(n: int, *, repeats: int, plain_max_n: int, plain_sample: int) -> dict:
    x = henon_x(n)
    radii = lyap_k_radii(x)
    kantz_stretching(x, radii=radii, **OPTIONS)  # warm-up: imports, first-touch memory
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        table = kantz_stretching(x, radii=radii, **OPTIONS)
        times.append(time.perf_counter() - start)
    result = {"n": n, "kernel_s_best": min(times), "kernel_s_median": float(np.median(times)),
              "rows": len(table)}
    n_ref = n - OPTIONS["steps"] - (OPTIONS["dim_max"] - 1) * OPTIONS["delay"]
    full = n <= plain_max_n
    sample = n_ref if full else min(plain_sample, n_ref)
    start = time.perf_counter()
    log_sum, count = plain_numpy(x, radii=radii, n_reference=sample, **OPTIONS)
    plain = (time.perf_counter() - start) * n_ref / sample
    result.update({"plain_numpy_s": plain, "plain_extrapolated": not full,
                   "speedup": plain / result["kernel_s_best"]})
    if full:
        dims = list(range(OPTIONS["dim_min"], OPTIONS["dim_max"] + 1))
        ours_s, ours_c = _as_arrays(table, radii, dims, OPTIONS["steps"])
        with np.errstate(invalid="ignore", divide="ignore"):
            plain_s = np.where(count > 0, log_sum / count, np.nan)
        result["counts_identical"] = bool(np.array_equal(ours_c, count))
        result["max_abs_dS"] = float(np.nanmax(np.abs(ours_s - plain_s)))
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--plain-max-n", type=int, default=10000)
    parser.add_argument("--plain-sample", type=int, default=2000)
    args = parser.parse_args()
    cases = [bench(n, repeats=args.repeats, plain_max_n=args.plain_max_n, plain_sample=args.plain_sample)
             for n in args.sizes]
    target = TARGET_FACTOR * TISEAN_SECONDS_N10K
    at_10k = [c["kernel_s_best"] for c in cases if c["n"] == 10000]
    speedup_10k = [c["speedup"] for c in cases if c["n"] == 10000]
    print(json.dumps({
        "case": "henon x, " + ", ".join(f"{k}={v}" for k, v in OPTIONS.items()) + ", 5 default lyap_k radii",
        "machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine(),
                    "numpy": np.__version__},
        "tisean_lyap_k_s_at_n10000": TISEAN_SECONDS_N10K,
        "target_s_at_n10000": target,
        "meets_target": (at_10k[0] <= target) if at_10k else None,
        "speedup_goal_at_n10000": SPEEDUP_GOAL_N10K,
        "meets_speedup_goal": (speedup_10k[0] >= SPEEDUP_GOAL_N10K) if speedup_10k else None,
        "results": cases,
    }, indent=1, default=lambda v: None if isinstance(v, float) and math.isnan(v) else v))


if __name__ == "__main__":
    main()
