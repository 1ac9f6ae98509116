"""The pre-imported worker (gaitstats.workflow.worker): jobs forked from it behave as jobs in their own process.

Each test runs a job script the way Snakemake does, as a separate ``python`` process, and looks
at it from outside: exit status, streams, where the job's function ran, its resource record.
The job functions are in tests/worker_jobs.py.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gaitstats.workflow import worker

from conftest import copy_workflow, result_files, run_snakemake, worker_processes

TESTS = Path(__file__).resolve().parent

CLIENT = (
    "import json, sys\n"
    f"sys.path.insert(0, {str(TESTS)!r})\n"
    "from worker_jobs import Job\n"
    "from gaitstats.workflow.worker import run_job\n"
    "run_job(sys.argv[1], Job(sys.argv[2], sys.argv[3], **json.loads(sys.argv[4])), module='worker_jobs')\n"
)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """A worker started as the Snakefile starts one; yields (process, socket path)."""
    process = worker.start(str(tmp_path_factory.mktemp("sock")))
    assert process is not None, "the worker did not start"
    path = os.environ.pop(worker.SOCKET_ENV)
    yield process, path
    worker.stop(process)


def _env(socket_path=None, **extra):
    env = {k: v for k, v in os.environ.items() if k != worker.SOCKET_ENV}
    if socket_path:
        env[worker.SOCKET_ENV] = socket_path
    env.update(extra)
    return env


def _job(tmp_path, name, *, socket_path=None, wait=True, env=None, **params):
    out = tmp_path / f"{name}.json"
    resources = tmp_path / f"{name}.tsv"
    cmd = [sys.executable, "-c", CLIENT, name, str(out), str(resources), json.dumps(params)]
    kwargs = dict(cwd=tmp_path, env=env or _env(socket_path), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                  text=True)
    if not wait:
        return subprocess.Popen(cmd, **kwargs), out
    proc = subprocess.run(cmd, timeout=120, **kwargs)
    return proc, out, resources


def _record(path):
    header, values = Path(path).read_text().splitlines()
    return dict(zip(header.split("\t"), values.split("\t")))


def _gone(pid, within_s=10.0):
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        try:   # a zombie of ours counts as gone
            if Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z":
                return True
        except OSError:
            return True
        time.sleep(0.05)
    return False


def test_a_job_runs_in_a_fork_of_the_worker_with_its_streams_folder_and_environment(server, tmp_path):
    process, path = server
    proc, out, resources = _job(tmp_path, "report", socket_path=path,
                                env=_env(path, GAITSTATS_TEST_MARKER="seen"))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "to stdout\n" and proc.stderr == "to stderr\n"
    seen = json.loads(out.read_text())
    assert seen["ppid"] == process.pid                     # forked from the worker
    assert seen["cwd"] == str(tmp_path) and seen["marker"] == "seen"
    assert seen["modules"] == ["pandas", "scipy.signal"]   # imported once, by the worker
    assert _record(resources)["process"] == "worker"


def _children(pid):
    return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]


def _study_server(worker_pid, within_s=30.0):
    """The worker's study server: its one child once the job forks have ended (and been reaped)."""
    deadline = time.monotonic() + within_s
    while len(children := _children(worker_pid)) != 1 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert len(children) == 1, f"the worker's children: {children}"
    return children[0]


def _parent(pid):
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def _study_socket(path):
    return str(Path(path).parent / worker.STUDY_SERVER.socket)


def test_the_study_server_is_forked_from_the_worker_with_statistics_and_figures_imported(server, tmp_path):
    """The worker forks its study server once numpy, pandas and scipy.stats are imported; the server's forks
    have statsmodels and matplotlib, and not the subject jobs' scipy.signal."""
    process, path = server
    proc, out, resources = _job(tmp_path, "report", socket_path=_study_socket(path))
    assert proc.returncode == 0, proc.stderr
    seen = json.loads(out.read_text())
    assert seen["ppid"] != process.pid and _parent(seen["ppid"]) == process.pid   # a fork of the study server
    assert seen["modules"] == ["matplotlib.pyplot", "pandas"]
    assert _record(resources)["process"] == "worker"


