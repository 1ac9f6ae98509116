"""A pre-imported worker process that the workflow's jobs hand their work to (a fork server).

Why
---
Every job of a local run is a new Python process, and before it does any work it imports
numpy, pandas, ``scipy.signal`` or ``scipy.stats``, statsmodels and matplotlib: 0.8-1.6 CPU-s
per job, paid 20 times on the demo, where one process running the whole analysis pays it once
(``benchmarks/README.md``, issue #19).  Merging jobs would pay the imports once too, but then
adding a subject would re-run other subjects' work.  So the jobs stay as they are, one per
subject and one per study, and only *where* their Python runs changes:

* at the start of a local run, the Snakefile's ``onstart`` starts one worker
  (:func:`start`), which listens on a UNIX socket, imports :data:`SHARED` (numpy, pandas,
  ``scipy.stats``), forks its *study server* beside it (:data:`STUDY_SERVER`: statsmodels,
  matplotlib, the figure warm-up, on a second socket), and imports :data:`PRELOAD`
  (``scipy.signal``, the subject steps): the two prepare at once, on both cores;
* each job's ``run:`` block, which Snakemake runs in a thread of its own process (the
  profile's ``force-use-threads``), calls :func:`run_rule`, which connects, sends the job
  (its files and settings, working folder and environment) and the three standard streams
  (a study, figure, findings or provenance job, :data:`STUDY_JOBS`, to the study server);
  the server forks, and the fork, a copy of the server with everything imported, runs the
  job's function (:mod:`gaitstats.workflow.entrypoints`) with the job's streams, folder and
  environment, and sends back its exit status and resource use;
* :func:`run_rule` raises :class:`JobFailed` for a non-zero status, so Snakemake sees the job
  succeed or fail.  No Python process is started per job: a ``script:`` job's process and
  Snakemake's script preamble cost ~0.2 CPU-s a job (``benchmarks/README.md``).
  :func:`run_job` does the same from a job script's own process (forwarding its signals).

Each job still runs in a process of its own, forked from a worker that has only imported
modules, so no job sees another job's state.  Without a worker (``GAITSTATS_WORKER=off``,
a cluster run, a job function run by hand, or a worker that cannot be reached) the job
runs in its own process exactly as before.  The products are the same either way
(``tests/test_worker.py`` compares them byte for byte).

While the fork works, the ``run:`` block's thread waits; Ctrl-C, which does not reach the
forks (they are in the worker's session), is passed on to them by the SIGINT handler of
:func:`forward_interrupts` (a job script's process forwards SIGINT / SIGTERM / SIGHUP itself).
If the process waiting for a fork dies, the fork notices its socket closing and stops.  If
Snakemake dies, the worker notices its parent is gone and stops.

Each job writes its resource record (wall time from the start of its ``run:`` block, CPU
time of the fork, peak memory, how long it waited for its fork) to its ``resources`` log, a TSV with the columns of
Snakemake's ``benchmark:`` files that it can measure (:func:`write_resources`): Snakemake's
own ``benchmark:`` directive would measure only the block's thread, which holds none of the
work.
"""

from __future__ import annotations

import gc
import importlib
import os
import pickle
import resource
import signal
import socket
import struct
import sys
import threading
import time
from typing import NamedTuple

__all__ = ["ENTRYPOINTS", "PRELOAD", "SHARED", "SOCKET_ENV", "STUDY_JOBS", "STUDY_SERVER", "SWITCH_ENV", "WARM_UP", "JobFailed", "RuleJob", "Server", "enabled",
           "forward_interrupts", "run_job", "run_rule", "serve", "start",
           "stop", "write_resources"]

#: The environment variable that tells a job where the worker listens (set by the Snakefile
#: for the jobs of one run; without it a job runs in a process of its own).
SOCKET_ENV = "GAITSTATS_WORKER_SOCKET"

#: ``GAITSTATS_WORKER=off`` (or ``0``, ``no``, ``false``) runs every job in its own process.
SWITCH_ENV = "GAITSTATS_WORKER"

#: What the worker imports first, before it forks its study server (:data:`STUDY_SERVER`):
#: what the jobs of both servers import.
SHARED = ("numpy", "pandas", "pyarrow.parquet", "scipy.stats")

#: What the worker imports then, before its first fork: what the subject and impedance jobs
#: import (each job imports the rest itself, as it would in its own process).
PRELOAD = (
    "scipy.signal",
    "snakemake.iocontainers",
    "gaitstats.workflow.entrypoints",
    "gaitstats.workflow.jobs",
    "gaitstats.workflow.steps",
    "gaitstats.workflow.impedance",
)

