"""The workflow on a real single-node SLURM, through workflow/profiles/slurm (docs/slurm.md).

`.ci/slurm-local.sh up` installs (apt) and starts munge, MariaDB, slurmdbd, slurmctld and
slurmd; the fixture stops them by PID afterwards, even when the test fails. The test needs
root and apt-get (or an installed SLURM); set GAITSTATS_SLURM_TEST=0 to skip it.
"""

import fcntl
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import copy_workflow, result_files, run_snakemake

pytestmark = pytest.mark.slurm

ROOT = Path(__file__).parent.parent
CLUSTER = ROOT / ".ci" / "slurm-local.sh"
LOCK = Path("/tmp/gaitstats-slurm.lock")  # one test run at a time uses the one cluster
SNAKEMAKE_TIMEOUT_S = 420  # a hang (recipe pitfall 2) fails the test instead of blocking CI
SUBMITTED = re.compile(r"submitted with SLURM jobid (\d+)")


def _skip_reason():
    if os.environ.get("GAITSTATS_SLURM_TEST", "1") == "0":
        return "GAITSTATS_SLURM_TEST=0"
    if os.geteuid() != 0:
        return "starting a local SLURM needs root"
    if shutil.which("apt-get") is None and shutil.which("slurmctld") is None:
        return "no apt-get to install SLURM, and no SLURM installed"
    return None


@pytest.fixture(scope="module")
def slurm_cluster():
    """A running single-node SLURM with accounting; partition 'debug'."""
    if reason := _skip_reason():
        pytest.skip(reason)
    with open(LOCK, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            up = subprocess.run(
                ["timeout", "-k", "10", "300", str(CLUSTER), "up"],
                capture_output=True,
                text=True,
            )
            if up.returncode == 3:
                pytest.skip(f"SLURM packages cannot be installed: {up.stderr.strip()}")
            if up.returncode == 4:
                pytest.skip(f"a SLURM not started by {CLUSTER.name} is present: {up.stderr.strip()}")
            assert up.returncode == 0, f"{CLUSTER} up failed:\n{up.stdout}\n{up.stderr}"
            yield "debug"
        finally:
            subprocess.run(["timeout", "-k", "10", "120", str(CLUSTER), "down"], check=False)


TARGET = "results/metrics/brace.csv"  # the brace subjects' jobs (grouped) and the study's job


def test_workflow_on_slurm_matches_local_run_byte_for_byte(slurm_cluster, tiny_run, tmp_path):
    """The brace part of the workflow on SLURM gives the same bytes as the session's local run.

    The brace study's table needs the jobs of its two subjects (submitted as one grouped
    cluster job) and the study's job: enough to exercise grouping, status checks and the
    shared file system, while keeping the test to a few minutes.
    """
    local, _ = tiny_run
    on_slurm = copy_workflow(tmp_path / "slurm")
    env = {**os.environ, "SBATCH_PARTITION": slurm_cluster}  # read by the profile, as on a cluster
    proc = run_snakemake(
        on_slurm,
        "--workflow-profile", "workflow/profiles/slurm",
        "--cores", str(os.cpu_count()),  # the profile's 8 would never fit this node
        "--slurm-init-seconds-before-status-checks", "3",
        TARGET,
        env=env,
        timeout_s=SNAKEMAKE_TIMEOUT_S,
    )  # fmt: skip
    log = proc.stderr
    job_ids = SUBMITTED.findall(log)
    assert job_ids, f"no SLURM submission in the snakemake log:\n{log[-3000:]}"
    # both subjects' jobs in one grouped submission, then the study's job (ungrouped: 3)
    assert len(job_ids) == 2, f"expected 2 cluster jobs (subjects grouped, then the study), not {len(job_ids)}"
    sacct = subprocess.run(
        ["sacct", "-X", "-n", "-P", "-j", ",".join(job_ids), "--format=JobID,Partition,State"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert sorted(sacct) == sorted(f"{job}|{slurm_cluster}|COMPLETED" for job in job_ids)

    tables, expected = result_files(on_slurm / "results"), result_files(local / "results")
    assert TARGET.removeprefix("results/") in tables, "the SLURM run did not write its target"
    assert [name for name in tables if tables[name] != expected.get(name)] == []