def test_a_study_job_runs_in_a_fork_of_the_study_server_and_in_the_worker_once_the_server_is_gone(
        tmp_path, monkeypatch, capfd):
    """run_rule end to end: the job goes to the study server, once; with the server killed (its socket left
    behind, refusing connections) the same job goes to the worker."""
    monkeypatch.setattr(worker, "ENTRYPOINTS", "worker_jobs")
    monkeypatch.setattr(worker, "STUDY_JOBS", frozenset({"report"}))
    process = worker.start(str(tmp_path))
    try:
        monkeypatch.setenv(worker.SOCKET_ENV, os.environ.pop(worker.SOCKET_ENV))
        monkeypatch.chdir(tmp_path)
        study = _study_server(process.pid)
        for expected_parent in (study, "killed", process.pid):
            if expected_parent == "killed":
                os.kill(study, signal.SIGKILL)
                assert _gone(study)
                continue
            job = _rule_job(tmp_path, "report")
            outcome = _in_thread(worker.run_rule, "report", **job, threads=1, module="worker_jobs")
            assert outcome == {"value": None}
            seen = json.loads(Path(job["output"][0]).read_text())
            assert seen["ppid"] == expected_parent
            assert capfd.readouterr() == ("to stdout\n", "to stderr\n")   # run once
    finally:
        worker.stop(process)