#: The jobs (functions of :data:`ENTRYPOINTS`) that :func:`run_rule` hands to the study server.
STUDY_JOBS = frozenset({"analyse_study", "render_figures", "evaluate_findings", "write_provenance"})

class Server(NamedTuple):
    """A server the worker forks beside itself (:func:`serve`'s ``study``)."""

    #: The name of its socket, in the worker's folder.
    socket: str
    #: What it imports before it serves (as :data:`PRELOAD`).
    preload: tuple[str, ...]
    #: What it prepares while no job is waiting (as :data:`WARM_UP`).
    warm_up: tuple[str, ...]


#: The worker's second server, forked from it once :data:`SHARED` is imported, beside it in
#: the same folder: the socket's name, what it imports (statistics, figures, findings) and
#: the warm-up it runs while no job is waiting.  Both prepare at once, on both cores: the
#: first subject jobs do not wait for matplotlib, and the study jobs that follow them find
#: the figure warm-up done (benchmarks/README.md).
STUDY_SERVER = Server(
    socket="study.sock",
    preload=(
        "statsmodels.stats.anova",
        "matplotlib.pyplot",
        "snakemake.iocontainers",
        "gaitstats.workflow.entrypoints",
        "gaitstats.workflow.jobs",
        "gaitstats.workflow.figures",
        "gaitstats.workflow.provenance",
        "gaitstats.findings",
    ),
    warm_up=("gaitstats.figures._style:warm_up",),
)

#: What a server prepares after its imports, one step at a time and only while no job is
#: waiting (``"module:function"``, a generator function: each ``next`` is one step).  Its
#: forks inherit what is done; a job forked before the end does the rest itself if it needs it.
#: The study server's (:data:`STUDY_SERVER`): reduced fonts, figure modules, a first figure,
#: ~0.5 s in 6 steps.
WARM_UP = STUDY_SERVER.warm_up

