"""Timing of the impedance fits (#20): discrete <= 2 s, continuous <= 10 s, five-condition family <= 30 s, one core.

Run: ``OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_impedance.py``.  Cases are the recovery cases of
tests/test_impedance_fit.py (table A.1 set A / table 3.2; table A.2 ankle) and the five Schwartz 2008 groups
(the bundled reference, children).
"""

import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_impedance_fit import _continuous_case, _set_a_case, _widened  # noqa: E402

from gaitstats.impedance.continuous import fit_continuous  # noqa: E402
from gaitstats.impedance.discrete import fit_discrete  # noqa: E402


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
    _time("five-condition family, Schwartz ankle", 30.0,
          lambda: family_map(table, "ankle", theta_ref_deg=(-30.0, 30.0)))


if __name__ == "__main__":
    main()
