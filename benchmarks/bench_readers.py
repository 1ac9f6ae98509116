"""Reader throughput: a 100 000-row (500 s at 200 Hz) controller log, read with every check.

Goal: ≤ 2 s for 100 000 rows (the pandas C parser does it in ~0.2 s on the
reference machine).  Prints one JSON line; exit status 1 when the goal is missed.

    .venv/bin/python benchmarks/bench_readers.py [--rows 100000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import gzip
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gaitstats.io.prosthesis_log import JOINT_QUANTITIES, read_controller_log

#: Seconds a 100 000-row controller log may take to read.
GOAL_S_PER_100K_ROWS = 2.0


def write_log(path: Path, n_rows: int) -> None:
    """A plausible controller log of ``n_rows`` rows at 200 Hz (sine-wave joint signals)."""
    t = np.arange(n_rows) / 200.0
    phase = t % 1.0
    block = np.column_stack([t, phase, np.zeros_like(t), (phase < 0.3)] + [np.sin(t)] * 6)
    with gzip.open(path, "wt") as handle:
        columns = ["time_s", "phase", "state", "heel_contact"] + [f"ankle_{q}" for q in JOINT_QUANTITIES]
        handle.write(",".join(columns) + "\n")
        np.savetxt(handle, block, delimiter=",", fmt="%.6g")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long.csv.gz"
        write_log(path, args.rows)
        times = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            log = read_controller_log(path)
            times.append(time.perf_counter() - start)
        assert len(log.data) == args.rows
    best = min(times)
    goal = GOAL_S_PER_100K_ROWS * args.rows / 100_000
    print(json.dumps({"rows": args.rows, "best_s": round(best, 4), "goal_s": goal, "met": best <= goal}))
    return 0 if best <= goal else 1


if __name__ == "__main__":
    sys.exit(main())