def test_sigterm_as_the_study_server_is_forked_stops_it_and_leaves_nothing_behind(tmp_path):
    """A SIGTERM that arrives as the fork returns (before the worker knows the server's pid) waits for it."""
    folder = tmp_path / (worker._FOLDER_PREFIX + "fork")
    folder.mkdir()
    code = ("import os, signal, sys\nfrom gaitstats.workflow import worker\nreal = os.fork\n"
            "def fork():\n    pid = real()\n    if pid:\n        print(pid, flush=True)\n"
            "        os.kill(os.getpid(), signal.SIGTERM)\n    return pid\n"
            "os.fork = fork\n"
            f"worker.serve({str(folder / 'worker.sock')!r}, parent_pid=os.getppid(), preload=(), "
            "study=worker.Server('study.sock', (), ()))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    (study,) = map(int, proc.stdout.split())
    assert _gone(study, within_s=0.05)   # stopped and waited for by the worker, not left to notice it alone
    assert not folder.exists()           # both sockets and the folder removed


def test_run_rule_sends_the_study_jobs_to_the_study_server_and_the_others_to_the_worker(tmp_path):
    path = tmp_path / "worker.sock"
    study = tmp_path / worker.STUDY_SERVER.socket
    entry = worker.ENTRYPOINTS
    assert worker._servers(None, entry, "analyse_study") == []
    assert worker._servers(str(path), entry, "analyse_study") == [str(path)]   # no study server (yet): the worker
    study.touch()
    for name in ("analyse_study", "render_figures", "evaluate_findings", "write_provenance"):
        assert worker._servers(str(path), entry, name) == [str(study), str(path)]   # the worker if it is gone
    for name in ("process_subject", "derive_impedance"):
        assert worker._servers(str(path), entry, name) == [str(path)]
    assert worker._servers(str(path), "worker_jobs", "analyse_study") == [str(path)]   # only the workflow's jobs


def test_the_worker_computes_with_one_blas_thread_as_a_snakemake_job_does(server):
    process, _ = server
    environ = dict(item.split("=", 1) for item in
                   Path(f"/proc/{process.pid}/environ").read_text().split("\0") if "=" in item)
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        assert environ[name] == "1"


def test_the_worker_is_one_thread_when_it_forks(server, tmp_path):
    """fork() copies only the calling thread: a preloaded module that started a thread would leave its forks
    with locks held by a thread that does not exist in them."""
    process, path = server
    proc, _, _ = _job(tmp_path, "report", socket_path=path)     # the worker has preloaded when it answers
    assert proc.returncode == 0, proc.stderr
    for pid in (process.pid, _study_server(process.pid)):
        status = dict(line.split(":", 1) for line in Path(f"/proc/{pid}/status").read_text().splitlines())
        assert int(status["Threads"]) == 1


def test_a_worker_whose_preload_started_a_thread_does_not_fork_and_jobs_run_in_their_own_process(tmp_path):
    folder = tmp_path / (worker._FOLDER_PREFIX + "threads")
    folder.mkdir()
    path = folder / "worker.sock"
    serve = (f"import os, sys; sys.path.insert(0, {str(TESTS)!r}); from gaitstats.workflow import worker; "
             f"worker.serve({str(path)!r}, parent_pid=os.getppid(), preload=('worker_thread',))")
    proc = subprocess.run([sys.executable, "-c", serve], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "not forking jobs" in proc.stderr and "1 other thread" in proc.stderr
    assert not folder.exists()
    job, out, resources = _job(tmp_path, "report", socket_path=str(path))
    assert job.returncode == 0, job.stderr
    assert _record(resources)["process"] == "process"


def _warming_worker(tmp_path, warm_up, preload=(), **env):
    """A worker with the warm-up steps ``warm_up`` of tests/worker_jobs.py, preloading ``preload``
    (modules of tests/ or ``tmp_path``); returns once its socket is bound, before its imports."""
    path = tmp_path / "warm.sock"
    serve = (f"import os, sys; sys.path[:0] = [{str(tmp_path)!r}, {str(TESTS)!r}]; "
             "from gaitstats.workflow import worker; "
             f"worker.serve({str(path)!r}, parent_pid=os.getppid(), preload={preload!r}, warm_up={warm_up!r})")
    process = subprocess.Popen([sys.executable, "-c", serve], stderr=subprocess.PIPE, text=True,
                               env=dict(os.environ, **env))
    deadline = time.monotonic() + 30
    while not path.exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    return process, str(path)


def _stop(process):
    process.terminate()
    return process.communicate(timeout=30)[1]


def test_jobs_forked_after_the_warm_up_inherit_what_it_did(tmp_path):
    process, path = _warming_worker(tmp_path, ("worker_jobs:warm",))
    try:
        time.sleep(1.0)   # three steps of no time
        proc, out, _ = _job(tmp_path, "warmed", socket_path=path)
        assert proc.returncode == 0, proc.stderr
        assert json.loads(out.read_text()) == {"warmed": [0, 1, 2]}
    finally:
        assert _stop(process) == ""


def test_a_job_waiting_is_forked_between_two_warm_up_steps(tmp_path):
    process, path = _warming_worker(tmp_path, ("worker_jobs:warm",), GAITSTATS_TEST_WARM_STEPS="40",
                                    GAITSTATS_TEST_WARM_STEP_S="0.25")
    try:
        proc, out, _ = _job(tmp_path, "warmed", socket_path=path)   # 10 s of warm-up in all
        assert proc.returncode == 0, proc.stderr
        done = json.loads(out.read_text())["warmed"]
        assert 0 < len(done) < 20, done   # served after the step under way, not after all of them
    finally:
        _stop(process)


def test_a_failing_warm_up_is_reported_and_the_worker_goes_on(tmp_path):
    process, path = _warming_worker(tmp_path, ("worker_jobs:broken_warm", "worker_jobs:warm"))
    try:
        time.sleep(1.0)
        proc, out, resources = _job(tmp_path, "warmed", socket_path=path)
        assert proc.returncode == 0, proc.stderr
        assert json.loads(out.read_text()) == {"warmed": [0, 1, 2]}
        assert _record(resources)["process"] == "worker"
    finally:
        stderr = _stop(process)
    assert stderr == "gaitstats worker: could not warm up worker_jobs:broken_warm: no font file here\n"


def test_sigterm_in_the_middle_of_a_warm_up_step_stops_the_worker_at_once(tmp_path):
    process, path = _warming_worker(tmp_path, ("worker_jobs:warm",), GAITSTATS_TEST_WARM_STEPS="3",
                                    GAITSTATS_TEST_WARM_STEP_S="20")
    time.sleep(1.0)   # inside the first step's 20 s
    started = time.monotonic()
    stderr = _stop(process)
    assert time.monotonic() - started < 5 and process.returncode == 0 and stderr == ""
    assert not Path(path).exists()


def test_the_worker_warms_up_the_figures(server, tmp_path):
    """In its study server: the subject jobs draw no figure."""
    assert worker.WARM_UP == worker.STUDY_SERVER.warm_up == ("gaitstats.figures._style:warm_up",)
    process, path = server
    path = _study_socket(path)
    deadline, fonts = time.monotonic() + 60, []
    while len(fonts) < 3 and time.monotonic() < deadline:   # the worker warms up when no job is waiting
        time.sleep(0.2)
        proc, out, _ = _job(tmp_path, "reduced_fonts", socket_path=path)
        assert proc.returncode == 0, proc.stderr
        fonts = json.loads(out.read_text())["reduced_fonts"]
    assert [Path(font).name for font in fonts] == ["DejaVuSans-Bold.ttf", "DejaVuSans-Oblique.ttf", "DejaVuSans.ttf"]
    while "matplotlib.backends.backend_pdf" not in json.loads(out.read_text())["modules"]:   # the last steps
        assert time.monotonic() < deadline, "the worker did not draw its warm-up figure"
        time.sleep(0.2)
        proc, out, _ = _job(tmp_path, "reduced_fonts", socket_path=path)
    assert "gaitstats.figures.ankle_phase_portrait" in json.loads(out.read_text())["modules"]


@pytest.mark.parametrize("caught", ["pass", "raise RuntimeError('wrapped') from exc"], ids=["swallowed", "wrapped"])
def test_sigterm_stops_a_worker_at_once_and_silently_also_when_an_import_catches_it(tmp_path, caught):
    """At the end of a dry run the worker started ahead is stopped in the middle of its imports.

    Some imports catch what interrupts them (scipy's wraps it in a RuntimeError); the worker
    must still stop, without saying a module could not be preloaded, not serve on.
    """
    (tmp_path / "slow_import.py").write_text(
        "import time\ntry:\n    time.sleep(30)\nexcept BaseException as exc:\n    " + caught + "\n")
    folder = tmp_path / (worker._FOLDER_PREFIX + "stop")
    folder.mkdir()
    path = folder / "worker.sock"
    serve = (f"import os, sys; sys.path.insert(0, {str(tmp_path)!r}); from gaitstats.workflow import worker; "
             f"worker.serve({str(path)!r}, parent_pid=os.getppid(), preload=('slow_import', 'json'))")
    proc = subprocess.Popen([sys.executable, "-c", serve], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not path.exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.3)                 # in the middle of importing slow_import
    proc.terminate()
    try:
        _, stderr = proc.communicate(timeout=5)
    finally:
        proc.kill()
    assert proc.returncode == 0 and "could not preload" not in stderr, stderr
    assert not folder.exists()


@pytest.mark.parametrize("socket_path", [None, "/nonexistent/worker.sock"], ids=["no worker", "unreachable"])
def test_without_a_reachable_worker_the_job_runs_in_its_own_process(tmp_path, socket_path):
    proc, out = _job(tmp_path, "report", socket_path=socket_path, wait=False)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr
    assert json.loads(out.read_text())["pid"] == proc.pid
    assert stdout == "to stdout\n" and stderr == "to stderr\n"
    assert _record(tmp_path / "report.tsv")["process"] == "process"


@pytest.mark.parametrize("name, params, status, in_stderr, traceback", [
    ("fail_cleanly", {}, 1, "raw/X/subject.yaml, field 'mass_kg': expected a number, found 'heavy'", False),
    ("crash", {}, 1, "ValueError: a bug in a job", True),
    ("exit_status", {"status": 3}, 3, "", False),
    ("exit_status", {"status": 0}, 0, "", False),
])
def test_a_job_ends_with_the_same_status_and_message_in_the_worker_as_alone(server, tmp_path, name, params,
                                                                            status, in_stderr, traceback):
    _, path = server
    ends = {}
    for mode, socket_path in (("worker", path), ("process", None)):
        folder = tmp_path / mode
        folder.mkdir()
        proc, _, resources = _job(folder, name, socket_path=socket_path, **params)
        assert _record(resources)["process"] == mode
        ends[mode] = (proc.returncode, proc.stdout, "Traceback" in proc.stderr, in_stderr in proc.stderr)
    assert ends["worker"] == ends["process"] == (status, "", traceback, True)


def test_a_fork_leaves_the_heap_it_inherits_out_of_its_garbage_collections(server, tmp_path):
    """The worker's imports are frozen before each fork (gc.freeze): the fork's full collections do not walk,
    and so copy, them; what the job itself creates is collected as in any process."""
    _, path = server
    proc, out, _ = _job(tmp_path, "heap", socket_path=path)
    assert proc.returncode == 0, proc.stderr
    seen = json.loads(out.read_text())
    assert seen["frozen"] > 50_000 and seen["enabled"]     # numpy, pandas, scipy, matplotlib: ~10^5 objects


def test_jobs_forked_from_one_worker_do_not_share_state(server, tmp_path):
    _, path = server
    for value in (1, 2):
        folder = tmp_path / str(value)
        folder.mkdir()
        proc, out, _ = _job(folder, "leak", socket_path=path, value=value)
        assert proc.returncode == 0, proc.stderr
        assert json.loads(out.read_text()) == {"found": None}


def test_the_resource_record_counts_the_work_done_in_the_fork(server, tmp_path):
    _, path = server
    proc, _, resources = _job(tmp_path, "burn", socket_path=path, seconds=0.6)
    assert proc.returncode == 0, proc.stderr
    record = _record(resources)
    assert record["process"] == "worker"
    assert 0.6 <= float(record["cpu_time"]) < 5 and 0.6 <= float(record["s"]) < 30
    assert float(record["max_rss"]) > 50        # the fork holds the worker's imports, as a job's own process would
    assert 0 <= float(record["wait_s"]) <= float(record["s"]) - 0.6   # the work is not in the wait


def test_the_resource_record_says_how_long_a_job_waited_for_the_worker_to_import(tmp_path):
    """A job that comes while the worker is still importing waits for its fork; its record says how long."""
    (tmp_path / "slow_import.py").write_text("import time\ntime.sleep(2.0)\n")
    process, path = _warming_worker(tmp_path, (), preload=("slow_import",))
    try:
        bound = time.monotonic()
        proc, _, resources = _job(tmp_path, "burn", socket_path=path, seconds=0.3)
        assert proc.returncode == 0, proc.stderr
        record = _record(resources)
        assert record["process"] == "worker"
        assert time.monotonic() - bound >= 2.0   # the fork came after the imports
        # its process's start-up and what was left of the 2-s import when the job connected
        assert 1.0 <= float(record["wait_s"]) <= float(record["s"]) - 0.3, record
        # a second job finds the worker ready: its wait is its start-up only
        proc, _, resources = _job(tmp_path, "burn", socket_path=path, seconds=0.3)
        assert proc.returncode == 0, proc.stderr
        assert float(_record(resources)["wait_s"]) < float(record["wait_s"]) - 0.5
    finally:
        _stop(process)


@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL], ids=["SIGTERM", "SIGINT", "SIGKILL"])
def test_stopping_a_job_script_stops_its_fork(server, tmp_path, how):
    _, path = server
    proc, out = _job(tmp_path, "wait", socket_path=path, wait=False, seconds=120)
    deadline = time.monotonic() + 60
    while not out.exists() or not out.read_text():
        assert time.monotonic() < deadline and proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    fork = int(out.read_text())
    assert fork != proc.pid
    proc.send_signal(how)
    proc.communicate(timeout=30)
    assert proc.returncode != 0
    assert _gone(fork), f"the fork {fork} still runs after its job script got {how.name}"


