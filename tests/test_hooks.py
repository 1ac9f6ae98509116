"""The Snakefile's start and end of a run (gaitstats.workflow.hooks)."""

import threading
from types import SimpleNamespace

from gaitstats.workflow import hooks, worker


def test_end_of_run_cancels_pending_timers_so_the_process_can_exit():
    """Snakemake's scheduler leaves a non-daemon Timer behind; the interpreter waits for it at exit."""
    fired = []
    timer = threading.Timer(60.0, lambda: fired.append(True))
    timer.start()
    hooks.end_run([])
    timer.join(timeout=10.0)
    assert not timer.is_alive() and not fired


def test_no_worker_for_a_cluster_run_or_a_job_process(monkeypatch):
    monkeypatch.delenv(worker.SWITCH_ENV, raising=False)
    for local_exec, is_main in ((False, True), (True, False)):
        assert hooks.start_run(SimpleNamespace(local_exec=local_exec, is_main_process=is_main)) == []


def test_no_worker_when_switched_off(monkeypatch):
    monkeypatch.setenv(worker.SWITCH_ENV, "off")
    assert hooks.start_run(SimpleNamespace(local_exec=True, is_main_process=True)) == []


def test_a_local_run_starts_and_ends_one_worker(monkeypatch, tmp_path):
    monkeypatch.delenv(worker.SWITCH_ENV, raising=False)
    start = worker.start
    monkeypatch.setattr(worker, "start", lambda: start(str(tmp_path)))
    workers = hooks.start_run(SimpleNamespace(local_exec=True, is_main_process=True))
    try:
        assert len(workers) == 1 and workers[0].poll() is None
    finally:
        hooks.end_run(workers)
        monkeypatch.delenv(worker.SOCKET_ENV, raising=False)
    assert workers[0].poll() is not None
    assert not list(tmp_path.iterdir())     # its socket folder is gone
