"""Performance figures of the whole workflow, each a ratio of two times measured in the same run.

Run from the project root, in the project's environment::

    .venv/bin/python benchmarks/bench_pipeline.py --quick             # tiny data, ~10 min
    .venv/bin/python benchmarks/bench_pipeline.py --out bench.json    # demo raw/, 10/30/100 brace participants
    .venv/bin/python benchmarks/bench_pipeline.py --scaling 10 30     # what fits in the time you have

Every Snakemake run happens in a fresh folder under ``--work`` (default: a temporary
folder), never in the project itself: Snakefile, workflow/, profiles/, config/ and
src/gaitstats/schemas are copied as a user's clone holds them, with the raw folder as
``raw/`` (the logic of ``tests/conftest.copy_workflow``).  With ``--quick`` the raw folder
is ``tests/data/raw`` and, as in the tests, the continuous-vs-discrete study uses all
usable cycles.

What is measured (goals in brackets; ``"meets_goal"`` says whether each holds):

1. ``cold``: wall time of ``snakemake --cores 2`` on a fresh copy of the raw folder, over
   the *input floor*: the wall time of one Python process (start-up and imports
   included) that reads every raw file.  Two floors are timed: ``plain`` (``ezc3d.c3d``
   and ``pandas.read_csv``, no checks) and ``readers`` (the project's readers via
   ``gaitstats.workflow.checks.read_trial_file``, with the checks validation runs).  The goal
   [<= 5x] is judged against ``readers``.  Where the time goes: per rule, the number of
   jobs, total and mean wall time, from two sources -- the jobs' resource records (below) and
   the Snakemake log (``[date]`` ... ``jobid: N`` ... ``Finished jobid: N``; 1 s resolution,
   includes Snakemake's own per-job work).  The per-job fixed overhead is timed separately:
   ``python -c pass``, ``python -c "import gaitstats.workflow.steps, pandas, scipy.signal"``,
   the import lines of each job function, and a null workflow (a rule whose job does nothing,
   run for 1 and for 11 jobs) whose difference / 10 is Snakemake's whole cost per job, as a
   ``script:`` and, with the worker, as a ``run:`` block like the workflow's; the null script
   also reports how long after its process started its first line ran (interpreter +
   Snakemake preamble).
2. ``versus_script``: the same analysis as one plain Python process on one core
   (``benchmarks/single_process.py``: every subject, study, figure and provenance record
   with gaitstats' own functions) on a fresh copy of the same raw folder.  Workflow wall /
   script wall [<= 0.6] and workflow CPU / script CPU [<= 1.3]; the two ``results/`` must
   hold byte-identical products (``compare_results.py``); per-figure times of the script.
   ``--pairs N`` runs N - 1 more (cold run, one process) pairs one after the other and
   reports the median ratios (``versus_script.pairs``): on a shared VM one run differs from
   the next by up to 30 %.
   ``two_at_once``: two copies of the one process at the same time, each one CPU's work:
   what the same work costs when both CPUs are busy; ``bound_worker``: with it and the cold
   run's own Snakemake start-up and exit, the least wall time a 2-core run could take.
3. ``incremental``: after the cold run, one brace subject is copied under a new id
   (``subject.yaml`` ``id`` edited) and the workflow re-run; the jobs that ran (from the
   log) are listed and checked against what may run (that subject's validation and
   per-trial jobs, and the brace group jobs: study metrics, stats, the brace figure, the
   methods/provenance record, ``all``).  Wall time / cold wall time [<= 0.25], and
   against that subject's own steps in one process (``single_process.py --subject``):
   [<= 2 x that + 3 s].  With ``--pairs N`` it is timed N times (the subject removed and its
   study re-run in between, untimed; ``runs_wall_s``), and the median is judged against the
   median of the N cold runs (``of_cold_wall_s``): one run of it differs from the next by up to 30 %.
   ``floor_s``: the least it can take with Snakemake's start and exit as they were, measured in
   the last timed run (``timeline``, as for the cold run): Snakemake's start to its first job,
   the chain of jobs that each need the one before at their CPU time (the subject's, its
   study's, the larger of the findings and provenance: ``chain_cpu_s``, from their resource
   records; no wait for the worker, no gap between jobs), and its exit after the last job.
   ``floor_with_waits_s``: the same with each link's measured wait for its fork (``chain_wait_s``,
   the records' ``wait_s``: the first job waits while the worker is still importing).
4. ``scaling``: brace-only raw folders written by
   ``gaitstats.simulate.brace.write_brace_study(..., walking_s=60)`` for N participants
   (10, 30, 100; ``--quick``: 3, 6, 12), run cold with ``--cores 2``.  Wall time of the
   largest over the smallest [<= N ratio, i.e. at most linear], and the peak memory of
   any one job at each N [flat: largest / smallest <= 1.5].
5. ``cores``: the cold run with ``--cores 1`` on another fresh copy; speed-up =
   wall(1) / wall(2) [>= 1.7].
6. ``kantz``: the JSON of ``benchmarks/bench_kantz.py`` (``--quick``: N = 1e3, 1e4).

Per-job memory and time come from the resource record each job writes
(``results/benchmarks/<kind>/<name>.tsv``, ``gaitstats.workflow.worker.write_resources``: wall
time from the start of the job's ``run:`` block, CPU of the worker's fork that ran it (or of the
job's own process), peak memory); Snakemake's ``benchmark:`` directive would time only the
block's thread, which holds none of the work.  A thread also samples the process tree of the
``snakemake`` process every ``--sample-s`` (0.05 s) with psutil: the snakemake process's own CPU
time (``snakemake_process_cpu_s``), and the job scripts of older trees
(``python .snakemake/scripts/tmpXXXX.<script>.py``; none since the jobs are ``run:`` blocks).  The cold run is made twice, with the worker (the default) and
with ``GAITSTATS_WORKER=off`` (each job in its own process), and both are compared with the one
process.  The per-job fixed cost is timed for both: a null workflow of 1 and of 11 jobs, with
and without a worker.  The sampler costs ~1-3 % of one core.

Noise: the machine may be shared.  Each run also records the CPU time of its children
(user + system, from ``resource.getrusage(RUSAGE_CHILDREN)``) and the 1-minute load
average before and after, so a ratio that is off because of contention can be told from
one that is off because of the workflow.  A speed probe (``speed.py``) is timed before and
after each timed run (``speed_probe_s``; all of them, and their spread, in ``noise``), and each
goal judged on several runs gets a ``verdict`` (``verdict_wall``, ``verdict_cpu`` from the pairs,
the incremental's ``verdict`` and ``verdict_vs_subject`` from its timed runs): met or not met only
when every repeat agrees, else within the noise.  Prints one JSON document (and writes it to
``--out``).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import datetime as dt
import json
import math
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import defaultdict
from pathlib import Path

import psutil
import yaml
from speed import noise_summary, probed, speed_probe, verdict

ROOT = Path(__file__).resolve().parents[1]
DEMO_RAW = ROOT / "raw"
TINY_RAW = ROOT / "tests" / "data" / "raw"
PYTHON = Path(sys.executable)
SNAKEMAKE = PYTHON.with_name("snakemake")
GOALS = {"cold_over_floor": 5.0, "incremental_over_cold": 0.25, "cores_speedup": 1.7, "job_peak_rss_growth": 1.5,
         # issue #19: the workflow against one plain process doing the same (benchmarks/single_process.py)
         "cold_wall_over_script": 0.6, "cold_cpu_over_script": 1.3,
         "incremental_over_subject_script_factor": 2.0, "incremental_over_subject_script_plus_s": 3.0}
SCRIPT_RE = re.compile(r"\.snakemake/scripts/tmp[^/.]+\.(\w+)\.py")


# --------------------------------------------------------------------------- machine

def machine_info() -> dict:
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for name in ("numpy", "pandas", "scipy", "ezc3d", "snakemake"):
        try:
            versions[name] = __import__(name).__version__
        except Exception:  # noqa: BLE001 - informational only
            versions[name] = None
    return {
        "date": dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "cpu_model": model,
        "logical_cpus": os.cpu_count(),
        "cpus_available": len(os.sched_getaffinity(0)),
        "ram_gb": round(psutil.virtual_memory().total / 2**30, 1),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "load_average_at_start": os.getloadavg(),
        "versions": versions,
    }


# --------------------------------------------------------------------------- work folders

def copy_workflow(dest: Path, raw: Path, *, all_cycles: bool) -> Path:
    """A user's clone in ``dest``: as tests/conftest.copy_workflow, with ``raw`` as raw/."""
    dest.mkdir(parents=True, exist_ok=True)
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    shutil.copytree(ROOT / "workflow", dest / "workflow", symlinks=True, ignore=ignore)
    shutil.copytree(ROOT / "profiles", dest / "profiles", ignore=ignore)
    shutil.copytree(ROOT / "src" / "gaitstats" / "schemas", dest / "src" / "gaitstats" / "schemas")
    shutil.copytree(raw, dest / "raw", ignore=ignore)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    if all_cycles:
        config["studies"]["continuous_vs_discrete"]["cycles"] = {"first": 0, "count": None}
    (dest / "config").mkdir(exist_ok=True)
    (dest / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    return dest


def brace_raw(dest: Path, n: int, seed: int = 20240601) -> Path:
    """A brace-only raw folder with ``n`` simulated participants (60 s walking bouts)."""
    from gaitstats.simulate.brace import write_brace_study

    write_brace_study(dest, dest.parent / f"{dest.name}_truth", seed=seed, n_participants=n, walking_s=60)
    return dest


# --------------------------------------------------------------------------- sampling

_TICK = os.sysconf("SC_CLK_TCK")


def _boot_now() -> float:
    return time.clock_gettime(time.CLOCK_BOOTTIME)


def _start_since_boot(pid: int) -> float:
    """Process start, s since boot, to one clock tick (psutil's create_time adds a 1-s-resolution btime)."""
    stat = Path(f"/proc/{pid}/stat").read_text()
    return int(stat.rsplit(")", 1)[1].split()[19]) / _TICK


def _hwm_kb(pid: int) -> int | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except (OSError, ValueError):
        return None
    return None


class TreeSampler(threading.Thread):
    """Samples the descendants of one process: start, last seen and peak RSS of each."""

    def __init__(self, pid: int, interval: float):
        super().__init__(daemon=True)
        self.root, self.interval = psutil.Process(pid), interval
        self.procs: dict[tuple[int, float], dict] = {}
        self.root_hwm_kb = 0
        self.root_cpu_s = 0.0      # the snakemake process's own CPU (user + system) at the last sample
        self._halt = threading.Event()

    def run(self) -> None:
        while not self._halt.is_set():
            now = _boot_now()
            try:
                children = self.root.children(recursive=True)
                self.root_hwm_kb = max(self.root_hwm_kb, _hwm_kb(self.root.pid) or 0)
                times = self.root.cpu_times()
                self.root_cpu_s = times.user + times.system
            except psutil.Error:
                break
            for proc in children:
                try:
                    key = (proc.pid, _start_since_boot(proc.pid))
                    entry = self.procs.get(key)
                    if entry is None:
                        cmd = " ".join(proc.cmdline())
                        match = SCRIPT_RE.search(cmd)
                        entry = self.procs[key] = {"script": match.group(1) if match else None,
                                                   "cmd": cmd[:200], "start": key[1], "hwm_kb": 0}
                    hwm = _hwm_kb(proc.pid)
                    if hwm:
                        entry["hwm_kb"] = max(entry["hwm_kb"], hwm)
                    entry["last"] = now
                except (psutil.Error, OSError, IndexError, ValueError):
                    continue
            self._halt.wait(self.interval)

    def stop(self) -> None:
        self._halt.set()
        self.join()

    def jobs(self) -> list[dict]:
        """The sampled job-script processes (other processes, e.g. shells, are left out)."""
        return [
            {"script": e["script"], "wall_s": max(0.0, e["last"] - e["start"]) + self.interval / 2,
             "peak_rss_mb": e["hwm_kb"] / 1024}
            for e in self.procs.values() if e["script"] and "last" in e
        ]


# --------------------------------------------------------------------------- snakemake runs

_TS = re.compile(r"^\[(\w{3} \w{3}\s+\d+ \d\d:\d\d:\d\d \d{4})\]$")


def parse_log(path: Path) -> list[dict]:
    """Jobs of a Snakemake log: rule, jobid, wildcards and wall time (1 s resolution)."""
    jobs: dict[str, dict] = {}
    stamp = rule = None
    for line in path.read_text().splitlines():
        if m := _TS.match(line):
            stamp = dt.datetime.strptime(" ".join(m.group(1).split()), "%a %b %d %H:%M:%S %Y")
        elif m := re.match(r"^(?:local)?rule (\w+):$", line):
            rule = m.group(1)
        elif (m := re.match(r"^\s+jobid: (\d+)$", line)) and rule:
            jobs[m.group(1)] = {"rule": rule, "start": stamp, "wildcards": {}}
            current = jobs[m.group(1)]
        elif (m := re.match(r"^\s+wildcards: (.*)$", line)) and rule:
            current["wildcards"] = dict(kv.split("=", 1) for kv in m.group(1).split(", "))
        elif m := re.match(r"^Finished jobid: (\d+)", line):
            job = jobs.get(m.group(1))
            if job:
                job["wall_s"] = (stamp - job["start"]).total_seconds()
            rule = None
    return [{"jobid": int(k), "rule": v["rule"], "wildcards": v["wildcards"], "log_wall_s": v.get("wall_s")}
            for k, v in jobs.items()]


def run_snakemake(work: Path, *args: str, sample_s: float, timeout_s: float, env: dict | None = None) -> dict:
    """One snakemake run in ``work``: wall and CPU time, sampled jobs, parsed log; ``env`` adds variables."""
    env = dict(os.environ, MPLBACKEND="Agg", PATH=f"{PYTHON.parent}{os.pathsep}{os.environ.get('PATH', '')}",
               **(env or {}))
    logs_before = set((work / ".snakemake" / "log").glob("*.log"))
    load_before = os.getloadavg()[0]
    cpu_before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start, launched = time.perf_counter(), time.time()
    with open(work / f"snakemake_{int(time.time())}.out", "w") as out:
        proc = subprocess.Popen([str(SNAKEMAKE), *args], cwd=work, env=env, stdout=out, stderr=subprocess.STDOUT)
        sampler = TreeSampler(proc.pid, sample_s)
        sampler.start()
        try:
            rc = proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            rc = proc.wait()
        wall, ended = time.perf_counter() - start, time.time()
        sampler.stop()
    cpu_after = resource.getrusage(resource.RUSAGE_CHILDREN)
    logs = sorted(set((work / ".snakemake" / "log").glob("*.log")) - logs_before)
    if rc != 0:
        raise RuntimeError(f"snakemake {' '.join(args)} in {work} exited {rc}; see {out.name}")
    return {
        "args": list(args),
        "wall_s": wall,
        "launched_epoch_s": launched,
        "ended_epoch_s": ended,
        "cpu_s": (cpu_after.ru_utime - cpu_before.ru_utime) + (cpu_after.ru_stime - cpu_before.ru_stime),
        "snakemake_peak_rss_mb": sampler.root_hwm_kb / 1024,
        "snakemake_process_cpu_s": sampler.root_cpu_s,
        "load_average_1min": [load_before, os.getloadavg()[0]],
        "sampled": sampler.jobs(),
        "log": parse_log(logs[-1]) if logs else [],
    }


def summarise(run: dict) -> dict:
    """Per-rule / per-script totals and means of one run; the raw per-job lists are dropped."""
    by_script = defaultdict(list)
    for job in run["sampled"]:
        by_script[job["script"]].append(job)
    by_rule = defaultdict(list)
    for job in run["log"]:
        if job["log_wall_s"] is not None and job["rule"] != "all":
            by_rule[job["rule"]].append(job["log_wall_s"])
    scripts = {
        name: {"jobs": len(js), "total_s": round(sum(j["wall_s"] for j in js), 2),
               "mean_s": round(statistics.fmean(j["wall_s"] for j in js), 2),
               "max_peak_rss_mb": round(max(j["peak_rss_mb"] for j in js), 1)}
        for name, js in sorted(by_script.items(), key=lambda kv: -sum(j["wall_s"] for j in kv[1]))
    }
    rules = {
        name: {"jobs": len(ts), "total_s": sum(ts), "mean_s": round(statistics.fmean(ts), 2)}
        for name, ts in sorted(by_rule.items(), key=lambda kv: -sum(kv[1]))
    }
    job_total = sum(j["wall_s"] for j in run["sampled"])
    return {
        "wall_s": round(run["wall_s"], 2),
        "cpu_s": round(run["cpu_s"], 2),
        "jobs": len([j for j in run["log"] if j["rule"] != "all"]),
        "cpu_utilisation_of_cores": None,  # filled by the caller, who knows the cores
        "sum_job_script_wall_s": round(job_total, 2),
        "max_job_peak_rss_mb": round(max((j["peak_rss_mb"] for j in run["sampled"]), default=0.0), 1),
        "snakemake_process_peak_rss_mb": round(run["snakemake_peak_rss_mb"], 1),
        "snakemake_process_cpu_s": round(run["snakemake_process_cpu_s"], 2),
        "load_average_1min_before_after": [round(x, 2) for x in run["load_average_1min"]],
        "per_script_sampled": scripts,
        "per_rule_from_log": rules,
    }


def job_record(tsv: Path) -> dict[str, str]:
    """One job's resource record (results/benchmarks/<kind>/<name>.tsv): column -> value."""
    header, values = tsv.read_text().splitlines()[:2]
    return dict(zip(header.split("\t"), values.split("\t")))


def record_number(row: dict[str, str], key: str) -> float:
    """A number of a job record; NaN where an older tree's record lacks the column or says NA."""
    value = row.get(key, "NA")
    return math.nan if value in ("NA", "-", "") else float(value)


def job_records(work: Path) -> dict:
    """Per rule kind, from the resource record each job writes (results/benchmarks/, gaitstats.workflow.worker).

    ``s`` is the job's wall time from its ``run:`` block's start, ``cpu_time`` the CPU seconds of
    the fork that ran it (without the worker: of its own process), ``max_rss`` its peak resident
    memory (MB), ``process`` where its function ran (``worker`` or ``process``), ``wait_s`` how
    much of ``s`` it waited before its work could start (for the worker's fork: the worker still
    importing).  Older trees wrote the same folder with Snakemake's ``benchmark:`` directive
    (the first three columns).
    """
    out = {}
    for folder in sorted((work / "results" / "benchmarks").glob("*")):
        rows = [job_record(tsv) for tsv in sorted(folder.glob("*.tsv"))]

        def numbers(key, rows=rows):
            return [x for x in (record_number(r, key) for r in rows) if not math.isnan(x)]
        wall, cpu, rss, wait = numbers("s"), numbers("cpu_time"), numbers("max_rss"), numbers("wait_s")
        out[folder.name] = {"jobs": len(rows), "total_s": round(sum(wall), 2), "mean_s": round(statistics.fmean(wall), 2),
                            "max_s": round(max(wall), 2), "cpu_s": round(sum(cpu), 2) if cpu else None,
                            "max_rss_mb": round(max(rss), 1) if rss else None,
                            "wait_s": round(sum(wait), 2) if wait else None,
                            "max_wait_s": round(max(wait), 2) if wait else None,
                            "ran_in": sorted({r.get("process", "process") for r in rows})}
    return dict(sorted(out.items(), key=lambda kv: -kv[1]["total_s"]))


def timeline(work: Path, run: dict, cores: int) -> dict:
    """Where a run's wall time goes, from the jobs' resource records (results/benchmarks/).

    A job of this run runs from its ``run:`` block's start (the record's file time minus its
    ``s``) to its record's writing.  ``to_first_job_s``: Snakemake's start-up, from launching it
    to the first job's block; ``after_last_job_s``: from the last record to Snakemake's exit; in between,
    how long ``cores``, fewer or no jobs ran at once (a job waiting for the worker counts as
    running), the core-seconds left idle, and the seconds jobs waited for their fork
    (``waited_s``: all of them; ``first_job_waited_s``: the first job's, the worker's imports
    that Snakemake's start did not cover).
    """
    jobs, waits = [], []
    for tsv in (work / "results" / "benchmarks").glob("*/*.tsv"):
        row = job_record(tsv)
        end = tsv.stat().st_mtime
        if end >= run["launched_epoch_s"]:   # a job of this run (a re-run leaves the others' records)
            jobs.append((end - float(row["s"]), end))
            waits.append(record_number(row, "wait_s"))
    if not jobs:
        return {}
    first, last = min(a for a, _ in jobs), max(b for _, b in jobs)
    edges = sorted({first, last, *(a for a, _ in jobs), *(b for _, b in jobs)})
    running = {}
    for lo, hi in zip(edges, edges[1:]):
        n = sum(1 for a, b in jobs if a <= lo and b >= hi)
        running[min(n, cores)] = running.get(min(n, cores), 0.0) + (hi - lo)
    span, busy = last - first, sum(b - a for a, b in jobs)
    return {"to_first_job_s": round(first - run["launched_epoch_s"], 2),
            "jobs_span_s": round(span, 2),
            "after_last_job_s": round(run["ended_epoch_s"] - last, 2),
            "seconds_with_n_jobs_running": {str(n): round(t, 2) for n, t in sorted(running.items())},
            "idle_core_s_in_span": round(max(cores * span - busy, 0.0), 2),
            "waited_s": round(sum(waits), 2),
            "first_job_waited_s": round(waits[min(range(len(jobs)), key=lambda i: jobs[i][0])], 2),
            "note": "job = its run: block's start to its record; includes the wait for the worker (waited_s)"}


def cold(work: Path, raw: Path, cores: int, opts, env: dict | None = None) -> tuple[dict, dict]:
    copy_workflow(work, raw, all_cycles=opts.quick)
    before = speed_probe(f"before {work.name}")
    run = run_snakemake(work, "--cores", str(cores), sample_s=opts.sample_s, timeout_s=opts.timeout_s, env=env)
    run.update(probed(work.name, before))
    summary = summarise(run)
    summary.update({k: run[k] for k in ("speed_probe_s", "speed_probe_mean_s")})
    records = job_records(work)
    summary["per_rule_from_job_records"] = records
    summary["cpu_utilisation_of_cores"] = round(run["cpu_s"] / (run["wall_s"] * cores), 3)
    summary["timeline"] = timeline(work, run, cores)
    # a job's peak memory from its own record (with the worker the sampled script process holds none of the work)
    summary["max_job_peak_rss_mb"] = max((r["max_rss_mb"] or 0.0 for r in records.values()), default=0.0)
    jobs_cpu = sum(r["cpu_s"] or 0.0 for r in records.values())
    summary["cpu_breakdown"] = {
        "snakemake_process_s": round(run["snakemake_process_cpu_s"], 2),
        "jobs_s": round(jobs_cpu, 2),
        "other_s": round(run["cpu_s"] - run["snakemake_process_cpu_s"] - jobs_cpu, 2),
        "note": "jobs: their records (the forks); other: the worker's imports and warm-up, the sampler's "
                "share is not included (it runs in this process)"}
    return run, summary


# --------------------------------------------------------------------------- input floor

def floor_main(mode: str, raw: str, config_path: str) -> None:
    """Child process: read every raw file of ``raw`` once (``plain`` or ``readers``); print JSON."""
    t0 = time.perf_counter()
    from gaitstats import manifest

    config = yaml.safe_load(Path(config_path).read_text())
    if mode == "plain":
        import ezc3d
        import pandas as pd
    else:
        from gaitstats.workflow.checks import read_trial_file
    t_imports = time.perf_counter() - t0
    files = []
    for subject in manifest.find_subjects(Path(raw), studies=config["studies"]):
        for trial in manifest.load_subject(Path(raw), subject, studies=config["studies"]).trials:
            files += list(trial.files.items())
    nbytes = 0
    t1 = time.perf_counter()
    for kind, path in files:
        nbytes += Path(path).stat().st_size
        if mode == "readers":
            read_trial_file(kind, path, config)
        elif str(path).endswith(".c3d"):
            ezc3d.c3d(str(path))
        else:
            pd.read_csv(path)
    print(json.dumps({"files": len(files), "bytes": nbytes, "imports_s": t_imports,
                      "read_s": time.perf_counter() - t1}))


def input_floor(raw: Path, config: Path, repeats: int) -> dict:
    out = {}
    for mode in ("plain", "readers"):
        walls, inner = [], None
        for _ in range(repeats):
            start = time.perf_counter()
            proc = subprocess.run([str(PYTHON), __file__, "--_floor", mode, str(raw), str(config)],
                                  capture_output=True, text=True, check=True, cwd=ROOT)
            walls.append(time.perf_counter() - start)
            inner = json.loads(proc.stdout.strip().splitlines()[-1])
        out[mode] = {"process_wall_s_best": round(min(walls), 3), "process_wall_s_all": [round(w, 3) for w in walls],
                     **{k: (round(v, 3) if isinstance(v, float) else v) for k, v in inner.items()}}
    out["method"] = ("one `python` process per floor, wall time including start-up and imports, best of "
                     f"{repeats}; plain = ezc3d.c3d + pandas.read_csv, readers = gaitstats.workflow.checks.read_trial_file")
    return out


# --------------------------------------------------------------------------- fixed overhead per job

#: N jobs of one rule whose script (SCRIPT) does nothing
_NULL_RULES = """
N = int(open("n.txt").read())
rule all:
    input: expand("out/{i}.json", i=range(N))
rule null:
    output: "out/{i}.json"
    script: "SCRIPT"
"""
NULL_SNAKEFILE = _NULL_RULES.replace("SCRIPT", "null.py")
NULL_SCRIPT = """
import json, os, time
first_line = time.clock_gettime(time.CLOCK_BOOTTIME)
start = int(open("/proc/self/stat").read().rsplit(")", 1)[1].split()[19]) / os.sysconf("SC_CLK_TCK")
json.dump({"preamble_s": first_line - start}, open(snakemake.output[0], "w"))
"""
# the same null jobs as the workflow's rules run theirs: a run: block in a thread of Snakemake
# (--force-use-threads, as profiles/default sets it) hands each to the run's pre-imported worker,
# started and stopped as the workflow's Snakefile does it (gaitstats.workflow.hooks: ahead, while
# the Snakefile is read; Snakemake's Timer cancelled at the end)
NULL_WORKER_SNAKEFILE = """
import os, sys
sys.path.insert(0, os.getcwd())   # null_jobs, for the forks
from gaitstats.workflow import hooks as _hooks
from gaitstats.workflow.worker import run_rule
_hooks.start_ahead(workflow)
_W = []
onstart:
    _W.extend(_hooks.start_run(workflow))
onsuccess:
    _hooks.end_run(_W)
onerror:
    _hooks.end_run(_W)
N = int(open("n.txt").read())
rule all:
    input: expand("out/{i}.json", i=range(N))
rule null:
    output: "out/{i}.json"
    run:
        run_rule("noop", input, output, params, log, config, rule, threads, module="null_jobs")
"""
NULL_WORKER_FLAGS = ("--force-use-threads",)
NULL_JOBS = """
import json
def noop(smk):
    json.dump({}, open(smk.output[0], "w"))
"""


def _best_process_time(code: str, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run([str(PYTHON), "-c", code], check=True, cwd=ROOT, capture_output=True)
        times.append(time.perf_counter() - start)
    return round(min(times), 3)


# a fixed CPU-bound piece of the science's kind: filtering and reductions in numpy, a Python loop
CONCURRENCY_WORK = """
import json, time
import numpy as np
x = np.random.default_rng(0).standard_normal(200_000)
start, cpu = time.perf_counter(), time.process_time()
total = 0.0
for i in range(150):
    y = np.convolve(x, np.ones(31) / 31, mode="same")
    total += float(np.sort(y)[100]) + sum(v * v for v in range(40_000))
print(json.dumps({"wall_s": time.perf_counter() - start, "cpu_s": time.process_time() - cpu}))
"""


def concurrency_cost(repeats: int) -> dict:
    """CPU time of one fixed piece of work alone, and in each of two copies run at once.

    A job that runs beside another on a 2-CPU machine may take more CPU time for the same work
    than alone (shared caches and memory bandwidth, or a VM's two CPUs being one core's two
    hardware threads); the one process never runs beside anything.  The ratio bounds how close
    the workflow's CPU time on 2 cores can come to the one process's.  Best of ``repeats``.
    """
    def run(copies: int) -> float:
        procs = [subprocess.Popen([str(PYTHON), "-c", CONCURRENCY_WORK], stdout=subprocess.PIPE, text=True)
                 for _ in range(copies)]
        return statistics.fmean(json.loads(proc.communicate()[0])["cpu_s"] for proc in procs)
    alone = min(run(1) for _ in range(repeats))
    together = min(run(2) for _ in range(repeats))
    return {"alone_cpu_s": round(alone, 3), "two_at_once_cpu_s_each": round(together, 3),
            "ratio": round(together / alone, 3),
            "note": "the same work's CPU time when both CPUs are busy, over alone (numpy and Python loops)"}


def script_of_rule(rule: str) -> str:
    """The job function (gaitstats.workflow.entrypoints) a rule runs (rules per subject, study or figure share one)."""
    for prefix, script in (("render_", "render_figures"), ("process_", "process_subject"),
                           ("analyse_", "analyse_study")):
        if rule.startswith(prefix):
            return script
    return rule


def script_imports() -> dict[str, str]:
    """What each job imports before its work, by job function: its script's import, the module of
    the job functions (gaitstats.workflow.entrypoints) and the function's own import lines."""
    import ast

    path = ROOT / "src" / "gaitstats" / "workflow" / "entrypoints.py"
    tree = ast.parse(path.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            lines = [ast.unparse(n) for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom))]
            out[node.name] = "; ".join(["import gaitstats.workflow.worker", "import gaitstats.workflow.entrypoints",
                                        *lines])
    return out


def fixed_overhead(work: Path, repeats: int, opts) -> dict:
    result = {
        "python_c_pass_s": _best_process_time("pass", repeats),
        "import_gaitstats_pipeline_pandas_scipy_signal_s":
            _best_process_time("import gaitstats.workflow.steps, pandas, scipy.signal", repeats),
        "import_snakemake_script_preamble_s":
            _best_process_time("import pickle, snakemake.logging, snakemake.iocontainers", repeats),
        "script_imports_s": {name: _best_process_time(code, repeats) for name, code in script_imports().items()},
    }
    work.mkdir(parents=True, exist_ok=True)
    (work / "null.py").write_text(NULL_SCRIPT)
    (work / "null_jobs.py").write_text(NULL_JOBS)
    walls, cpus = {}, {}
    for mode, snakefile in (("process", NULL_SNAKEFILE), ("worker", NULL_WORKER_SNAKEFILE)):
        (work / "Snakefile").write_text(snakefile)
        for n in (1, 11):
            shutil.rmtree(work / "out", ignore_errors=True)
            shutil.rmtree(work / ".snakemake", ignore_errors=True)
            (work / "n.txt").write_text(str(n))
            flags = NULL_WORKER_FLAGS if mode == "worker" else ()
            run = run_snakemake(work, "--cores", "1", *flags, sample_s=opts.sample_s, timeout_s=opts.timeout_s)
            walls[mode, n], cpus[mode, n] = run["wall_s"], run["cpu_s"]
        if mode == "process":
            preambles = [json.loads(p.read_text())["preamble_s"] for p in (work / "out").glob("*.json")]
    result.update({
        "null_workflow_1_job_s": round(walls["process", 1], 3),
        "null_workflow_11_jobs_s": round(walls["process", 11], 3),
        "snakemake_cost_per_script_job_s": round((walls["process", 11] - walls["process", 1]) / 10, 3),
        "snakemake_cpu_per_script_job_s": round((cpus["process", 11] - cpus["process", 1]) / 10, 3),
        "null_script_preamble_s_median": round(statistics.median(preambles), 3),
        # the null jobs handed to a worker from run: blocks: the worker's start and imports are in the 1-job
        # run, the per-job cost is Snakemake's (thread, bookkeeping) and a fork's
        "worker": {"null_workflow_1_job_s": round(walls["worker", 1], 3),
                   "null_workflow_1_job_cpu_s": round(cpus["worker", 1], 3),
                   "null_workflow_11_jobs_s": round(walls["worker", 11], 3),
                   "cost_per_job_s": round((walls["worker", 11] - walls["worker", 1]) / 10, 3),
                   "cpu_per_job_s": round((cpus["worker", 11] - cpus["worker", 1]) / 10, 3)},
    })
    return result


# --------------------------------------------------------------------------- single process

def single_process(work: Path, raw: Path, opts, *, subject: str | None = None, copy: bool = True,
                   probe: bool = True) -> dict:
    """benchmarks/single_process.py in a fresh copy of the project with ``raw`` (made first unless
    ``copy`` is false): wall, CPU, phases, figures, and the speed probes around it (unless ``probe``
    is false: two probes at once, from two threads, would time each other)."""
    if copy:
        copy_workflow(work, raw, all_cycles=opts.quick)
    env = dict(os.environ, MPLBACKEND="Agg")
    before = speed_probe(f"before {work.name}") if probe else None
    cpu_before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run([str(PYTHON), str(ROOT / "benchmarks" / "single_process.py"),
                           *(["--subject", subject] if subject else [])],
                          cwd=work, env=env, capture_output=True, text=True, timeout=opts.timeout_s)
    wall = time.perf_counter() - start
    cpu_after = resource.getrusage(resource.RUSAGE_CHILDREN)
    speed = probed(work.name, before) if probe else {}
    if proc.returncode != 0:
        raise RuntimeError(f"single_process.py in {work} exited {proc.returncode}: {proc.stderr[-2000:]}")
    detail = json.loads(proc.stdout.splitlines()[-1])
    return {"wall_s": round(wall, 2),
            "cpu_s": round((cpu_after.ru_utime - cpu_before.ru_utime) + (cpu_after.ru_stime - cpu_before.ru_stime), 2),
            "phases": detail["phases"], "figures_s": detail["figures_s"], **speed,
            "median_figure_s": round(statistics.median(detail["figures_s"].values()), 3) if detail["figures_s"] else None}


def versus_script(base: Path, raw: Path, cold_run: dict, opts, off_run: dict | None = None) -> dict:
    """The cold workflow run against one process doing the same; the products must be byte-identical.

    ``cold_run`` is the default run (jobs in the run's worker); ``off_run``, if given, the same
    run with ``GAITSTATS_WORKER=off`` (each job in its own process), whose products must be
    byte-identical too.
    """
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from compare_results import compare

    script = single_process(base / "script", raw, opts)
    out = {"script": script}
    for name, run, folder in (("worker", cold_run, "cold_2"), ("worker_off", off_run, "cold_2_off")):
        if run is None:
            continue
        same = compare(base / folder / "results", base / "script" / "results")
        wall_ratio, cpu_ratio = run["wall_s"] / script["wall_s"], run["cpu_s"] / script["cpu_s"]
        out[name] = {
            "workflow_wall_s": round(run["wall_s"], 2), "workflow_cpu_s": round(run["cpu_s"], 2),
            "wall_over_script": round(wall_ratio, 3), "cpu_over_script": round(cpu_ratio, 3),
            "meets_goal_wall": wall_ratio <= GOALS["cold_wall_over_script"],
            "meets_goal_cpu": cpu_ratio <= GOALS["cold_cpu_over_script"],
            # the run's CPU spread perfectly over its 2 cores, with no start-up: the least wall time it could take
            "wall_bound_over_script": round(run["cpu_s"] / 2 / script["wall_s"], 3),
            "products_identical": not (same["different"] or same["only_old"] or same["only_new"]),
            "products_compared": len(same["identical"]) + len(same["different"]),
            "products_different": same["different"] + same["only_old"] + same["only_new"],
            "workflow_speed_probe_s": run.get("speed_probe_mean_s"), "script_speed_probe_s": script.get("speed_probe_mean_s")}
    main = out["worker"]
    out.update({"workflow_wall_s": main["workflow_wall_s"], "workflow_cpu_s": main["workflow_cpu_s"],
                "wall_over_script": main["wall_over_script"], "cpu_over_script": main["cpu_over_script"],
                "goal_wall": GOALS["cold_wall_over_script"], "goal_cpu": GOALS["cold_cpu_over_script"],
                "meets_goal": main["meets_goal_wall"] and main["meets_goal_cpu"],
                "products_identical": main["products_identical"]})
    return out


def more_pairs(base: Path, raw: Path, first: dict, opts, progress=print) -> dict:
    """``opts.pairs`` - 1 more (workflow cold, one process) pairs, run one after the other, and the medians.

    On a shared VM one run of each can differ by 30 % from the next for reasons that are not the
    code; the medians of interleaved pairs are the ratios to judge the goals by, and each goal
    gets a :func:`verdict` from all pairs: met or not met only when every pair agrees.  Each run
    keeps the speed probes taken around it (:func:`speed_probe`).
    """
    worker = first["worker"]
    runs = [{"workflow_wall_s": first["workflow_wall_s"], "workflow_cpu_s": first["workflow_cpu_s"],
             "script_wall_s": first["script"]["wall_s"], "script_cpu_s": first["script"]["cpu_s"],
             "workflow_speed_probe_s": worker.get("workflow_speed_probe_s"),
             "script_speed_probe_s": worker.get("script_speed_probe_s")}]
    for k in range(2, opts.pairs + 1):
        progress(f"pair {k} of {opts.pairs}: cold run and one process")
        run, _ = cold(base / f"pair_{k}", raw, 2, opts)
        script = single_process(base / f"pair_{k}_script", raw, opts)
        runs.append({"workflow_wall_s": round(run["wall_s"], 2), "workflow_cpu_s": round(run["cpu_s"], 2),
                     "script_wall_s": script["wall_s"], "script_cpu_s": script["cpu_s"],
                     "workflow_speed_probe_s": run["speed_probe_mean_s"],
                     "script_speed_probe_s": script["speed_probe_mean_s"]})
        shutil.rmtree(base / f"pair_{k}", ignore_errors=True)
        shutil.rmtree(base / f"pair_{k}_script", ignore_errors=True)
    return pair_ratios(runs)


def pair_ratios(runs: list[dict]) -> dict:
    """The ratios of (workflow, one process) pairs, their medians, and a :func:`verdict` on each goal.

    ``one_process_spread`` (slowest / fastest - 1 of the one process, the same work each time)
    is the VM's noise on this measurement.
    """
    walls = [r["workflow_wall_s"] / r["script_wall_s"] for r in runs]
    cpus = [r["workflow_cpu_s"] / r["script_cpu_s"] for r in runs]
    script = [r["script_wall_s"] for r in runs]
    return {"runs": runs, "wall_over_script": [round(x, 3) for x in walls],
            "cpu_over_script": [round(x, 3) for x in cpus],
            "median_wall_over_script": round(statistics.median(walls), 3),
            "median_cpu_over_script": round(statistics.median(cpus), 3),
            "meets_goal_wall": statistics.median(walls) <= GOALS["cold_wall_over_script"],
            "meets_goal_cpu": statistics.median(cpus) <= GOALS["cold_cpu_over_script"],
            "one_process_spread": round(max(script) / min(script) - 1, 3),
            "verdict_wall": verdict(walls, GOALS["cold_wall_over_script"]),
            "verdict_cpu": verdict(cpus, GOALS["cold_cpu_over_script"])}


def scripts_at_once(base: Path, raw: Path, versus: dict, opts) -> dict:
    """Two copies of the one process (``single_process.py``) run at the same time, each on a fresh copy.

    Their CPU time each, over the one process's alone (the median of the pairs, or the one run),
    is what the same work costs when both CPUs are busy, as they are through most of a workflow
    run on 2 cores: the workflow's CPU time on 2 cores cannot be expected below the one
    process's times this.
    """
    alone = [r["script_cpu_s"] for r in versus.get("pairs", {}).get("runs", [])] or [versus["script"]["cpu_s"]]
    for k in (1, 2):
        copy_workflow(base / f"at_once_{k}", raw, all_cycles=opts.quick)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        runs = list(pool.map(lambda k: single_process(base / f"at_once_{k}", raw, opts, copy=False, probe=False), (1, 2)))
    for k in (1, 2):
        shutil.rmtree(base / f"at_once_{k}", ignore_errors=True)
    # RUSAGE_CHILDREN is per process, so each run's CPU above includes both children: use their own walls
    each_wall = [r["wall_s"] for r in runs]
    alone_wall = statistics.median([r["script_wall_s"] for r in versus.get("pairs", {}).get("runs", [])]
                                   or [versus["script"]["wall_s"]])
    return {"alone_wall_s_median": round(alone_wall, 2), "alone_cpu_s_median": round(statistics.median(alone), 2),
            "at_once_wall_s": each_wall,
            "wall_ratio": round(statistics.fmean(each_wall) / alone_wall, 3),
            "note": "each copy is one process on one CPU, so its wall time is its CPU time: the ratio is what the same "
                    "work costs with both CPUs busy"}


def worker_bound(versus: dict, timeline: dict, cpu: dict, cores: int = 2) -> dict:
    """The least wall and CPU time a cold run with the worker can take, from measured parts, over the one process's.

    Wall: the one process's work at the cost it has with both CPUs busy (``two_at_once``),
    spread perfectly over ``cores``, plus the run's own Snakemake start-up before its first job
    and its exit after the last (``timeline``): no job overhead, no idle core, no scheduling.
    CPU: the same work at its cost alone (a run that kept both CPUs busy would pay ``wall_ratio``
    on it), plus the CPU time of the snakemake process and the rest outside the jobs (the
    worker's imports, the jobs' shells; ``cpu_breakdown``).
    """
    at_once = versus["two_at_once"]
    alone_wall, alone_cpu = at_once["alone_wall_s_median"], at_once["alone_cpu_s_median"]
    work_s = alone_wall * at_once["wall_ratio"] / cores
    fixed_s = timeline["to_first_job_s"] + timeline["after_last_job_s"]
    wall = (work_s + fixed_s) / alone_wall
    cpu_floor = (alone_cpu + cpu["snakemake_process_s"] + cpu["other_s"]) / alone_cpu
    return {"work_on_both_cpus_s": round(work_s, 2), "snakemake_start_and_exit_s": round(fixed_s, 2),
            # not in the floor: after Snakemake's start, the first job waited this long for the worker's imports
            # (the one process pays its imports too, in its work)
            "first_job_waited_s": timeline.get("first_job_waited_s"),
            "wall_floor_over_script": round(wall, 3), "goal_wall": GOALS["cold_wall_over_script"],
            "goal_wall_reachable": wall <= GOALS["cold_wall_over_script"],
            "cpu_floor_over_script": round(cpu_floor, 3), "goal_cpu": GOALS["cold_cpu_over_script"],
            "goal_cpu_reachable": cpu_floor <= GOALS["cold_cpu_over_script"]}


def script_bound(versus: dict, overhead: dict, jobs: int, cores: int = 2) -> dict:
    """What the per-job fixed cost alone allows: the ratios a workflow of ``jobs`` jobs cannot beat.

    Each job pays at least the measured floor (a Python start with its script's import lines,
    Snakemake's own cost per script job and the script preamble) on top of the science, which
    the single process pays once.  CPU floor = script CPU + jobs x floor; wall floor = that
    spread perfectly over ``cores``, plus Snakemake's start-up (the null workflow's 1-job run).
    """
    imports = statistics.fmean(overhead["script_imports_s"].values())
    floor = imports + overhead["snakemake_cost_per_script_job_s"] + overhead["null_script_preamble_s_median"]
    script = versus["script"]
    cpu = script["cpu_s"] + jobs * floor
    wall = cpu / cores + overhead["null_workflow_1_job_s"]
    return {"jobs": jobs, "per_job_floor_s": round(floor, 3),
            "cpu_floor_over_script": round(cpu / script["cpu_s"], 3),
            "wall_floor_over_script": round(wall / script["wall_s"], 3),
            "goals_reachable_with_this_job_structure": cpu / script["cpu_s"] <= GOALS["cold_cpu_over_script"]
            and wall / script["wall_s"] <= GOALS["cold_wall_over_script"],
            "note": "measured floors; the science itself is assumed to parallelise perfectly"}


# --------------------------------------------------------------------------- incremental

def add_subject(raw: Path, source: str, new_id: str) -> None:
    shutil.copytree(raw / source, raw / new_id)
    manifest = raw / new_id / "subject.yaml"
    text = manifest.read_text()
    manifest.write_text(re.sub(rf"(?m)^id: {re.escape(source)}$", f"id: {new_id}", text, count=1))


def incremental(work: Path, cold_run: dict, opts, cold_wall_s: float | None = None) -> dict:
    """Add one brace subject and re-run, ``opts.pairs`` times; the median wall time over ``cold_wall_s``.

    ``cold_wall_s`` is the median of the cold runs (the pairs), else the first cold run's.  Each
    goal also gets a :func:`verdict` from every timed run.
    """
    raw = work / "raw"
    brace = sorted(p.parent.name for p in raw.glob("*/subject.yaml")
                   if "study: brace" in p.read_text())
    source, new_id = brace[0], "BR99"
    add_subject(raw, source, new_id)
    before = speed_probe("before incremental")
    run = run_snakemake(work, "--cores", "2", sample_s=opts.sample_s, timeout_s=opts.timeout_s)
    run.update(probed("incremental", before))
    # a study's figures are drawn in its job (analyse_brace); render_brace_figures is the job of older trees
    allowed = {f"process_{new_id}", "analyse_brace", "render_brace_figures", "evaluate_findings", "write_provenance",
               "all"}
    ran = [job["rule"] for job in run["log"]]
    unexpected = [rule for rule in ran if rule not in allowed]
    summary = summarise(run)
    walls, probes = [run["wall_s"]], [run["speed_probe_mean_s"]]
    for _ in range(1, opts.pairs):   # again: the subject removed (its study re-run, not timed), then added and timed
        shutil.rmtree(raw / new_id)
        run_snakemake(work, "--cores", "2", sample_s=opts.sample_s, timeout_s=opts.timeout_s)
        add_subject(raw, source, new_id)
        before = speed_probe("before incremental")
        run = run_snakemake(work, "--cores", "2", sample_s=opts.sample_s, timeout_s=opts.timeout_s)
        run.update(probed("incremental", before))
        walls.append(run["wall_s"])
        probes.append(run["speed_probe_mean_s"])
    wall = statistics.median(walls)
    # the last timed run's chain of jobs, each needing the one before: the subject's job, its study's job, then
    # the findings beside the provenance; CPU-s of each from its resource record
    records = work / "results" / "benchmarks"

    def job_field(kind: str, name: str, field: str) -> float:   # 0 for a job that did not run (or wrote no record)
        path = records / kind / f"{name}.tsv"
        if not path.exists() or path.stat().st_mtime < run["launched_epoch_s"]:
            return 0.0
        return record_number(job_record(path), field)
    links = {"process_subject": ("process_subject", new_id), "analyse_study": ("analyse_study", "brace"),
             "evaluate_findings": ("evaluate_findings", "findings"), "write_provenance": ("write_provenance", "provenance")}
    chain = {link: job_field(*job, "cpu_time") for link, job in links.items()}
    waits = {link: job_field(*job, "wait_s") for link, job in links.items()}
    chain_cpu_s = chain["process_subject"] + chain["analyse_study"] + max(chain["evaluate_findings"],
                                                                          chain["write_provenance"])
    waited = {link: waits[link] + chain[link] for link in links}   # each link from its start, its wait included
    chain_waited_s = waited["process_subject"] + waited["analyse_study"] + max(waited["evaluate_findings"],
                                                                               waited["write_provenance"])
    cold_wall = cold_wall_s or cold_run["wall_s"]
    ratio = wall / cold_wall
    alone = single_process(work.parent / "subject_script", raw, opts, subject=new_id)
    bound = (GOALS["incremental_over_subject_script_factor"] * alone["wall_s"]
             + GOALS["incremental_over_subject_script_plus_s"])
    # the least such a re-run can cost with Snakemake's start and exit as they were (the last timed run's
    # timeline): its start to the first job, the chain of jobs at their CPU time (no wait for the worker, no
    # gap between jobs), its exit after the last job
    line = timeline(work, run, 2)
    floor = line["to_first_job_s"] + chain_cpu_s + line["after_last_job_s"] if line else math.nan
    # the same with the chain's measured waits for its forks (the worker's imports when the first job came)
    floor_waits = line["to_first_job_s"] + chain_waited_s + line["after_last_job_s"] if line else math.nan
    # judged on every timed run, as on their median: met or not only when they all agree
    speed = {"speed_probe_s": probes, "verdict": verdict([w / cold_wall for w in walls], GOALS["incremental_over_cold"]),
             "verdict_vs_subject": verdict(walls, bound)}
    return {**speed, "added": f"{new_id} (copy of {source}, id edited in subject.yaml)", "wall_s": round(wall, 2),
            "runs_wall_s": [round(w, 2) for w in walls], "of_cold_wall_s": round(cold_wall, 2),
            "subject_single_process_wall_s": alone["wall_s"],
            "floor_s": round(floor, 2), "floor_over_cold": round(floor / cold_wall, 3),
            "floor_with_waits_s": round(floor_waits, 2),
            "floor_with_waits_over_cold": round(floor_waits / cold_wall, 3),
            "chain_cpu_s": {k: round(v, 2) for k, v in chain.items()},
            "chain_wait_s": {k: round(v, 2) for k, v in waits.items()}, "timeline": line,
            "goal_vs_subject_s": round(bound, 2), "meets_goal_vs_subject": wall <= bound,
            "cpu_s": round(run["cpu_s"], 2), "jobs_ran": ran, "unexpected_jobs": unexpected,
            "over_cold": round(ratio, 3), "goal": GOALS["incremental_over_cold"],
            "meets_goal": ratio <= GOALS["incremental_over_cold"] and not unexpected,
            "per_rule_from_log": summary["per_rule_from_log"],
            "load_average_1min_before_after": summary["load_average_1min_before_after"]}


# --------------------------------------------------------------------------- main

def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="tiny data (tests/data/raw), scaling 3/6/12")
    parser.add_argument("--out", type=Path, help="also write the JSON here")
    parser.add_argument("--scaling", type=int, nargs="*", help="participant counts (default 10 30 100; quick 3 6 12)")
    parser.add_argument("--skip", nargs="*", default=[], choices=["cold", "worker-off", "script", "incremental", "cores", "scaling", "kantz"],
                        help="sections to leave out (script, incremental and cores need cold)")
    parser.add_argument("--work", type=Path, help="folder for the run copies (default: a new temporary folder)")
    parser.add_argument("--keep", action="store_true", help="keep the work folder")
    parser.add_argument("--sample-s", type=float, default=0.05, help="process sampling interval, s")
    parser.add_argument("--timeout-s", type=float, default=3600, help="per snakemake run")
    parser.add_argument("--repeats", type=int, default=3, help="repeats of the small timings (floor, imports)")
    parser.add_argument("--pairs", type=int, default=1,
                        help="(cold run, one process) pairs for the ratios against the one process, and as many "
                             "incremental runs; medians reported")
    parser.add_argument("--_floor", nargs=3, help=argparse.SUPPRESS)
    opts = parser.parse_args()
    if opts._floor:
        floor_main(*opts._floor)
        return

    raw = TINY_RAW if opts.quick else DEMO_RAW
    sizes = opts.scaling if opts.scaling is not None else ([3, 6, 12] if opts.quick else [10, 30, 100])
    if opts.work and opts.work.is_dir() and any(opts.work.iterdir()):
        parser.error(f"--work {opts.work}: expected an empty or new folder, found one with files in it "
                     "(the copies of an earlier run?); give another, or remove it")
    base = opts.work or Path(tempfile.mkdtemp(prefix="gaitstats_bench_"))
    base.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    doc: dict = {"benchmark": "gaitstats workflow", "quick": opts.quick, "raw": str(raw.relative_to(ROOT)),
                 "machine": machine_info(), "goals": GOALS, "work": str(base)}

    def progress(msg: str) -> None:
        print(f"[{time.perf_counter() - started:7.1f} s] {msg}", file=sys.stderr, flush=True)

    try:
        progress("fixed per-job overhead")
        doc["per_job_overhead"] = fixed_overhead(base / "null", opts.repeats, opts)
        progress("the cost of running two at once")
        doc["concurrency_cost"] = concurrency_cost(opts.repeats)
        if "cold" not in opts.skip:
            progress("input floor")
            config = base / "config.yaml"
            cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
            config.write_text(yaml.safe_dump(cfg, sort_keys=False))
            floor = input_floor(raw, config, opts.repeats)
            progress("cold run, --cores 2")
            cold_run, cold_summary = cold(base / "cold_2", raw, 2, opts)
            off_run = None
            if "worker-off" not in opts.skip:
                progress("cold run, --cores 2, GAITSTATS_WORKER=off (each job in its own process)")
                off_run, off_summary = cold(base / "cold_2_off", raw, 2, opts, env={"GAITSTATS_WORKER": "off"})
            fl = floor["readers"]["process_wall_s_best"]
            doc["cold"] = {
                "input_floor": floor, "run": cold_summary,
                "over_floor_readers": round(cold_run["wall_s"] / fl, 2),
                "over_floor_plain": round(cold_run["wall_s"] / floor["plain"]["process_wall_s_best"], 2),
                "cpu_s_over_floor_readers": round(cold_run["cpu_s"] / fl, 2),
                "goal": GOALS["cold_over_floor"],
                "meets_goal": cold_run["wall_s"] / fl <= GOALS["cold_over_floor"],
            }
            if off_run is not None:
                doc["cold"]["run_worker_off"] = off_summary
            ov = doc["per_job_overhead"]
            per_script = ov["script_imports_s"]
            script_of = [script_of_rule(j["rule"]) for j in cold_run["log"] if j["rule"] != "all"]
            imports = sum(per_script.get(name, 0.0) for name in script_of)
            scheduling = len(script_of) * ov["snakemake_cost_per_script_job_s"]
            doc["cold"]["fixed_overhead_estimate"] = {
                "jobs": len(script_of),
                "snakemake_per_job_s": ov["snakemake_cost_per_script_job_s"],
                "sum_script_import_lines_s": round(imports, 1),
                "sum_snakemake_per_job_s": round(scheduling, 1),
                "share_of_cpu_time": round((imports + scheduling) / max(cold_run["cpu_s"], 1e-9), 2),
                "note": "lower bound: lazy imports inside the functions (scipy.signal in filter_trial, "
                        "ezc3d, matplotlib) come on top",
            }
            if "script" not in opts.skip:
                progress("the same analysis in one process (single_process.py)")
                doc["versus_script"] = versus_script(base, raw, cold_run, opts, off_run)
                # the floor of one process per job (GAITSTATS_WORKER=off), as measured before the worker
                doc["versus_script"]["bound_worker_off"] = script_bound(doc["versus_script"], doc["per_job_overhead"],
                                                                        len(script_of))
                doc["versus_script"]["pairs"] = more_pairs(base, raw, doc["versus_script"], opts, progress)
                progress("the one process twice at once")
                doc["versus_script"]["two_at_once"] = scripts_at_once(base, raw, doc["versus_script"], opts)
                doc["versus_script"]["bound_worker"] = worker_bound(doc["versus_script"], cold_summary["timeline"],
                                                                    cold_summary["cpu_breakdown"])
            if "incremental" not in opts.skip:
                progress("incremental run")
                pairs = doc.get("versus_script", {}).get("pairs")
                cold_wall = statistics.median(r["workflow_wall_s"] for r in pairs["runs"]) if pairs else None
                doc["incremental"] = incremental(base / "cold_2", cold_run, opts, cold_wall)
            if "cores" not in opts.skip:
                progress("cold run, --cores 1")
                one_run, one_summary = cold(base / "cold_1", raw, 1, opts)
                speedup = one_run["wall_s"] / cold_run["wall_s"]
                doc["cores"] = {"cores_1": {k: one_summary[k] for k in ("wall_s", "cpu_s", "cpu_utilisation_of_cores",
                                                                         "load_average_1min_before_after")},
                                "cores_2": {k: cold_summary[k] for k in ("wall_s", "cpu_s", "cpu_utilisation_of_cores",
                                                                         "load_average_1min_before_after")},
                                "speedup": round(speedup, 2), "goal": GOALS["cores_speedup"],
                                "meets_goal": speedup >= GOALS["cores_speedup"]}
                bound = doc.get("versus_script", {}).get("bound_worker")
                if bound:   # the 2-core run cannot be faster than its floor (worker_bound)
                    best = bound["work_on_both_cpus_s"] + bound["snakemake_start_and_exit_s"]
                    doc["cores"]["speedup_bound"] = round(one_run["wall_s"] / best, 2)
        if "scaling" not in opts.skip and sizes:
            cases = []
            for n in sizes:
                progress(f"scaling: {n} brace participants")
                folder = brace_raw(base / f"brace_raw_{n}", n)
                run, summary = cold(base / f"brace_{n}", folder, 2, opts)
                cases.append({"participants": n, "trials": 4 * n, **{k: summary[k] for k in (
                    "wall_s", "cpu_s", "jobs", "cpu_utilisation_of_cores", "max_job_peak_rss_mb",
                    "snakemake_process_peak_rss_mb", "load_average_1min_before_after")},
                    "wall_s_per_participant": round(run["wall_s"] / n, 2),
                    "per_script_sampled": summary["per_script_sampled"]})
                shutil.rmtree(base / f"brace_{n}" / "raw", ignore_errors=True)
            lo, hi = cases[0], cases[-1]
            growth = hi["wall_s"] / lo["wall_s"]
            rss_growth = hi["max_job_peak_rss_mb"] / lo["max_job_peak_rss_mb"]
            doc["scaling"] = {
                "cases": cases,
                "wall_ratio_largest_over_smallest": round(growth, 2),
                "cpu_ratio_largest_over_smallest": round(hi["cpu_s"] / lo["cpu_s"], 2),
                "participant_ratio": hi["participants"] / lo["participants"],
                "meets_goal_linear": growth <= hi["participants"] / lo["participants"],
                "job_peak_rss_ratio_largest_over_smallest": round(rss_growth, 2),
                "meets_goal_flat_memory": rss_growth <= GOALS["job_peak_rss_growth"],
            }
        if "kantz" not in opts.skip:
            progress("kantz kernel")
            args = ["--sizes", "1000", "10000", "--repeats", "2"] if opts.quick else []
            proc = subprocess.run([str(PYTHON), str(ROOT / "benchmarks" / "bench_kantz.py"), *args],
                                  capture_output=True, text=True, check=True, cwd=ROOT)
            doc["kantz"] = json.loads(proc.stdout)
    finally:
        doc["machine"]["load_average_at_end"] = os.getloadavg()
        doc["noise"] = noise_summary()
        doc["benchmark_wall_s"] = round(time.perf_counter() - started, 1)
        if not (opts.keep or opts.work):
            shutil.rmtree(base, ignore_errors=True)
        text = json.dumps(doc, indent=1, default=str)
        if opts.out:
            opts.out.write_text(text + "\n")
        print(text)


if __name__ == "__main__":
    main()