# --- run: blocks (worker.run_rule): what the workflow's rules call, from a thread of Snakemake's process


def _rule_job(tmp_path, name, **params):
    """run_rule's arguments for test job ``name``, as a rule's run: block passes them."""
    from worker_jobs import Log

    out = str(tmp_path / f"{name}.json")
    return dict(input=[], output=[out], params=params, log=Log(out + ".log", str(tmp_path / f"{name}.tsv")),
                config={}, rule=f"test_{name}")


def _in_thread(function, *args, **kwargs):
    """Call ``function`` in another thread, as Snakemake calls a run: block; its result or exception."""
    import threading

    outcome = {}

    def call():
        try:
            outcome["value"] = function(*args, **kwargs)
        except BaseException as exc:   # noqa: BLE001 - handed back to the test
            outcome["error"] = exc

    thread = threading.Thread(target=call)
    thread.start()
    thread.join(timeout=120)
    assert not thread.is_alive()
    return outcome


def test_a_run_block_hands_its_job_to_a_fork_of_the_worker_from_a_thread(server, tmp_path, monkeypatch, capfd):
    _, path = server
    monkeypatch.setenv(worker.SOCKET_ENV, path)
    monkeypatch.chdir(tmp_path)
    job = _rule_job(tmp_path, "report")
    outcome = _in_thread(worker.run_rule, "report", **job, threads=1, module="worker_jobs")
    assert outcome == {"value": None}
    seen = json.loads(Path(job["output"][0]).read_text())
    assert seen["pid"] != os.getpid() and seen["ppid"] == server[0].pid   # forked from the worker
    assert seen["cwd"] == str(tmp_path) and seen["threads"] == "1"
    assert capfd.readouterr() == ("to stdout\n", "to stderr\n")   # Snakemake's own streams
    record = _record(tmp_path / "report.tsv")
    assert record["process"] == "worker" and 0 < float(record["s"]) < 60
    assert 0 <= float(record["wait_s"]) <= float(record["s"])


