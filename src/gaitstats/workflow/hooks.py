"""What the Snakefile does when a run starts and ends (its ``onstart`` / ``onsuccess`` / ``onerror``).

A local run starts one pre-imported worker (:mod:`gaitstats.workflow.worker`) and stops it at
the end.  Not on a cluster: there each job runs on a node of its own (``workflow.local_exec``
is false on the login node, and the Snakemake a cluster job starts is not the main process).
"""

from __future__ import annotations

import sys
import threading

from gaitstats.workflow import worker


def start_run(workflow) -> list:
    """Start the run's worker if this run executes jobs here; the workers started (0 or 1)."""
    if not (worker.enabled() and workflow.local_exec and workflow.is_main_process):
        return []
    process = worker.start()
    if process is None:
        print("gaitstats: the pre-imported worker did not start (its message is above); "
              "each job runs in a process of its own.", file=sys.stderr)
        return []
    return [process]


def end_run(workers) -> None:
    """Stop the run's workers, and let Snakemake exit at once (:func:`cancel_scheduler_timers`)."""
    for process in workers:
        worker.stop(process)
    cancel_scheduler_timers()


def cancel_scheduler_timers() -> int:
    """Cancel the pending ``threading.Timer`` threads of this process; how many there were.

    Snakemake's scheduler starts a non-daemon ``threading.Timer`` at each scheduling pass to
    look again when its job-rate limit (``--max-jobs-per-timespan``, 100/1s) allows; the last
    one keeps the finished Snakemake alive for up to a second.  When the run has ended there
    is nothing left to schedule.
    """
    timers = [thread for thread in threading.enumerate() if isinstance(thread, threading.Timer)]
    for timer in timers:
        timer.cancel()
    return len(timers)