#: Thread counts of the numerical libraries, as Snakemake sets them for a 1-thread job
#: (``snakemake.shell``): the worker is started with them, so a job forked from it computes
#: with the same number of BLAS threads as a job in its own process.
_THREAD_VARIABLES = ("OMP_NUM_THREADS", "GOTO_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                     "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")

#: Configuration of the jemalloc that pyarrow brings (read when pyarrow is loaded).
_ARROW_JEMALLOC = "JE_ARROW_MALLOC_CONF"

_FOLDER_PREFIX = "gaitstats-worker-"
_HEADER = struct.Struct("!Q")      # length of the pickled request
_STATUS = struct.Struct("!iddq")   # exit status, user CPU s, system CPU s, peak RSS kB
_PID = struct.Struct("!q")


def enabled(environ=os.environ) -> bool:
    """Whether a run should start a worker: yes unless ``GAITSTATS_WORKER`` says off."""
    return environ.get(SWITCH_ENV, "on").strip().lower() not in {"off", "0", "no", "false"}


# ---------------------------------------------------------------------------------------
# The job's side


#: Where the job functions are (one per kind of job).
ENTRYPOINTS = "gaitstats.workflow.entrypoints"


def run_job(name: str, smk, *, module: str = ENTRYPOINTS) -> None:
    """Run job function ``<module>.<name>(smk)``, in the worker if there is one, else here.

    Parameters
    ----------
    name : str
        Function of ``module``.
    smk : snakemake.script.Snakemake or RuleJob
        The ``snakemake`` object of a job script, or :func:`run_rule`'s job (anything
        picklable with a ``log``).
    module : str
        Module of the job functions (:mod:`gaitstats.workflow.entrypoints`).

    Exits the process with the job's status (0 on success), after writing the job's resource
    record to ``smk.log.resources`` when the rule declares that log.
    """
    start_wall = time.time()
    started = _process_start_time() or start_wall
    path = os.environ.get(SOCKET_ENV)
    outcome = _run_in_worker(path, module, name, smk) if path else None
    where = "worker"
    if outcome is None:        # no worker, or none reachable: this process runs the job
        where = "process"
        outcome = _run_here(module, name, smk)
    status, child_cpu_s, child_rss_kb, called = outcome
    own = resource.getrusage(resource.RUSAGE_SELF)
    rss_kb = max(own.ru_maxrss, child_rss_kb)
    resources_log = getattr(smk.log, "resources", None)
    if resources_log:
        write_resources(resources_log, wall_s=time.time() - started,
                        cpu_s=own.ru_utime + own.ru_stime + child_cpu_s, max_rss_mb=rss_kb / 1024, where=where,
                        wait_s=called - started)
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(status)


def write_resources(path, *, wall_s: float, cpu_s: float, max_rss_mb: float, where: str, wait_s: float) -> None:
    """Write one job's resource record: a TSV with Snakemake's benchmark columns it can measure.

    Columns: ``s`` (wall time from the start of the job: its ``run:`` block, or its own
    process), ``h:m:s``, ``max_rss`` (MB, the peak resident memory of the fork or process that
    ran it, and of a job script's process if there is one; a fork's
    includes the worker's imported modules, as a job's own process would), ``cpu_time``
    (CPU-s of the fork or process, and of a job script's process), ``process`` (``worker`` or ``process``:
    where the job's function ran) and ``wait_s`` (of ``s``, the seconds before the job's work
    could start: in the worker, until it forked the job, which waits while the worker is still
    importing or finishing a warm-up step; in a process of its own, the process's start-up
    until the job's function is called, without the imports that function makes).
    """
    hours, rest = divmod(int(wall_s), 3600)
    minutes, seconds = divmod(rest, 60)
    with open(path, "w", encoding="utf-8") as out:
        out.write("s\th:m:s\tmax_rss\tcpu_time\tprocess\twait_s\n")
        out.write(f"{wall_s:.4f}\t{hours}:{minutes:02d}:{seconds:02d}\t{max_rss_mb:.2f}\t{cpu_s:.2f}\t{where}"
                  f"\t{max(wait_s, 0.0):.4f}\n")


def _process_start_time() -> float | None:
    """When this process started (epoch s), from /proc (Linux); None elsewhere."""
    try:
        with open("/proc/self/stat", "rb") as stat:
            fields = stat.read().rsplit(b")", 1)[1].split()
        with open("/proc/uptime", "rb") as uptime:
            up_s = float(uptime.read().split()[0])
        return time.time() - up_s + int(fields[19]) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def _run_here(module: str, name: str, smk) -> tuple[int, float, int, float]:
    """Run the job function in this process; (exit status, 0, 0, when it was called)."""
    called = time.time()
    return _call(module, name, smk), 0.0, 0, called


def _call(module: str, name: str, smk) -> int:
    """Call ``<module>.<name>(smk)`` and turn its end into an exit status, as Python's own exit would."""
    try:
        function = getattr(importlib.import_module(module), name)
        function(smk)
        return 0
    except SystemExit as exc:
        return _exit_status(exc)
    except BaseException:       # noqa: BLE001 - the job's failure, reported as Python would
        import traceback

        traceback.print_exc()
        return 1


def _exit_status(exc: SystemExit) -> int:
    if exc.code is None:
        return 0
    if isinstance(exc.code, int):
        return exc.code
    print(exc.code, file=sys.stderr)
    return 1


def _run_in_worker(path: str, module: str, name: str, smk, *, env: dict | None = None,
                   interrupts: _Interrupts | None = None) -> tuple[int, float, int, float] | None:
    """Hand the job to the worker at ``path``; None if there is no worker to take it.

    Returns (exit status, CPU-s of the fork, its peak memory in kB, when the fork was made).

    ``env`` is the job's environment (default: this process's).  With ``interrupts``
    (:func:`run_rule`, whose thread cannot take signals), the connection and then the
    fork's pid are registered there for Ctrl-C to reach, and :class:`_NotStarted` is raised
    when Ctrl-C came before the fork; without, this process forwards SIGINT, SIGTERM and
    SIGHUP to the fork itself.
    """
    try:
        request = _pickled_job(module, name, smk, cwd=os.getcwd(), env=dict(os.environ) if env is None else env)
    except Exception:            # noqa: BLE001 - an object the worker cannot take: run here
        return None
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        if interrupts is not None and not interrupts.waiting(conn):   # Ctrl-C came first
            conn.close()
            raise _NotStarted
        conn.connect(path)
        socket.send_fds(conn, [_HEADER.pack(len(request))], [0, 1, 2])
        conn.sendall(request)
        pid_bytes = _receive(conn, _PID.size)
    except OSError:
        pid_bytes = None
    if pid_bytes is None:        # the worker closed the connection before forking: run here
        conn.close()
        if interrupts is not None and interrupts.forget(conn):   # ... unless Ctrl-C closed it
            raise _NotStarted
        return None
    (pid,) = _PID.unpack(pid_bytes)
    forked = time.time()

    def forward(signum, _frame):
        _signal(pid, signum)

    if interrupts is None:
        for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(signum, forward)
    else:
        interrupts.forked(conn, pid)
    try:
        status = _receive(conn, _STATUS.size)
    finally:
        conn.close()
        if interrupts is not None:
            interrupts.ended(pid)
    if status is None:
        print(f"gaitstats: the worker's process {pid} running this job ended without reporting a status "
              "(killed, or crashed in compiled code); run again with GAITSTATS_WORKER=off to see the "
              "job fail in a process of its own.", file=sys.stderr)
        return 1, 0.0, 0, forked
    code, user_s, system_s, rss_kb = _STATUS.unpack(status)
    return code, user_s + system_s, rss_kb, forked


# ---------------------------------------------------------------------------------------
# The job's side, from a rule's ``run:`` block (the workflow's rules)


#: The exit status of a fork stopped by Ctrl-C outside its job's function (as a shell reports SIGINT).
_INTERRUPTED_STATUS = 128 + signal.SIGINT


class _NotStarted(Exception):
    """Ctrl-C came before the worker forked the job: it was not run (:class:`_Interrupts`)."""


class _Interrupts:
    """The hand-offs :func:`run_rule` is waiting on, for Ctrl-C to reach (:func:`forward_interrupts`).

    A job is first a connection waiting for the worker to fork it (the worker may still be
    importing, or busy with a warm-up step), then a fork.  Ctrl-C shuts the waiting
    connections down (the worker then forks nothing for them, or the fork finds its job's
    side gone and stops) and passes SIGINT to the forks; a hand-off that starts after it is
    not made.  Thread-safe: the job threads register, the main thread's handler interrupts.
    """

    def __init__(self):
        self._lock = threading.Lock()
        self._waiting: set = set()
        self._forks: set[int] = set()
        self.interrupted = False

    def waiting(self, conn) -> bool:
        """Register ``conn`` before it connects; False if Ctrl-C came already (do not hand off)."""
        with self._lock:
            if not self.interrupted:
                self._waiting.add(conn)
            return not self.interrupted

    def forget(self, conn) -> bool:
        """``conn`` got no fork; whether that was Ctrl-C's doing."""
        with self._lock:
            self._waiting.discard(conn)
            return self.interrupted

    def forked(self, conn, pid: int) -> None:
        """``conn``'s job runs in fork ``pid`` (which gets SIGINT at once if Ctrl-C came meanwhile)."""
        with self._lock:
            self._waiting.discard(conn)
            self._forks.add(pid)
            if self.interrupted:
                _signal(pid, signal.SIGINT)

    def ended(self, pid: int) -> None:
        with self._lock:
            self._forks.discard(pid)

    def interrupt(self) -> None:
        """Ctrl-C: no more hand-offs, the waiting connections shut, SIGINT to every fork."""
        with self._lock:
            self.interrupted = True
            for conn in self._waiting:
                try:
                    conn.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
            for pid in self._forks:
                _signal(pid, signal.SIGINT)


def _signal(pid: int, signum: int) -> None:
    try:
        os.kill(pid, signum)
    except ProcessLookupError:
        pass


_INTERRUPTS = _Interrupts()


class RuleJob:
    """What a job function gets from a ``run:`` block: the job's files, params, log and config.

    The attributes a job's ``snakemake`` object has that :mod:`gaitstats.workflow.entrypoints`
    uses (``input``, ``output``, ``params``, ``log``, ``config``, ``rule``); picklable.
    """

    def __init__(self, *, input, output, params, log, config, rule: str):   # noqa: A002 - Snakemake's names
        self.input, self.output, self.params, self.log = input, output, params, log
        self.config, self.rule = config, rule


class JobFailed(Exception):
    """A job that :func:`run_rule` handed off ended with a non-zero status (its message is above it)."""


def run_rule(name: str, input, output, params, log, config, rule: str, threads: int = 1, *,   # noqa: A002
             module: str = ENTRYPOINTS) -> None:
    """Run job function ``<module>.<name>`` for a rule's ``run:`` block: in the worker, else in a process.

    Snakemake runs a ``run:`` block in a thread of its own process (the profile's
    ``force-use-threads``), so no Python process is started for the job: the thread hands
    the job to the run's worker, whose fork runs it with Snakemake's streams and folder and
    the environment Snakemake gives a job of ``threads`` threads, and waits.  Without a
    worker (``GAITSTATS_WORKER=off``, a cluster job, a worker that cannot be reached) the job
    runs in a ``python`` process of its own, as a ``script:`` job would; never in the thread,
    where it would share the interpreter with the other jobs.

    Writes the job's resource record (:func:`write_resources`; wall time from this call).

    Raises
    ------
    JobFailed
        The job ended with a non-zero status; the job printed its own message (and wrote it to
        its log) before.
    """
    started = time.time()
    smk = RuleJob(input=input, output=output, params=params, log=log, config=config, rule=rule)
    env = dict(os.environ)
    env.update({variable: str(threads) for variable in _THREAD_VARIABLES})   # as snakemake.shell sets them
    path = env.pop(SOCKET_ENV, None)
    try:
        outcome = None
        for server in _servers(path, module, name):
            outcome = _run_in_worker(server, module, name, smk, env=env, interrupts=_INTERRUPTS)
            if outcome is not None:
                break
    except _NotStarted:   # no record: the job never ran
        raise JobFailed(f"job {rule} was stopped by Ctrl-C.") from None
    if outcome is None:
        status = _run_in_process(module, name, smk, env, rule=rule)    # writes its own resource record
    else:
        status, cpu_s, rss_kb, forked = outcome
        resources_log = getattr(log, "resources", None)
        if resources_log:
            write_resources(resources_log, wall_s=time.time() - started, cpu_s=cpu_s, max_rss_mb=rss_kb / 1024,
                            where="worker", wait_s=forked - started)
    if status == 0:
        return
    if status < 0:   # a process of its own, ended by a signal
        raise JobFailed(f"job {rule} was stopped by signal {signal.Signals(-status).name}.")
    if status == _INTERRUPTED_STATUS and _INTERRUPTS.interrupted:
        raise JobFailed(f"job {rule} was stopped by Ctrl-C.")
    logs = ", ".join(str(p) for p in log if not str(p).endswith(".tsv"))
    raise JobFailed(f"job {rule} ended with exit status {status}; its message is above"
                    + (f" and in {logs}" if logs else "") + ".")


def _servers(path: str | None, module: str, name: str) -> list[str]:
    """The sockets to try for job ``<module>.<name>``, in order: the study server's for a study
    job (:data:`STUDY_JOBS`), then the worker's (a study server that is gone)."""
    if not path:
        return []
    study = os.path.join(os.path.dirname(path), STUDY_SERVER.socket)
    if module == ENTRYPOINTS and name in STUDY_JOBS and os.path.exists(study):
        return [study, path]
    return [path]


def _run_in_process(module: str, name: str, smk, env: dict, *, rule: str) -> int:
    """Run the job in a ``python`` process of its own (:func:`run_job` there); its exit status.

    The process gets this process's ``sys.path``, as a fork of the worker does.
    """
    import subprocess

    try:
        request = _pickled_job(module, name, smk)
    except Exception as exc:   # noqa: BLE001 - said as the job's failure, with the reason
        raise JobFailed(f"job {rule}: its input, output, params or log cannot be handed to a process "
                        f"({type(exc).__name__}: {exc}).") from None
    process = subprocess.Popen([sys.executable, "-m", "gaitstats.workflow.worker", "--job"], stdin=subprocess.PIPE,
                               env=env)
    process.communicate(request)
    return process.returncode


def forward_interrupts() -> None:
    """Pass Ctrl-C (SIGINT) on to the forks of the jobs :func:`run_rule` waits for.

    The forks run in the worker's session, which the terminal's Ctrl-C does not reach, and
    :func:`run_rule` waits in a thread, which cannot take signals: so this process's SIGINT
    handler (installed here, in the main thread) forwards it, then does what the handler it
    replaces did (Python's ``KeyboardInterrupt``, which Snakemake handles).  A job run in a
    process of its own is in this process's group and gets the terminal's Ctrl-C itself.
    Jobs still waiting for the worker to fork them (it may be importing, or in a warm-up
    step) are not handed off (:class:`_Interrupts`).  Nothing is installed off the main
    thread (where Python allows no handler) or where SIGINT is ignored (a run in the
    background of a script, whose jobs must not stop at a Ctrl-C meant for the foreground).
    """
    if threading.current_thread() is not threading.main_thread():
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous == signal.SIG_IGN or getattr(previous, "_gaitstats_forwards", False):
        return

    def interrupt(signum, frame):
        _INTERRUPTS.interrupt()
        if callable(previous):
            previous(signum, frame)
        else:   # SIG_DFL (or a handler not set from Python): the default action, as before
            signal.signal(signal.SIGINT, signal.SIG_DFL)
            os.kill(os.getpid(), signal.SIGINT)

    interrupt._gaitstats_forwards = True
    signal.signal(signal.SIGINT, interrupt)


def _pickled_job(module: str, name: str, smk, **fields) -> bytes:
    """The request for a fork or a process: the job object pickled apart, to be unpickled there
    after taking this process's ``sys.path`` (plus ``fields``)."""
    return pickle.dumps({"module": module, "name": name, "path": list(sys.path),
                         "smk": pickle.dumps(smk, protocol=pickle.HIGHEST_PROTOCOL), **fields},
                        protocol=pickle.HIGHEST_PROTOCOL)


def _receive(conn: socket.socket, size: int) -> bytes | None:
    """Exactly ``size`` bytes, or None if the other side closed first."""
    chunks, left = [], size
    while left:
        try:
            chunk = conn.recv(left)
        except InterruptedError:
            continue
        if not chunk:
            return None
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


# ---------------------------------------------------------------------------------------
# The worker's side


class _Stop(BaseException):
    """Raised by the worker's SIGTERM handler: stop serving now."""


def serve(path: str, *, parent_pid: int, preload=PRELOAD, warm_up=(), shared=(), study=None,
          listener=None) -> None:
    """Listen on UNIX socket ``path``, import ``preload``, then fork one process per job.

    Binds before importing, so a job that connects early waits in the socket's backlog
    instead of importing everything itself.  While no job is waiting, runs the steps of
    ``warm_up`` (:data:`WARM_UP`), one at a time.  Stops when SIGTERM arrives or when process
    ``parent_pid`` (the Snakemake that started it) is gone, and removes the socket.

    Imports ``shared`` first, then ``preload``.  With ``study`` (a :class:`Server`,
    :data:`STUDY_SERVER`: a socket name, its preload and warm-up), also binds that socket
    beside ``path`` and, between the two imports, forks a second server there, which inherits
    ``shared`` and serves on its own (it stops when this one is gone); this one stops it, and
    waits for it, when it stops.  ``listener`` is a socket already bound to ``path``.
    """
    study_listener, study_pid = None, None
    if study is not None:   # first: start() waits for ``path``, and a study job must then find both
        study_path = os.path.join(os.path.dirname(path), study.socket)
        study_listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        study_listener.bind(study_path)
        study_listener.listen(64)
    if listener is None:
        listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        listener.bind(path)
        listener.listen(64)
    server_pid = os.getpid()

    stopping = []

    def on_term(signum, _frame):
        if os.getpid() != server_pid:   # a fork, before it set its own handlers
            os._exit(128 + signum)
        stopping.append(signum)          # for an import that swallows or wraps the _Stop
        raise _Stop                      # at once, also from a wait for a job or an import

    try:
        signal.signal(signal.SIGTERM, on_term)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})   # a study server: blocked across its fork
        signal.signal(signal.SIGINT, signal.SIG_IGN)   # Ctrl-C goes to the jobs, which forward it to their forks
        _preload(shared, stopping)
        if study_listener is not None:
            if _started_threads("preloaded modules"):
                return
            gc.freeze()   # as before a job's fork: the server's collections leave the shared heap alone
            # SIGTERM waits until the server's pid is known here, and until the server has its own handler
            blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})
            try:
                study_pid = _fork_server(study_path, study_listener, listener, study)
            finally:
                signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
            study_listener.close()
        _preload(preload, stopping)
        if _started_threads("preloaded modules"):
            return
        steps = _WarmUp(warm_up, stopping)
        while _alive(parent_pid) and not stopping:
            if study_pid in _reap():   # the study server ended by itself: nothing to stop later
                study_pid = None
            listener.settimeout(_IDLE_S if steps else 0.5)
            try:
                conn, _ = listener.accept()
            except (socket.timeout, InterruptedError):
                if steps:      # nobody waiting
                    steps.step()
                    if _started_threads("warm-up steps"):
                        return
                continue
            sys.stdout.flush()
            sys.stderr.flush()
            # The fork's garbage collector leaves what it inherits alone: its full collections
            # would otherwise walk (and so copy, page by page) the worker's imported heap.
            # 1.2-2.4 CPU-s less over the demo's forks (benchmarks/README.md).
            gc.freeze()
            pid = os.fork()
            if pid == 0:   # the fork: whatever happens, it ends here, never in serve()'s clean-up below
                code = 1
                try:
                    listener.close()
                    conn.settimeout(None)
                    code = _child(conn)
                except KeyboardInterrupt:   # Ctrl-C before or after the job's function
                    code = _INTERRUPTED_STATUS
                except BaseException:       # noqa: BLE001 - e.g. its job's side gone before it started
                    code = 1
                finally:
                    os._exit(code)
            conn.close()
    except _Stop:
        pass
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)   # a second SIGTERM must not cut the clean-up short
        listener.close()
        if study_listener is not None:
            study_listener.close()
            _stop_server(study_pid)   # None: never forked, or ended (and reaped) already
            _unlink(study_path)       # the server removes it itself, unless it died or was never forked
        _unlink(path)
        folder = os.path.dirname(path)
        if os.path.basename(folder).startswith(_FOLDER_PREFIX):   # only if start() made it for this worker
            try:                                                  # (and it is empty)
                os.rmdir(folder)
            except OSError:
                pass
        _reap()


