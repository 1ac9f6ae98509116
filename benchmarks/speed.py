"""The VM's speed during a benchmark, and a verdict on a goal that says when the VM decided it.

On a shared VM the same run takes 30-45 % longer in one minute than in the next (benchmarks/README.md),
so a borderline goal can be decided by the hour it was measured in rather than by the code.

* :func:`speed_probe` times a fixed piece of one-core work right before and after each timed run:
  the probes show how far the machine's speed moved during the benchmark (:func:`noise_summary`).
  They are not used to correct the runs: a half-second probe does not predict a 20-s run's time
  on this VM (two one-process runs of 24.66 s each had probes of 0.149 and 0.126 s; a workflow
  run 11 % slower than the one before had a probe 54 % slower; quick run of 2026-12-24).
* :func:`verdict` calls a goal met or not met only when every repeat of the measurement (each
  pair of runs) is on the same side of it; otherwise it is "within the noise".

Used by ``bench_figures.py`` (run as a script from this folder).
"""

from __future__ import annotations

import statistics
import time

#: Every speed probe of this benchmark run, in order: (what it was next to, seconds).
PROBES: list[tuple[str, float]] = []


def speed_probe(label: str, repeats: int = 3) -> float:
    """The VM's speed now: seconds of a fixed piece of CPU work on one core, the median of ``repeats``.

    The work is of the kinds the workflow does, each on one core: a Python loop, a sort and an FFT
    in numpy, 0.05-0.18 s a repeat on the VMs seen so far.  Taken right before and after each
    timed run, it shows how fast the machine was during that run, and so how far two runs that a
    ratio compares ran on a machine of the same speed (``noise`` in the JSON).  Recorded in
    :data:`PROBES`.
    """
    import numpy as np

    rng = np.random.default_rng(19)
    values = rng.normal(size=1_000_000)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        total = 0
        for i in range(1_500_000):
            total += i % 7
        np.sort(values)
        np.fft.rfft(values)
        times.append(time.perf_counter() - start)
    seconds = statistics.median(times)
    PROBES.append((label, round(seconds, 4)))
    return seconds


def probed(label: str, seconds_before: float) -> dict:
    """The probe after a timed run, with the one before it: both and their mean (the run's speed)."""
    after = speed_probe(f"after {label}")
    return {"speed_probe_s": [round(seconds_before, 4), round(after, 4)],
            "speed_probe_mean_s": round((seconds_before + after) / 2, 4)}


def verdict(values: list[float], goal: float) -> str:
    """``met`` / ``not met`` when every repeat of a measurement is on one side of an upper-bound ``goal``.

    Parameters
    ----------
    values : list of float
        The repeats of one measurement: the ratio of each pair of runs, each timed incremental
        run, or a median taken two ways (``bench_figures.py``: best and typical round).
    goal : float
        The upper bound the values should not exceed (a value at it meets it).

    Returns
    -------
    str
        ``"met"``, ``"not met"``, or ``"within the noise"`` when the repeats disagree.
    """
    good = [v <= goal for v in values]
    if all(good):
        return "met"
    return "not met" if not any(good) else "within the noise"


def noise_summary() -> dict:
    """All probes of the run, and how far the VM's speed moved: max / min - 1 (0.1 = 10 %)."""
    seconds = [s for _, s in PROBES]
    if not seconds:
        return {}
    return {"probes": [{"next_to": label, "s": s} for label, s in PROBES],
            "fastest_s": min(seconds), "slowest_s": max(seconds),
            "spread": round(max(seconds) / min(seconds) - 1, 3),
            "note": "speed_probe: a fixed piece of one-core work (0.05-0.18 s seen) right before and after each timed run; "
                    "spread = slowest / fastest - 1 over the benchmark. The runs are not corrected by it (a probe "
                    "does not predict a whole run's time on this VM); a goal is met or not only when its repeats "
                    "agree (verdict)"}