def test_a_run_block_without_a_worker_runs_its_job_in_a_process_of_its_own(tmp_path, monkeypatch, capfd):
    monkeypatch.delenv(worker.SOCKET_ENV, raising=False)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(TESTS), os.environ.get("PYTHONPATH")])))
    monkeypatch.chdir(tmp_path)
    job = _rule_job(tmp_path, "report")
    outcome = _in_thread(worker.run_rule, "report", **job, threads=1, module="worker_jobs")
    assert outcome == {"value": None}
    seen = json.loads(Path(job["output"][0]).read_text())
    assert seen["pid"] != os.getpid() and seen["ppid"] == os.getpid()   # a python process, not this thread
    assert "pandas" not in seen["modules"]                               # nothing pre-imported there
    assert capfd.readouterr() == ("to stdout\n", "to stderr\n")
    record = _record(tmp_path / "report.tsv")
    assert record["process"] == "process" and 0 < float(record["wait_s"]) <= float(record["s"])   # its start-up


@pytest.mark.parametrize("mode", ["worker", "process"])
@pytest.mark.parametrize("name, params, status, in_stderr", [
    ("fail_cleanly", {}, 1, "raw/X/subject.yaml, field 'mass_kg': expected a number, found 'heavy'"),
    ("exit_status", {"status": 3}, 3, ""),
])
def test_a_failing_run_block_job_raises_job_failed_after_its_own_message(server, tmp_path, monkeypatch, capfd, mode,
                                                                          name, params, status, in_stderr):
    if mode == "worker":
        monkeypatch.setenv(worker.SOCKET_ENV, server[1])
    else:
        monkeypatch.delenv(worker.SOCKET_ENV, raising=False)
        monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(TESTS), os.environ.get("PYTHONPATH")])))
    monkeypatch.chdir(tmp_path)
    job = _rule_job(tmp_path, name, **params)
    outcome = _in_thread(worker.run_rule, name, **job, threads=1, module="worker_jobs")
    error = outcome["error"]
    assert isinstance(error, worker.JobFailed)
    assert str(error) == (f"job test_{name} ended with exit status {status}; its message is above and in "
                          f"{job['log'][0]}.")
    assert in_stderr in capfd.readouterr().err
    assert _record(tmp_path / f"{name}.tsv")["process"] == mode