def _preload(modules, stopping) -> None:
    """Import ``modules``; one that fails is reported (the job importing it fails with the real error)."""
    for module in modules:
        if stopping:
            raise _Stop
        try:
            importlib.import_module(module)
        except Exception as exc:   # noqa: BLE001 - the job importing it will fail with the real error
            if stopping:           # the _Stop, wrapped by the import (e.g. in a RuntimeError)
                raise _Stop from None
            print(f"gaitstats worker: could not preload {module}: {exc}", file=sys.stderr, flush=True)


def _fork_server(path: str, listener, other, server) -> int:
    """Fork a server on ``listener`` (bound to ``path``) that stops when this process is gone; its pid.

    ``server`` is a :class:`Server` (socket name, preload, warm-up); ``other`` is this process's own listener,
    which the new server closes.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:   # the study server: whatever happens, it ends here
        code = 0
        try:
            other.close()
            serve(path, parent_pid=parent, preload=server.preload, warm_up=server.warm_up, listener=listener)
            _flush()
        except BaseException:   # noqa: BLE001
            code = 1
        finally:
            os._exit(code)
    return pid


def _stop_server(pid: int | None) -> None:
    """Stop the server :func:`_fork_server` started, and wait for it (its CPU time then counts in ours)."""
    if pid is None:
        return
    _signal(pid, signal.SIGTERM)
    deadline = time.monotonic() + 3.0   # within stop()'s 5 s for the worker itself
    while True:
        try:
            done, _ = os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:   # reaped already (it ended before)
            return
        if done:
            return
        if time.monotonic() > deadline:
            _signal(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            return
        time.sleep(0.01)


def _unlink(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


#: How long the worker waits for a job before it runs a warm-up step.
_IDLE_S = 0.02


class _WarmUp:
    """The steps of :data:`WARM_UP` still to run; a failing one is reported and dropped."""

    def __init__(self, names, stopping):
        self._pending = list(names)
        self._running = None
        self._stopping = stopping

    def __bool__(self) -> bool:
        return bool(self._pending) or self._running is not None

    def step(self) -> None:
        """Run the next step (starting the next warm-up when one is done)."""
        if not self:
            return
        name = self._running[0] if self._running else self._pending[0]
        try:
            if self._running is None:
                module, function = self._pending.pop(0).split(":")
                self._running = (name, iter(getattr(importlib.import_module(module), function)()))
            next(self._running[1])
        except StopIteration:
            self._running = None
        except (Exception, SystemExit) as exc:   # noqa: BLE001 - the job needing it does it itself
            if self._stopping:     # the _Stop, wrapped
                raise _Stop from None
            self._running = None
            print(f"gaitstats worker: could not warm up {name}: {exc}", file=sys.stderr, flush=True)


def _started_threads(what: str) -> bool:
    """Whether this process has threads besides the main one (then it must not fork: said on stderr)."""
    others = _other_threads()
    if others:   # fork() copies only this thread, and with it the locks the others hold
        print(f"gaitstats worker: not forking jobs: the {what} started {len(others)} other "
              f"thread(s) ({', '.join(others)}), which a fork would not copy; each job runs in a process "
              "of its own.", file=sys.stderr, flush=True)
    return bool(others)


def _other_threads() -> list[str]:
    """Names of this process's threads other than the calling one (Linux; [] elsewhere)."""
    own = str(threading.get_native_id())
    try:
        tasks = os.listdir("/proc/self/task")
    except OSError:
        return []
    names = []
    for task in tasks:
        if task != own:
            try:
                with open(f"/proc/self/task/{task}/comm", encoding="utf-8") as comm:
                    names.append(comm.read().strip())
            except OSError:   # it ended meanwhile
                pass
    return names


