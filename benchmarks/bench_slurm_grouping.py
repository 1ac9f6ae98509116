"""Count sbatch submissions and time a SLURM run of the workflow with and without job grouping.

Run from the project root, as root (it starts a local SLURM with ``.ci/slurm-local.sh``)::

    .venv/bin/python benchmarks/bench_slurm_grouping.py results/metrics/brace.csv   # what README reports

Each case copies Snakefile, workflow/, config/ and ``tests/data/raw`` (as raw/) to a fresh
temporary folder and runs ``snakemake --workflow-profile workflow/profiles/slurm`` on the
partition ``debug`` with ``--cores`` = this machine's CPUs. "ungrouped" uses the same profile
with its ``group-components`` removed (each subject's job is then its own cluster job). Submissions are the
``submitted with SLURM jobid`` lines of the Snakemake log; wall time includes Snakemake's
start-up and its status polling (``--slurm-init-seconds-before-status-checks``, 3 s here).
The cluster is started (or reused) before and stopped after. Prints one JSON document.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
CLUSTER = ROOT / ".ci" / "slurm-local.sh"
PROFILE = ROOT / "workflow" / "profiles" / "slurm" / "config.yaml"
SUBMITTED = re.compile(r"submitted with SLURM jobid (\d+)")


def copy_workflow(dest: Path, *, grouped: bool) -> None:
    """The workflow and the small raw folder; without grouping, a profile without groups."""
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake")
    dest.mkdir()
    shutil.copy(ROOT / "Snakefile", dest)
    for folder in ("workflow", "config"):
        shutil.copytree(ROOT / folder, dest / folder, ignore=ignore)
    shutil.copytree(ROOT / "tests" / "data" / "raw", dest / "raw", ignore=ignore)
    if not grouped:
        profile = yaml.safe_load(PROFILE.read_text())
        profile.pop("groups", None)
        profile.pop("group-components", None)
        (dest / "workflow" / "profiles" / "slurm" / "config.yaml").write_text(
            yaml.safe_dump(profile, sort_keys=False)
        )


def run_case(workdir: Path, targets: list[str], *, timeout_s: int) -> dict:
    cmd = [
        "timeout", "-k", "30", str(timeout_s), sys.executable, "-m", "snakemake",
        "--workflow-profile", "workflow/profiles/slurm", "--cores", str(os.cpu_count()),
        "--slurm-init-seconds-before-status-checks", "3", *targets,
    ]  # fmt: skip
    env = {**os.environ, "SBATCH_PARTITION": "debug"}
    start = time.monotonic()
    run = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, env=env)
    wall_s = time.monotonic() - start
    jobs = len(re.findall(r"^Finished jobid: ", run.stderr, flags=re.MULTILINE))
    return {
        "returncode": run.returncode,
        "sbatch_submissions": len(SUBMITTED.findall(run.stderr)),
        "snakemake_jobs_finished": jobs,
        "wall_s": round(wall_s, 1),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("targets", nargs="*", help="snakemake targets (default: all)")
    parser.add_argument("--timeout", type=int, default=900, help="per run, s")
    parser.add_argument("--keep-cluster", action="store_true", help="do not run slurm-local.sh down")
    args = parser.parse_args()

    subprocess.run([str(CLUSTER), "up"], check=True, capture_output=True)
    cases = {}
    try:
        with tempfile.TemporaryDirectory(prefix="bench_slurm_") as tmp:
            for name, grouped in (("grouped", True), ("ungrouped", False)):
                workdir = Path(tmp) / name
                copy_workflow(workdir, grouped=grouped)
                cases[name] = run_case(workdir, args.targets, timeout_s=args.timeout)
    finally:
        if not args.keep_cluster:
            subprocess.run([str(CLUSTER), "down"], check=False)
    print(
        json.dumps(
            {
                "targets": args.targets or ["all"],
                "raw": "tests/data/raw",
                "cpus": os.cpu_count(),
                "python": platform.python_version(),
                "cases": cases,
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