def _interrupted_client(setup: str, job: str, params: dict, *, before: str = "", after: str = "") -> str:
    """A process that runs ``run_rule(job)`` in a thread, as Snakemake does, after ``setup``, with
    :func:`worker.forward_interrupts` installed; on Ctrl-C it prints what the thread raised."""
    return (
        "import os, signal, socket, sys, threading\n"
        # Python's own Ctrl-C handler, as in a terminal: a test run started in the background (`cmd &`
        # without job control) passes SIGINT on ignored, and forward_interrupts leaves an ignored SIGINT alone
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"sys.path.insert(0, {str(TESTS)!r})\n"
        "from gaitstats.workflow import worker\n"
        "from worker_jobs import Log\n"
        + setup
        + "worker.forward_interrupts()\n"
        "out = sys.argv[1]\n"
        "result, done = [], threading.Event()\n"
        "def run():\n"
        "    try:\n"
        f"        worker.run_rule({job!r}, [], [out], {params!r}, Log(out + '.log', out + '.tsv'), {{}}, 'test_{job}',\n"
        "                        module='worker_jobs')\n"
        "    except worker.JobFailed as exc:\n"
        "        result.append(str(exc))\n"
        "    finally:\n"
        "        done.set()\n"
        "threading.Thread(target=run).start()\n"
        + before
        + "try:\n"   # (an Event: a join interrupted by KeyboardInterrupt can leave the thread looking ended)
        "    while not done.wait(0.05):\n"
        "        pass\n"
        "except KeyboardInterrupt:\n"
        "    done.wait(60)\n"
        "    print('interrupted;', *result, flush=True)\n"
        + after
    )


