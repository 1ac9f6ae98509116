"""The Snakefile's start and end of a run (gaitstats.workflow.hooks)."""

import gc
import os
import subprocess
import sys
import textwrap
import threading
from types import SimpleNamespace

import pytest

from gaitstats.workflow import hooks, worker


@pytest.fixture(autouse=True)
def _unfrozen():
    """start_run / end_run freeze the heap of the process they run in: here, pytest's."""
    yield
    gc.unfreeze()


def test_start_and_end_of_a_run_take_the_heap_out_of_the_garbage_collections(monkeypatch):
    """What Snakemake's process holds is frozen (gc.freeze) at the start of the run and at its end, so that
    neither the collections during the run nor the interpreter's last one at exit walk it."""
    monkeypatch.setenv(worker.SWITCH_ENV, "off")
    before = [[]]                                  # a container the collector tracks
    hooks.start_run(_main())
    assert gc.get_freeze_count() > 0 and not any(o is before for o in gc.get_objects())
    during = [[]]
    assert any(o is during for o in gc.get_objects())
    hooks.end_run([])
    assert not any(o is during for o in gc.get_objects())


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


def _main(local_exec=True):
    return SimpleNamespace(local_exec=local_exec, is_main_process=True)


def test_the_worker_started_ahead_is_the_one_a_local_run_takes(monkeypatch, tmp_path):
    monkeypatch.delenv(worker.SWITCH_ENV, raising=False)
    start = worker.start
    started = []
    monkeypatch.setattr(worker, "start", lambda: started.append(start(str(tmp_path))) or started[-1])
    hooks.start_ahead(_main())
    hooks.start_ahead(_main())          # the Snakefile read twice in one process: still one worker
    try:
        assert len(started) == 1 and started[0].poll() is None
        workers = hooks.start_run(_main())
        assert workers == started       # taken, not a second one started
    finally:
        hooks.end_run(started)
        monkeypatch.delenv(worker.SOCKET_ENV, raising=False)
    assert started[0].poll() is not None and not list(tmp_path.iterdir())


def test_a_cluster_run_stops_the_worker_started_ahead(monkeypatch, tmp_path):
    monkeypatch.delenv(worker.SWITCH_ENV, raising=False)
    start = worker.start
    monkeypatch.setattr(worker, "start", lambda: start(str(tmp_path)))
    hooks.start_ahead(_main(local_exec=False))   # at parse time a cluster run looks like any other
    assert hooks.start_run(_main(local_exec=False)) == []
    assert worker.SOCKET_ENV not in os.environ   # the cluster's jobs are not sent to it
    assert not list(tmp_path.iterdir())


def test_a_worker_started_ahead_that_died_is_replaced(monkeypatch, tmp_path):
    monkeypatch.delenv(worker.SWITCH_ENV, raising=False)
    start = worker.start
    monkeypatch.setattr(worker, "start", lambda: start(str(tmp_path)))
    hooks.start_ahead(_main())
    ahead = hooks._AHEAD[0]
    ahead.kill()
    ahead.wait()
    workers = hooks.start_run(_main())
    try:
        assert len(workers) == 1 and workers[0] is not ahead and workers[0].poll() is None
    finally:
        hooks.end_run(workers)
        monkeypatch.delenv(worker.SOCKET_ENV, raising=False)


def test_no_worker_ahead_in_a_job_process_or_when_switched_off(monkeypatch):
    monkeypatch.delenv(worker.SWITCH_ENV, raising=False)
    hooks.start_ahead(SimpleNamespace(local_exec=True, is_main_process=False))
    monkeypatch.setenv(worker.SWITCH_ENV, "off")
    hooks.start_ahead(_main())
    assert hooks._AHEAD == []


def test_a_run_that_never_starts_stops_the_worker_started_ahead_at_exit(tmp_path):
    """A dry run (or --lint, or nothing to be done) reads the Snakefile but has no onstart."""
    code = textwrap.dedent(f"""
        import types
        from gaitstats.workflow import hooks, worker
        start = worker.start
        worker.start = lambda: start({str(tmp_path)!r})
        hooks.start_ahead(types.SimpleNamespace(local_exec=True, is_main_process=True))
        print(hooks._AHEAD[0].pid, flush=True)
    """)
    env = {k: v for k, v in os.environ.items() if k not in (worker.SWITCH_ENV, worker.SOCKET_ENV)}
    out, err = (tmp_path.parent / f"{tmp_path.name}.{name}" for name in ("out", "err"))
    with open(out, "w") as stdout, open(err, "w") as stderr:   # files: a pipe would wait for the worker too
        done = subprocess.run([sys.executable, "-c", code], stdout=stdout, stderr=stderr, env=env, timeout=60)
    assert done.returncode == 0, err.read_text()
    pid = int(out.read_text().split()[0])
    # stopped before the process ended, not later by noticing its parent gone (after its imports)
    assert not _running(pid)
    assert not list(tmp_path.iterdir())    # its socket folder is gone


def _running(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().split(") ")[-1][0] != "Z"
    except FileNotFoundError:
        return False