def _alive(parent_pid: int) -> bool:
    """Whether the process that started the worker still runs (an orphan is re-parented)."""
    return os.getppid() == parent_pid


def _reap() -> list[int]:
    """Collect the ended children (forks, the study server); their pids."""
    reaped = []
    while True:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return reaped
        if pid == 0:
            return reaped
        reaped.append(pid)


def _child(conn: socket.socket) -> int:
    """In the fork: take the job's streams, folder and environment, run it, report its status."""
    for signum in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(signum, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        header, fds, _flags, _addr = socket.recv_fds(conn, _HEADER.size, 3)
        if len(header) != _HEADER.size or len(fds) != 3:
            return 2
        body = _receive(conn, _HEADER.unpack(header)[0])
        if body is None:
            return 2
        request = pickle.loads(body)
    except Exception:            # noqa: BLE001 - a broken request: the job's side runs it itself
        return 2
    for target, fd in zip((0, 1, 2), fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    sys.path[:] = request["path"]
    os.environ.pop(SOCKET_ENV, None)   # a job's own subprocesses run in their own processes
    conn.sendall(_PID.pack(os.getpid()))
    _watch_for_hang_up(conn)
    try:
        smk = pickle.loads(request["smk"])
    except Exception:            # noqa: BLE001 - reported as the job's own failure would be
        import traceback

        traceback.print_exc()
        code = 1
    else:
        code = _call(request["module"], request["name"], smk)
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # the job is done: a late Ctrl-C must not cut its report short
    _flush()
    usage = resource.getrusage(resource.RUSAGE_SELF)
    try:
        conn.sendall(_STATUS.pack(code, usage.ru_utime, usage.ru_stime, usage.ru_maxrss))
    except OSError:
        pass
    return code


def _flush() -> None:
    import logging

    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass


def _watch_for_hang_up(conn: socket.socket) -> None:
    """Stop this fork if the process waiting for it goes away (Snakemake, or a job script; killed or crashed)."""
    def watch():
        try:
            gone = conn.recv(1) == b""
        except OSError:
            gone = True
        if gone:
            os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


# ---------------------------------------------------------------------------------------
# Starting and stopping (gaitstats.workflow.hooks, from the Snakefile)


def start(directory: str | None = None):
    """Start a worker for this process's run; returns its handle (``subprocess.Popen``) or None.

    The socket lives in a new temporary folder (``directory`` or the system's), which the
    worker removes when it stops; its path is put in this process's environment
    (:data:`SOCKET_ENV`) so that the jobs Snakemake starts next find it.  The worker's own
    messages (a module it could not preload) go to this process's standard error.
    """
    import subprocess
    import tempfile

    folder = tempfile.mkdtemp(prefix=_FOLDER_PREFIX, dir=directory)
    path = os.path.join(folder, "worker.sock")
    env = dict(os.environ)
    env.update({name: "1" for name in _THREAD_VARIABLES})
    # pyarrow's jemalloc otherwise starts a background thread when pandas is imported
    env[_ARROW_JEMALLOC] = ",".join(filter(None, (env.get(_ARROW_JEMALLOC), "background_thread:false")))
    env.pop(SOCKET_ENV, None)
    process = subprocess.Popen([sys.executable, "-m", "gaitstats.workflow.worker", path, str(os.getpid())],
                               stdin=subprocess.DEVNULL, env=env, start_new_session=True)
    # wait (briefly) for the socket, so that the first jobs do not fall back to their own process
    deadline = time.monotonic() + 10.0
    while not os.path.exists(path) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    if not os.path.exists(path):
        process.kill()
        process.wait()
        import shutil

        shutil.rmtree(folder, ignore_errors=True)
        return None
    os.environ[SOCKET_ENV] = path
    process.gaitstats_folder = folder
    return process


def stop(process) -> None:
    """Stop a worker that :func:`start` returned, and remove its folder."""
    import shutil

    os.environ.pop(SOCKET_ENV, None)
    if process is None:
        return
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=5)
        except Exception:       # noqa: BLE001
            process.kill()
            process.wait()
    shutil.rmtree(getattr(process, "gaitstats_folder", ""), ignore_errors=True)


if __name__ == "__main__" and sys.argv[1:] == ["--job"]:   # one job, pickled on stdin (_run_in_process)
    _request = pickle.load(sys.stdin.buffer)
    sys.path[:] = _request["path"]   # before the job object, whose classes it may need
    run_job(_request["name"], pickle.loads(_request["smk"]), module=_request["module"])   # exits with its status
elif __name__ == "__main__":   # python -m gaitstats.workflow.worker SOCKET PARENT_PID
    serve(sys.argv[1], parent_pid=int(sys.argv[2]), shared=SHARED, preload=PRELOAD, study=STUDY_SERVER)
    _flush()
    os._exit(0)   # nothing left to finalise: skip tearing down numpy, pandas, matplotlib (0.1-0.3 s)