RUN_BLOCK_CLIENT = _interrupted_client("process = worker.start(sys.argv[2])\n", "wait", {"seconds": 120},
                                       after="worker.stop(process)\n")


def test_ctrl_c_reaches_the_fork_of_a_run_block_job(tmp_path):
    """The fork is in the worker's session (no terminal Ctrl-C); the process's SIGINT is passed on."""
    out = tmp_path / "wait.json"
    proc = subprocess.Popen([sys.executable, "-c", RUN_BLOCK_CLIENT, str(out), str(tmp_path)], cwd=tmp_path,
                            env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not out.exists() or not out.read_text():
        assert time.monotonic() < deadline and proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    fork = int(out.read_text())
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert _gone(fork), "the fork still runs after Ctrl-C"
    assert stdout.startswith("interrupted; job test_wait ended with exit status"), (stdout, stderr)


WAITING_CLIENT = _interrupted_client(
    "busy = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)\n"   # a worker still importing: never forks
    "busy.bind(sys.argv[2])\n"
    "busy.listen(8)\n"
    "os.environ[worker.SOCKET_ENV] = sys.argv[2]\n",
    "report", {}, before="print('waiting', flush=True)\n")


def test_ctrl_c_while_a_job_waits_for_the_worker_to_fork_it_stops_it_there(tmp_path):
    """The worker may still be importing: the job is neither forked later nor run in a process of its own."""
    out = tmp_path / "report.json"
    proc = subprocess.Popen([sys.executable, "-c", WAITING_CLIENT, str(out), str(tmp_path / "busy.sock")],
                            cwd=tmp_path, env=_env(PYTHONPATH=str(TESTS)), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline() == "waiting\n"
    time.sleep(0.5)   # the job's thread has connected and waits for a fork
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert stdout == "interrupted; job test_report was stopped by Ctrl-C.\n", (stdout, stderr)
    assert not out.exists() and not (tmp_path / "report.json.tsv").exists()   # the job never ran


@pytest.mark.parametrize("setting", ["ignored", "thread"])
def test_forward_interrupts_leaves_an_ignored_sigint_and_other_threads_alone(setting):
    code = ("import signal, threading\n"
            "from gaitstats.workflow import worker\n"
            + ("signal.signal(signal.SIGINT, signal.SIG_IGN)\nworker.forward_interrupts()\n"
               "assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN\n" if setting == "ignored" else
               "before = signal.getsignal(signal.SIGINT)\n"
               "t = threading.Thread(target=worker.forward_interrupts)\nt.start()\nt.join()\n"
               "assert signal.getsignal(signal.SIGINT) is before\n")
            + "print('ok')\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout == "ok\n", proc.stderr


def test_the_worker_stops_when_the_process_that_started_it_is_gone(tmp_path):
    code = ("import os\nfrom gaitstats.workflow import worker\n"
            f"p = worker.start({str(tmp_path)!r})\nprint(p.pid, os.environ[worker.SOCKET_ENV])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    pid, path = out.stdout.split()
    assert _gone(int(pid), within_s=20), "the worker outlived the process that started it"
    assert not Path(path).parent.exists()   # both sockets and the folder removed


def test_the_study_server_stops_when_the_worker_is_gone(tmp_path):
    process = worker.start(str(tmp_path))
    try:
        path = os.environ.pop(worker.SOCKET_ENV)
        study = _study_server(process.pid)
        process.kill()          # no clean-up of its own
        process.wait()
        assert _gone(study, within_s=20), "the study server outlived the worker"
        assert not Path(_study_socket(path)).exists()
    finally:
        worker.stop(process)


def test_stop_ends_the_worker_and_removes_its_folder(tmp_path):
    process = worker.start(str(tmp_path))
    path = os.environ[worker.SOCKET_ENV]
    study = _study_server(process.pid)   # forked after the shared imports
    worker.stop(process)
    assert process.poll() is not None
    assert _gone(study, within_s=1)      # stopped, and waited for, by the worker itself
    assert worker.SOCKET_ENV not in os.environ
    assert not Path(path).parent.exists()


def test_the_switch_turns_the_worker_off():
    assert worker.enabled({}) and worker.enabled({"GAITSTATS_WORKER": "on"})
    for off in ("off", "0", "no", "false", "OFF"):
        assert not worker.enabled({"GAITSTATS_WORKER": off})


def _workers():
    """Worker processes on this machine but the one this test process started (the fixture's) and its forks."""
    found = worker_processes()
    ours = {p["pid"] for p in found if p["ppid"] == os.getpid()}
    return [p["pid"] for p in found if p["pid"] not in ours and p["ppid"] not in ours]


def test_the_workflow_gives_the_same_products_with_and_without_the_worker(tiny_run, tmp_path):
    """The session's run used the worker (the default); the same run with GAITSTATS_WORKER=off."""
    with_worker, _ = tiny_run
    records = sorted((with_worker / "results" / "benchmarks").rglob("*.tsv"))
    assert records and {_record(r)["process"] for r in records} == {"worker"}
    alone = copy_workflow(tmp_path / "alone")
    run_snakemake(alone, "--cores", "2", env=dict(os.environ, GAITSTATS_WORKER="off"))
    assert {_record(r)["process"] for r in (alone / "results" / "benchmarks").rglob("*.tsv")} == {"process"}
    produced, reference = result_files(alone / "results"), result_files(with_worker / "results")
    assert sorted(produced) == sorted(reference)
    assert [name for name in produced if produced[name] != reference[name]] == []
    assert _workers() == []


def test_a_failing_run_stops_its_worker(tmp_path):
    from conftest import damage_brace_logs

    work = copy_workflow(tmp_path / "wf")
    damage_brace_logs(work / "raw" / "BR01")
    proc = run_snakemake(work, "--cores", "2", "results/validated/BR01.txt", check=False)
    assert proc.returncode != 0
    assert "raw/BR01/brace/brace_sa.csv.gz" in proc.stderr and "Traceback" not in proc.stderr
    assert _record(work / "results" / "benchmarks" / "process_subject" / "BR01.tsv")["process"] == "worker"
    assert _workers() == []
    assert not list(Path(os.environ.get("TMPDIR", "/tmp")).glob("gaitstats-worker-*"))


def test_a_worker_that_cannot_start_leaves_no_folder_behind(monkeypatch, tmp_path):
    monkeypatch.setattr(worker.sys, "executable", "/bin/false")   # exits at once, never binds its socket
    assert worker.start(str(tmp_path)) is None
    assert not list(tmp_path.iterdir())


def test_every_job_function_is_sent_to_one_server_on_purpose():
    """A new entry point must be placed: STUDY_JOBS (statsmodels, matplotlib preloaded) or the worker's own
    (the subject steps, scipy.signal); and every job a rule hands off is an entry point."""
    import re

    from gaitstats.workflow import entrypoints

    worker_side = {"process_subject", "derive_impedance"}   # what PRELOAD prepares for
    assert worker.STUDY_JOBS <= set(entrypoints.__all__)
    assert set(entrypoints.__all__) - worker.STUDY_JOBS == worker_side
    rules = "\n".join(p.read_text() for p in (Path(__file__).resolve().parents[1] / "workflow" / "rules").glob("*.smk"))
    handed = set(re.findall(r'hand_off\("(\w+)"', rules))
    assert handed and handed <= set(entrypoints.__all__)
