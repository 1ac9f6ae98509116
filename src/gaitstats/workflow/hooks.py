"""What the Snakefile does when a run starts and ends (its ``onstart`` / ``onsuccess`` / ``onerror``).

A local run starts one pre-imported worker (:mod:`gaitstats.workflow.worker`) and stops it at
the end.  Not on a cluster: there each job runs on a node of its own (``workflow.local_exec``
is false on the login node, and the Snakemake a cluster job starts is not the main process).

The worker's imports take about 2 s, and the first jobs wait for them.  So the Snakefile
starts it ahead, while Snakemake is still reading the Snakefile and building the DAG
(:func:`start_ahead`; 0.6-0.7 s of every cold or incremental run, ``benchmarks/README.md``).
At that point Snakemake cannot yet say whether this is a dry run or a cluster run, so the
worker started ahead is only *offered*: ``onstart`` takes it for a local run
(:func:`start_run`) and stops it otherwise; a run that never gets to ``onstart`` (a dry run,
nothing to be done, ``--lint``, ``--report``, an error in the DAG) stops it when the Snakemake
process exits, having cost a fraction of a CPU-second in the background.

Both ``onstart`` and the end of a run also move the objects Snakemake's process holds into
the garbage collector's permanent generation (:func:`freeze_heap`): its collections during the
run then skip the modules and the DAG, and the interpreter's last collection at exit skips
them all (0.35-0.4 s at the end of every run, on one core, after the last job).
"""

from __future__ import annotations

import atexit
import gc
import sys
import threading

from gaitstats.workflow import worker

#: The worker :func:`start_ahead` started, until ``onstart`` takes it or the process exits.
_AHEAD: list = []


def start_ahead(workflow) -> None:
    """Start the worker while the Snakefile is read, for ``onstart`` to take (:func:`start_run`).

    Only in Snakemake's main process (not in the Snakemake a cluster job runs), only once per
    process, and not when ``GAITSTATS_WORKER`` is off.  If nothing takes it, it is stopped
    when this process exits.
    """
    if _AHEAD or not (worker.enabled() and workflow.is_main_process):
        return
    process = worker.start()
    if process is not None:
        _AHEAD.append(process)
        atexit.register(_stop_unused)
        worker.forward_interrupts()   # also for jobs that find it without onstart (--no-hooks)


def _stop_unused() -> None:
    """Stop the worker started ahead if no run took it."""
    while _AHEAD:
        worker.stop(_AHEAD.pop())


def _take_ahead():
    """The worker started ahead, if it is still there to take (else None)."""
    while _AHEAD:
        process = _AHEAD.pop()
        if process.poll() is None:
            return process
        worker.stop(process)   # it ended early (its message is above): clean up, start anew
    return None


def start_run(workflow) -> list:
    """Start the run's worker if this run executes jobs here; the workers started (0 or 1)."""
    freeze_heap()
    if not (worker.enabled() and workflow.local_exec and workflow.is_main_process):
        _stop_unused()
        return []
    process = _take_ahead() or worker.start()
    if process is None:
        print("gaitstats: the pre-imported worker did not start (its message is above); "
              "each job runs in a process of its own.", file=sys.stderr)
        return []
    worker.forward_interrupts()   # the jobs' threads wait for forks that Ctrl-C does not reach
    return [process]


def end_run(workers) -> None:
    """Stop the run's workers, and let Snakemake exit at once (:func:`cancel_scheduler_timers`,
    :func:`freeze_heap`)."""
    for process in workers:
        worker.stop(process)
    cancel_scheduler_timers()
    freeze_heap()


def freeze_heap() -> int:
    """Move every object this process holds to the garbage collector's permanent generation.

    Snakemake's process is short-lived and keeps its modules and DAG to the end: a collection
    that walks them frees nothing.  Frozen, they are still freed when their last reference
    goes; only reference cycles among them are not collected.  Returns how many objects are
    frozen (``gc.get_freeze_count``).
    """
    gc.freeze()
    return gc.get_freeze_count()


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
