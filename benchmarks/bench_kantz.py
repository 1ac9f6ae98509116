"""Time :func:`gaitstats.nonlinear.kantz_stretching` against TISEAN ``lyap_k`` and a plain-NumPy evaluation.

Run from the project root::

    .venv/bin/python benchmarks/bench_kantz.py            # N = 1e3, 1e4, 1e5
    .venv/bin/python benchmarks/bench_kantz.py --sizes 1000 10000 --repeats 5

Each case is a Hénon x series (a = 1.4, b = 0.3, from (0.1, 0.1), 1000 iterates
discarded; the first N values of the series of ``../shared/reference/kantz/timing.json``)
embedded in m = 2..3 with delay 1, steps 20, Theiler window 0 and the five default
``lyap_k`` radii (range/1000 .. range/100).

* ``kernel_s_best``: warm (first call excluded), best of ``--repeats`` (more for a short case:
  as many as fit in ``MIN_TOTAL_S``).
* ``cold_process_s``: a fresh ``python -c`` that imports gaitstats, calls
  ``kantz_stretching`` once (numba's compiled code comes from its cache) and exits:
  what one ``gaitstats kantz`` costs, comparable to TISEAN's wall time, which includes
  its process start and ASCII read.
* ``neighbour_pairs``: ordered neighbour pairs over radii and dimensions, compared with
  TISEAN's count in ``timing.json`` (``pairs_identical_to_tisean``).
* The plain-NumPy reference loops over reference points in Python (O(N^2)); above
  ``--plain-max-n`` it runs on the first ``--plain-sample`` points and is extrapolated.
  Where it runs in full the results are compared (largest |dS|, identical counts).

Goal (issue #19): the kernel (warm) at most 1.0x TISEAN ``lyap_k`` at N = 1e4 and 1e5,
with identical pair counts.  The cold process is reported beside it; its floor,
``import_floor_s`` (a process that only starts Python and imports numpy, pandas, numba and
gaitstats.nonlinear), is measured too: at small N that floor, not the kernel, is the cost.  TISEAN's times are those of ``timing.json`` (the same kind of
2-vCPU machine, gcc -O2), or the constants below without ``../shared``.

``--tisean PATH`` times a ``lyap_k`` binary of your own (TISEAN 3.0.1, built with gcc -O2;
gaitstats does not ship one) on this machine instead, beside the kernel: the same series
written as ASCII (``%.17g``, one per line), ``-m2 -M3 -d1 -s20 -t0 -V0``, wall time of the
process, median of ``--repeats``; its output is compared with the kernel's table
(``tisean_here``: every block's reference-point counts identical, largest |dS| against
its 7 printed digits).  Prints one JSON document.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gaitstats.nonlinear import kantz_stretching, lyap_k_radii

#: TISEAN 3.0.1 lyap_k -m2 -M3 -d1 -s20 -t0 on these series, wall seconds and neighbour pairs
#: (../shared/reference/kantz/timing.json, median of 3; used when that file is absent).
TIMING_JSON = Path(__file__).resolve().parents[1].parent / "shared" / "reference" / "kantz" / "timing.json"
TISEAN_FALLBACK = {1000: (0.0041, 16932), 10000: (0.138, 1647316), 100000: (9.8365, 160883494)}
#: Issue #19 goal: at most this multiple of TISEAN's time.
TARGET_FACTOR = 1.0
OPTIONS = {"dim_min": 2, "dim_max": 3, "delay": 1, "steps": 20, "theiler_window": 0}


#: A case is repeated until its runs add up to this much time (at most MAX_REPEATS times).
MIN_TOTAL_S = 0.25
MAX_REPEATS = 200


def henon_x(n: int) -> np.ndarray:
    x, y, out = 0.1, 0.1, np.empty(n)
    for k in range(n + 1000):
        x, y = 1.0 - 1.4 * x * x + y, 0.3 * x
        if k >= 1000:
            out[k - 1000] = x
    return out


def tisean_reference() -> dict[int, tuple[float, int]]:
    """{N: (lyap_k wall seconds, neighbour pairs)} from timing.json, or the fallback constants."""
    if not TIMING_JSON.exists():
        return dict(TISEAN_FALLBACK)
    data = json.loads(TIMING_JSON.read_text())
    return {int(n): (float(data["seconds_median_of_3"][n]["tisean_lyap_k"]), int(data["neighbour_pairs_total"][n]))
            for n in data["neighbour_pairs_total"]}


def tisean_here(binary: Path, x: np.ndarray, table, repeats: int, folder: Path) -> dict:
    """Time ``lyap_k`` at ``binary`` on ``x`` (median of ``repeats`` runs) and compare its output with ``table``."""
    data, out = folder / f"henon_{len(x)}.dat", folder / f"henon_{len(x)}.lyap_k"
    data.write_text("".join(f"{v:.17g}\n" for v in x))   # as the reference input.dat: exact doubles
    command = [str(binary), str(data), f"-m{OPTIONS['dim_min']}", f"-M{OPTIONS['dim_max']}", f"-d{OPTIONS['delay']}",
               f"-s{OPTIONS['steps']}", f"-t{OPTIONS['theiler_window']}", "-o", str(out), "-V0"]
    runs = []
    for _ in range(repeats):
        out.unlink(missing_ok=True)
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        runs.append(time.perf_counter() - start)
    blocks = []   # (epsilon, dim, {dn: (S, count)}) in lyap_k's order: epsilon, then dimension
    for line in out.read_text().splitlines():
        if line.startswith("#epsilon="):
            fields = line.split()
            blocks.append((float(fields[1]), int(fields[3]), {}))
        elif line.strip():
            dn, value, count = line.split()
            blocks[-1][2][int(dn)] = (float(value), int(count))
    ours = {(row.dim, row.dn, i): (row.S, row.count)
            for i, (_, group) in enumerate(table.groupby("epsilon", sort=True)) for row in group.itertuples()}
    epsilons = sorted({e for e, _, _ in blocks})
    counts_identical, largest = True, 0.0
    for epsilon, dim, rows in blocks:
        i = epsilons.index(epsilon)
        for dn, (value, count) in rows.items():
            mine = ours.get((dim, dn, i))
            if mine is None or mine[1] != count:
                counts_identical = False
                continue
            largest = max(largest, abs(mine[0] - value))
    printed = {(dim, dn, epsilons.index(e)) for e, dim, rows in blocks for dn in rows}
    return {"tisean_lyap_k_s": float(np.median(runs)), "tisean_runs_s": runs, "command": " ".join(command[:1] + command[2:]),
            "blocks": len(blocks), "counts_identical": counts_identical and printed == set(ours),
            "max_abs_dS_vs_printed": largest}


def cold_process_s(n: int) -> float:
    """Wall time of one fresh process that computes the N-sample case once."""
    code = ("import sys; sys.path.insert(0, 'benchmarks'); from bench_kantz import henon_x, OPTIONS; "
            "from gaitstats.nonlinear import kantz_stretching, lyap_k_radii; "
            f"x = henon_x({n}); kantz_stretching(x, radii=lyap_k_radii(x), **OPTIONS)")
    # the series is generated in Python (~0.1 s per 1e5): time it alone and subtract it
    gen = f"import sys; sys.path.insert(0, 'benchmarks'); from bench_kantz import henon_x; henon_x({n})"
    root = Path(__file__).resolve().parents[1]
    times = {}
    for name, source in (("full", code), ("series", gen)):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", source], cwd=root, check=True)
        times[name] = time.perf_counter() - start
    return times["full"] - times["series"] + _python_start_s()


def _python_start_s() -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    return time.perf_counter() - start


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


def bench(n: int, *, repeats: int, plain_max_n: int, plain_sample: int, tisean: dict,
          binary: Path | None = None, folder: Path | None = None) -> dict:
    x = henon_x(n)
    radii = lyap_k_radii(x)
    kantz_stretching(x, radii=radii, **OPTIONS)  # warm-up: imports, compiled code, first-touch memory
    times = []
    # at least `repeats`; a millisecond-scale case as many times as fit in a quarter second, so that one
    # slow moment of a shared machine does not decide its best time
    while len(times) < repeats or (sum(times) < MIN_TOTAL_S and len(times) < MAX_REPEATS):
        start = time.perf_counter()
        table = kantz_stretching(x, radii=radii, **OPTIONS)
        times.append(time.perf_counter() - start)
    result = {"n": n, "kernel_s_best": min(times), "kernel_s_median": float(np.median(times)),
              "cold_process_s": cold_process_s(n), "rows": len(table),
              "neighbour_pairs": table.attrs["neighbour_pairs"]}
    if binary is not None:   # TISEAN on this machine, its output against the kernel's
        here = tisean_here(binary, x, table, repeats, folder)
        seconds = here["tisean_lyap_k_s"]
        result.update({"tisean_here": here, "tisean_lyap_k_s": seconds,
                       "ratio_warm_to_tisean": result["kernel_s_best"] / seconds,
                       "ratio_cold_to_tisean": result["cold_process_s"] / seconds})
        if n in tisean:
            result["pairs_identical_to_tisean"] = tisean[n][1] == result["neighbour_pairs"]
        result["meets_goal"] = bool(result["ratio_warm_to_tisean"] <= TARGET_FACTOR and here["counts_identical"]
                                    and result.get("pairs_identical_to_tisean", True))
    elif n in tisean:
        seconds, pairs = tisean[n]
        result.update({"tisean_lyap_k_s": seconds, "pairs_identical_to_tisean": pairs == result["neighbour_pairs"],
                       "ratio_warm_to_tisean": result["kernel_s_best"] / seconds,
                       "ratio_cold_to_tisean": result["cold_process_s"] / seconds})
        result["meets_goal"] = bool(result["ratio_warm_to_tisean"] <= TARGET_FACTOR
                                    and result["pairs_identical_to_tisean"])
    n_ref = n - OPTIONS["steps"] - (OPTIONS["dim_max"] - 1) * OPTIONS["delay"]
    full = n <= plain_max_n
    sample = n_ref if full else min(plain_sample, n_ref)
    start = time.perf_counter()
    log_sum, count = plain_numpy(x, radii=radii, n_reference=sample, **OPTIONS)
    plain = (time.perf_counter() - start) * n_ref / sample
    result.update({"plain_numpy_s": plain, "plain_extrapolated": not full,
                   "speedup_over_plain": plain / result["kernel_s_best"]})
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
    parser.add_argument("--tisean", type=Path, help="a TISEAN lyap_k binary to time on this machine (see above)")
    args = parser.parse_args()
    if args.tisean is not None and not os.access(args.tisean, os.X_OK):
        parser.error(f"--tisean {args.tisean}: not an executable file")
    tisean = tisean_reference()
    with tempfile.TemporaryDirectory(prefix="bench_kantz_") as folder:
        cases = [bench(n, repeats=args.repeats, plain_max_n=args.plain_max_n, plain_sample=args.plain_sample,
                       tisean=tisean, binary=args.tisean, folder=Path(folder)) for n in args.sizes]
    floor_code = "import numpy, pandas, numba, gaitstats.nonlinear, gaitstats._kantz_kernel"
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", floor_code], check=True)
    import_floor_s = time.perf_counter() - start
    judged = [c["meets_goal"] for c in cases if c["n"] in (10000, 100000) and "meets_goal" in c]
    print(json.dumps({
        "case": "henon x, " + ", ".join(f"{k}={v}" for k, v in OPTIONS.items()) + ", 5 default lyap_k radii",
        "machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine(),
                    "numpy": np.__version__, "load_average_1min": round(os.getloadavg()[0], 2)},
        "tisean_source": (f"measured here: {args.tisean}" if args.tisean is not None
                          else str(TIMING_JSON) if TIMING_JSON.exists() else "fallback constants"),
        "target_factor": TARGET_FACTOR,
        "import_floor_s": import_floor_s,
        "meets_goal_at_1e4_and_1e5": all(judged) if judged else None,
        "results": cases,
    }, indent=1, default=lambda v: None if isinstance(v, float) and math.isnan(v) else v))


if __name__ == "__main__":
    main()
