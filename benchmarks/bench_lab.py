"""Speed in a lab's terms: a simulated lab-sized study through the whole workflow (issue #30).

Run from the project root, in the project's environment::

    .venv/bin/python benchmarks/bench_lab.py                      # 20 subjects x 8 trials of 60 s (~25 min)
    .venv/bin/python benchmarks/bench_lab.py --subjects 5 --sizes 2 5 --seconds 20 --no-demo   # a few minutes

The study is the ``slopes`` study of ``config/config.yaml`` (thesis ch. 4), as a lab with
prosthesis users would record it: each subject walks 8 trials of ``--seconds`` (60 s) on a
dual-belt treadmill, with markers at 100 Hz and the two belts' force plates at 1000 Hz in
one C3D per trial, and, with the powered prosthesis (AMPRO II), its controller's log at
200 Hz.  Subjects (:func:`lab_trials`): ``AMP01`` is the thesis's amputee (AMPRO II and her
microprocessor knee at -5, 0, +5 deg and 0.54 m/s, both also level at 0.72 m/s), ``AB02``
the thesis's able-bodied subject with AMPRO II on an L-shape simulator (8 slopes from -10
to +10 deg), and ``AMP03``... more amputees with the amputee's protocol at speeds of their
own.  The slope study's figures each draw one subject and stop the run when several
subjects fit their selection (``gaitstats.figures._curves.one_subject``), so only AMP01
walks at the thesis's speeds and only AB02 has no microprocessor-knee trials.  The files are
written by the package's simulator (:func:`gaitstats.simulate.simulate_dataset` with these
trials in place of a preset's) into a temporary folder, never into ``raw/``; each
Snakemake run has a folder of its own with a copy of ``config/config.yaml`` whose
``raw_dir`` points at the simulated study (trials shorter than the study's 10 cycles: all
usable cycles).

What is measured, on this machine (goals in brackets, each with its verdict):

1. ``cold``: wall time of ``snakemake --cores 1`` and ``--cores 2`` on a fresh folder.
2. ``overhead``: the workflow's time over its jobs' own time, per run:
   ``wall - sum(s) / cores``, as a fraction of the wall [<= 0.25].  ``s`` is the wall time
   Snakemake's ``benchmark:`` directive records for each job (the job's process from start to
   exit: interpreter, imports, reading, science, writing).  Not ``cpu_time``: Snakemake
   samples it (every 0.5 s for the first 15 s of a job, then every 30 s), so it misses the
   end of every job and up to 30 s of a long one; both are in the JSON.
3. ``science``: each trial's science against its floor.  Floor: in one Python process (its
   imports not counted), the ``ezc3d.c3d`` read of the trial's C3D plus a ``pandas.read_csv``
   of its controller log, and one ``scipy.signal.sosfiltfilt`` (2nd-order Butterworth at the
   config's cut-offs, as ``gaitstats.signals.filtering.butterworth_lowpass``) of every raw
   channel the pipeline filters (:data:`FLOOR_CHANNELS`; the number of filtered columns of
   the run's own ``results/filtered`` tables is checked against it).  Science: a subject
   job's ``s`` over its trials.  Per trial kind, median over the subjects [<= 3 x floor].
4. ``add_subject``: after the cold ``--cores 2`` run, one more subject (simulated with the
   study) is added and the workflow re-run: that run's wall against the new subject's own
   job (its ``s``) [<= job + 3 s].
5. ``memory``: ``max_rss`` (Snakemake's benchmark files) of each kind of job at two study
   sizes (``--sizes``, default 5 and 20 subjects), cold at ``--cores 2`` [flat: the larger
   study's at most 1.25 x the smaller's, for every kind].  Sampled like ``cpu_time``: a peak
   between two samples is missed.
6. ``demo``: the repository's ``raw/`` with its ``config/config.yaml``, cold at ``--cores 2``
   (one line, no goal).

The machine's load (1-minute load average before and after each run, and ``uptime``) is in
the JSON: the machine may be shared, and a loaded machine stretches every wall time.
Writes ``benchmarks/results/<date>-lab.json`` (or ``--out``) and prints it.
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PYTHON = Path(sys.executable)
SNAKEMAKE = PYTHON.with_name("snakemake")
STUDY = "slopes"
GOALS = {"overhead_fraction": 0.25, "science_over_floor": 3.0, "add_subject_plus_s": 3.0, "memory_growth": 1.25}

#: Raw channels behind the columns the pipeline filters (``results/filtered``), per source:
#: the C3D plates (each belt's vertical and horizontal force: the GRF table's vertical and
#: anterior-posterior force of each foot, 1000 Hz), the controller log's joint angle,
#: velocity and torque (200 Hz), and the model outputs of a C3D without a controller log
#: (ankle and knee angle, moment and power, 100 Hz, side prefix L or R; the pipeline also
#: filters each angle's velocity, which the floor filters as the angle's ``numpy.gradient``).
FLOOR_CHANNELS = {
    "plates": ("Force.Fz1", "Force.Fx1", "Force.Fz2", "Force.Fx2"),
    "controller_log": tuple(f"{j}_{q}" for j in ("ankle", "knee") for q in ("angle_rad", "velocity_rad_s", "torque_Nm")),
    "model_outputs": tuple(f"{j}{kind}" for j in ("Ankle", "Knee") for kind in ("Angles", "Moment", "Power")),
}
#: Job kinds (the folders of results/benchmarks/).
KINDS = ("process_subject", "analyse_study", "render_figures", "derive_impedance", "write_provenance",
         "evaluate_findings")


# --------------------------------------------------------------------------- the study

def _speeds(index: int) -> tuple[float, float]:
    """Self-selected and fast speed of subject ``index`` (1-based), m/s: the thesis's for the first two."""
    if index == 1:
        return 0.54, 0.72   # the thesis's amputee (AMP01 of the demo)
    if index == 2:
        return 0.62, 0.82   # the thesis's able-bodied subject (AB02 of the demo)
    slow = round(0.58 + 0.01 * ((7 * index) % 17), 2)   # 0.58-0.74 m/s, never 0.54
    return slow, round(slow + 0.2, 2)


def lab_subjects(n: int) -> list:
    """``n`` subjects: AMP01 and AB02 as in the demo (the subjects the thesis's findings name), then amputees."""
    from gaitstats.simulate.spec import Subject

    out = [Subject("AMP01", "F", 1.64, 66.0, "transfemoral amputee", "right",
                   notes="Simulated for benchmarks/bench_lab.py: the thesis's amputee (AMPRO II, own microprocessor knee)."),
           Subject("AB02", "F", 1.64, 50.0, "able-bodied", "left",
                   notes="Simulated for benchmarks/bench_lab.py: able-bodied, AMPRO II on an L-shape simulator.")]
    for k in range(3, n + 1):
        height = round(1.58 + 0.02 * ((5 * k) % 15), 2)            # 1.58-1.86 m
        bmi = 21.0 + (3 * k) % 7                                    # 21-27 kg/m^2
        out.append(Subject(f"AMP{k:02d}", "MF"[k % 2], height, round(bmi * height**2, 1), "transfemoral amputee",
                           "right" if k % 3 else "left",
                           notes="Simulated for benchmarks/bench_lab.py: transfemoral amputee (AMPRO II, own microprocessor knee)."))
    return out[:n]


def _cycles_for(subject, speed_m_s: float, scheme: str, seconds: float) -> int:
    """Analysed cycles that make a capture of about ``seconds``: a 3-cycle pilot gives the stride time."""
    import numpy as np

    from gaitstats.simulate.spec import TrialSpec
    from gaitstats.simulate.trial import simulate_trial

    pilot = TrialSpec(subject, "pilot", STUDY, {}, scheme, speed_m_s, 3, ("c3d",))
    stride_s = simulate_trial(pilot, rng=np.random.default_rng(0)).truth["stride_time_mean_s"]
    return max(6, int((seconds - 0.9) / stride_s))   # the capture adds 0.3-0.6 s before and after


def _trial_id(prefix: str, slope_deg: float) -> str:
    """``ampro_m05``, ``slope_p10``, ``slope_m02_5``: the demo's names, with a decimal where there is one."""
    text = f"{abs(slope_deg):04.1f}".replace(".", "_").removesuffix("_0")
    return f"{prefix}_{'m' if slope_deg < 0 else 'p'}{text}"


def lab_trials(subjects, seconds: float) -> list:
    """The 8 trials of each subject (``TrialSpec``), in subject order.

    Amputees: AMPRO II and the microprocessor knee at -5, 0, +5 deg at their speed, and both
    level at a faster one; the able-bodied subject: AMPRO II at 8 slopes from -10 to +10 deg.
    Trial ids are the demo's for AMP01 and AB02 and start with the subject's id for the
    others: the findings group some checks by trial id alone (``f4_8.cycles``: ``per: trial``).
    """
    from gaitstats.simulate.spec import TrialSpec

    specs = []
    for index, subject in enumerate(subjects, start=1):
        slow, fast = _speeds(index)
        if subject.group == "able-bodied":
            plan = [("AMPRO II", s, slow, "slope") for s in (-10.0, -7.5, -5.0, -2.5, 0.0, 2.5, 5.0, 10.0)]
        else:
            plan = [(d, s, slow, p) for d, p in (("AMPRO II", "ampro"), ("microprocessor knee", "mpk"))
                    for s in (-5.0, 0.0, 5.0)]
            plan.append(("AMPRO II", 0.0, fast, "ampro"))
            # the 8th: the thesis's amputee (her findings name each of her 7 trials) once more level
            # with AMPRO II at a speed between her two; the others with their own knee at the fast one
            plan.append(("AMPRO II", 0.0, round((slow + fast) / 2, 2), "ampro") if index == 1
                        else ("microprocessor knee", 0.0, fast, "mpk"))
        own = "" if index <= 2 else f"{subject.id.lower()}_"
        for device, slope, speed, prefix in plan:
            powered = device == "AMPRO II"
            scheme = "slope" if powered else "passive"
            tid = own + _trial_id(prefix, slope) + {slow: "", fast: "_fast"}.get(speed, "_mid")
            specs.append(TrialSpec(subject, tid, STUDY, {"device": device, "slope_deg": slope, "speed_m_s": speed},
                                   scheme, speed, _cycles_for(subject, speed, scheme, seconds),
                                   ("controller_log", "c3d") if powered else ("c3d",), slope_deg=slope))
    return specs


def write_study(raw: Path, n_subjects: int, seconds: float, seed: int = 20240601) -> dict:
    """Simulate the study into ``raw`` (its truth beside it); returns {subject: [trial ids]}.

    The files, manifests and seeds are the simulator's own
    (:func:`gaitstats.simulate.simulate_dataset` with :func:`lab_trials` as its trials); the
    two brace participants it also writes are removed (they are another study).
    """
    import gaitstats.simulate as simulate

    written = simulate.simulate_dataset(raw, raw.parent / f"{raw.name}_truth", seed=seed, preset="tiny",
                                        trials=lab_trials(lab_subjects(n_subjects), seconds))
    for sid in [s for s, trials in written.items() if not trials]:
        shutil.rmtree(raw / sid)
        del written[sid]
    return written


# --------------------------------------------------------------------------- runs

def _link_tree(source: Path, dest: Path) -> None:
    """``dest`` as a copy of ``source`` made of hard links (the raw files are only read), else copies."""
    try:
        shutil.copytree(source, dest, copy_function=os.link)
    except OSError:
        shutil.rmtree(dest, ignore_errors=True)
        shutil.copytree(source, dest)


def work_folder(dest: Path, raw: Path, *, all_cycles: bool = False, impedance: bool = True) -> Path:
    """A user's clone in ``dest`` (as tests/conftest.copy_workflow): the workflow, ``raw`` as raw/, the config.

    ``all_cycles``: the slope study uses all usable cycles (for trials shorter than its 10);
    ``impedance=False``: no impedance fits (config ``impedance.reference: null``).
    """
    dest.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    for folder in ("workflow", "profiles", "config"):
        if (ROOT / folder).exists():
            shutil.copytree(ROOT / folder, dest / folder, symlinks=True, ignore=ignore)
    shutil.copytree(ROOT / "src" / "gaitstats" / "schemas", dest / "src" / "gaitstats" / "schemas")
    _link_tree(raw, dest / "raw")
    if all_cycles or not impedance:
        config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
        if all_cycles:
            config["studies"][STUDY]["cycles"] = {"first": 0, "count": None}
        if not impedance:
            config["impedance"]["reference"] = None
        (dest / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    return dest


def _env() -> dict:
    """The environment of every process the benchmark starts: this tree's ``src`` first, no display."""
    path = os.pathsep.join(p for p in (str(ROOT / "src"), os.environ.get("PYTHONPATH")) if p)
    return dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=path,
                PATH=f"{PYTHON.parent}{os.pathsep}{os.environ.get('PATH', '')}")


def run_snakemake(work: Path, cores: int, *, timeout_s: float = 7200) -> dict:
    """One ``snakemake --cores N`` in ``work``: wall time, the load around it, the jobs that ran."""
    load_before = os.getloadavg()
    out_path = work / f"snakemake-{int(time.time() * 1000)}.out"
    start = time.perf_counter()
    with open(out_path, "w") as out:
        proc = subprocess.run([str(SNAKEMAKE), "--cores", str(cores)], cwd=work, env=_env(), stdout=out,
                              stderr=subprocess.STDOUT, timeout=timeout_s)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        lines = [line[:300] for line in out_path.read_text().splitlines()]
        tail = "\n".join([line for line in lines if line.startswith(("gaitstats", "Error", "RuleException"))]
                         or lines[-20:])
        raise RuntimeError(f"snakemake --cores {cores} in {work} exited {proc.returncode}:\n{tail}")
    return {"cores": cores, "wall_s": round(wall, 3), "load_average_before": [round(x, 2) for x in load_before],
            "load_average_after": [round(x, 2) for x in os.getloadavg()], "output": str(out_path)}


def _stat_busy_s() -> float:
    """CPU seconds every CPU of the machine has been busy since boot (/proc/stat; 0 where there is none)."""
    try:
        fields = [int(x) for x in Path("/proc/stat").read_text().splitlines()[0].split()[1:]]
    except (OSError, ValueError, IndexError):
        return 0.0
    idle = fields[3] + (fields[4] if len(fields) > 4 else 0)   # idle + iowait
    return (sum(fields[:8]) - idle) / os.sysconf("SC_CLK_TCK")   # user..steal, not guest (counted in user)


def timed_run(work: Path, cores: int) -> dict:
    """:func:`run_snakemake` and the CPU of everything else on the machine meanwhile (``others_cores``)."""
    import resource

    busy, ours = _stat_busy_s(), resource.getrusage(resource.RUSAGE_CHILDREN)
    run = run_snakemake(work, cores)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    ours_s = (after.ru_utime - ours.ru_utime) + (after.ru_stime - ours.ru_stime)
    run["cpu_s"] = round(ours_s, 2)
    if busy:
        run["others_cores"] = round(max(0.0, _stat_busy_s() - busy - ours_s) / run["wall_s"], 2)
    run["records"] = job_records(work)
    return run


# --------------------------------------------------------------------------- Snakemake's benchmark files

def _number(text: str) -> float | None:
    try:
        return float(text)
    except (TypeError, ValueError):
        return None   # NA: Snakemake collected nothing (a job shorter than its first sample)


def job_records(work: Path) -> dict:
    """``{kind: {name: {column: value}}}`` from ``results/benchmarks/<kind>/<name>.tsv`` of a run.

    Snakemake writes one row per repeat of a job (``--benchmark-repeats``); the first is kept.
    Numbers are floats (None for NA); ``h:m:s`` is dropped.
    """
    out: dict = {}
    for path in sorted((work / "results" / "benchmarks").glob("*/*.tsv")):
        with open(path, newline="") as f:
            row = next(csv.DictReader(f, delimiter="\t"))
        out.setdefault(path.parent.name, {})[path.stem] = {k: _number(v) for k, v in row.items() if k != "h:m:s"}
    return out


def overhead(wall_s: float, records: dict, cores: int) -> dict:
    """The workflow's time over its jobs' own: ``wall - sum(s) / cores``, and its fraction of the wall.

    ``sum(s) / cores`` is the wall time the jobs would take if they filled every core from the
    first second to the last with nothing between them; the rest of the wall is the
    workflow's: Snakemake's start-up, DAG and scheduling, waits for a job to start, and a core
    left idle while the last jobs wait for the ones they need.  ``cpu_time`` (sampled by
    Snakemake) is summed beside it for comparison.
    """
    jobs = [r for kind in records.values() for r in kind.values()]
    total_s = sum(r["s"] for r in jobs)
    ideal_s = total_s / cores
    cpu = [r.get("cpu_time") for r in jobs]
    return {"jobs": len(jobs), "sum_job_s": round(total_s, 3), "ideal_wall_s": round(ideal_s, 3),
            "overhead_s": round(wall_s - ideal_s, 3), "fraction": round((wall_s - ideal_s) / wall_s, 4),
            "sum_job_cpu_time_s": round(sum(c for c in cpu if c is not None), 3),
            "jobs_without_cpu_time": sum(c is None for c in cpu)}


def peak_memory(records: dict) -> dict:
    """Largest ``max_rss`` (MB) of each kind of job, and which job it was."""
    out = {}
    for kind, jobs in records.items():
        name, rss = max(((n, r["max_rss"]) for n, r in jobs.items() if r.get("max_rss") is not None),
                        key=lambda item: item[1], default=(None, None))
        out[kind] = {"max_rss_mb": rss, "job": name, "jobs": len(jobs)}
    return out


# --------------------------------------------------------------------------- the floor

def _gz_read(path: Path):
    import pandas as pd

    return pd.read_csv(path)


def _c3d_channels(path: Path, with_model_outputs: bool) -> list[tuple[object, float, str]]:
    """Read a C3D with ezc3d; the plate channels (and model outputs) the pipeline filters: (values, rate, kind)."""
    import ezc3d
    import numpy as np

    c3d = ezc3d.c3d(str(path))
    analog_rate = float(c3d["header"]["analogs"]["frame_rate"])
    labels = c3d["parameters"]["ANALOG"]["LABELS"]["value"]
    analogs = c3d["data"]["analogs"][0]
    out = [(analogs[labels.index(name)], analog_rate, "grf") for name in FLOOR_CHANNELS["plates"]]
    if with_model_outputs:
        point_rate = float(c3d["header"]["points"]["frame_rate"])
        points = c3d["data"]["points"]
        labels = c3d["parameters"]["POINT"]["LABELS"]["value"]
        for name in FLOOR_CHANNELS["model_outputs"]:
            index = next(i for i, label in enumerate(labels) if label[1:] == name)
            values = points[0, index]
            kind = "kinematics" if name.endswith("Angles") else "kinetics"
            out.append((values, point_rate, kind))
            if kind == "kinematics":
                out.append((np.gradient(values), point_rate, kind))
    return out


def floor_trial(files: dict, config: dict) -> int:
    """Read one trial's files and filter every channel the pipeline filters, once; returns the channels filtered."""
    from scipy import signal

    channels = []
    if "c3d" in files:
        channels += _c3d_channels(files["c3d"], with_model_outputs="controller_log" not in files)
    if "controller_log" in files:
        log = _gz_read(files["controller_log"])
        channels += [(log[name].to_numpy(dtype=float), config["controller_log"]["rate_hz"],
                      "kinetics" if name.endswith("_Nm") else "kinematics") for name in FLOOR_CHANNELS["controller_log"]]
    for values, rate, kind in channels:
        spec = config["filter"][kind]
        sos = signal.butter(spec["order"], spec["cutoff_hz"], fs=rate, output="sos")
        signal.sosfiltfilt(sos, values)
    return len(channels)


def floor_main(raw: str, config_path: str, repeats: int) -> None:
    """``--floor``: in this process, each trial of ``raw`` read and filtered ``repeats`` times; prints JSON.

    The first trial is read once untimed first, so that no trial carries the process's lazy
    imports and first-touch costs.
    """
    t0 = time.perf_counter()
    import ezc3d  # noqa: F401 - the imports are timed on their own
    import pandas  # noqa: F401
    from scipy import signal  # noqa: F401

    imports_s = time.perf_counter() - t0
    config = yaml.safe_load(Path(config_path).read_text())
    trials = {}
    for manifest in sorted(Path(raw).glob("*/subject.yaml")):
        subject = yaml.safe_load(manifest.read_text())
        for trial in subject["trials"]:
            trials[f"{subject['id']}/{trial['id']}"] = {k: manifest.parent / v for k, v in trial["files"].items()}
    first = next(iter(trials.values()))
    floor_trial(first, config)
    out = {}
    for key, files in trials.items():
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            n = floor_trial(files, config)
            times.append(time.perf_counter() - start)
        out[key] = {"s": round(statistics.median(times), 4), "channels": n, "files": sorted(files)}
    print(json.dumps({"imports_s": round(imports_s, 3), "repeats": repeats, "trials": out}))


def input_floor(raw: Path, config: Path, repeats: int) -> dict:
    """The floor of every trial of ``raw``, measured in a Python process of its own (:func:`floor_main`)."""
    proc = subprocess.run([str(PYTHON), str(Path(__file__).resolve()), "--floor", str(raw), str(config),
                           str(repeats)], env=_env(), capture_output=True, text=True, check=True)
    return json.loads(proc.stdout)


def filtered_columns(work: Path, trial_key: str) -> int:
    """How many columns the pipeline filtered in one trial: those of its ``results/ingest`` tables that
    :func:`gaitstats.signals.filtering.filter_kind` gives a cut-off (the tables ``filter_trial`` takes)."""
    import pandas as pd

    from gaitstats.signals.filtering import filter_kind

    subject, trial = trial_key.split("/")
    folder = work / "results" / "ingest" / subject
    return sum(filter_kind(c) is not None for path in (folder / f"{trial}.parquet", folder / f"{trial}.grf.parquet")
               for c in pd.read_parquet(path).columns)


def science(records: dict, floor: dict, study: dict[str, list[str]]) -> dict:
    """Each subject's job time per trial against its trials' floors.

    Parameters
    ----------
    records : dict
        :func:`job_records` of a cold run.
    floor : dict
        ``trials`` of :func:`input_floor`: ``{"subject/trial": {"s": ...}}``.
    study : dict
        ``{subject: [trial ids]}``.

    Returns
    -------
    dict
        Per subject ``job_s``, ``per_trial_s`` (= job_s / trials), the mean floor of its
        trials and the ratio per trial (``per_trial_s`` over each trial's floor); the median
        and largest ratio over every trial.
    """
    subjects, ratios = {}, []
    for subject, trials in study.items():
        job_s = records["process_subject"][subject]["s"]
        per_trial = job_s / len(trials)
        floors = [floor[f"{subject}/{t}"]["s"] for t in trials]
        trial_ratios = [per_trial / f for f in floors]
        ratios += trial_ratios
        subjects[subject] = {"job_s": round(job_s, 3), "trials": len(trials), "per_trial_s": round(per_trial, 4),
                             "floor_mean_s": round(statistics.mean(floors), 4),
                             "ratio_max": round(max(trial_ratios), 3), "ratio_min": round(min(trial_ratios), 3)}
    return {"subjects": subjects, "median_ratio": round(statistics.median(ratios), 3),
            "max_ratio": round(max(ratios), 3), "trials": len(ratios)}


# --------------------------------------------------------------------------- where a subject's job time goes

#: The functions a subject's job spends its time in: each step of gaitstats.workflow.steps
#: (chained by gaitstats.workflow.jobs.process_trial) and the writing of each product.
BREAKDOWN_STEPS = ("ingest_trial", "filter_trial", "detect_trial_events", "normalize_trial_cycles",
                   "compute_trial_metrics", "estimate_trial_lyapunov")


def breakdown_main(subject_id: str) -> None:
    """``--breakdown``: one subject's job function, as its job runs it, with each step timed; prints JSON.

    Run in a work folder (raw/, config/).  ``imports_s``: the imports of the job function's
    modules (the job's script imports them through it); each step and ``write_product``
    totalled over the trials, the first trial apart (it also pays lazy imports).
    """
    start = time.perf_counter()
    from types import SimpleNamespace

    from gaitstats.config import check_config
    from gaitstats.manifest import load_subject
    from gaitstats.workflow import entrypoints, jobs, products, steps

    imports_s = time.perf_counter() - start
    config = check_config(yaml.safe_load(Path("config/config.yaml").read_text()), source="config/config.yaml")
    subject = load_subject(config["raw_dir"], subject_id, studies=config["studies"])
    times: dict[str, list[float]] = {}

    def timed(name, function):
        def wrapper(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                times.setdefault(name, []).append(time.perf_counter() - t0)
        return wrapper

    originals = {name: getattr(steps, name) for name in BREAKDOWN_STEPS}
    originals_write = products.write_product
    for name, function in originals.items():
        setattr(steps, name, timed(name, function))
    products.write_product = timed("write_product", originals_write)
    smk = SimpleNamespace(log=[f"results/logs/breakdown/{subject_id}.log"], config=config,
                          params=SimpleNamespace(subject=subject_id), output=jobs.subject_outputs(subject, config))
    for path in smk.output:   # Snakemake makes its outputs' folders before a job starts
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        entrypoints.process_subject(smk)
    finally:
        for name, function in originals.items():
            setattr(steps, name, function)
        products.write_product = originals_write
    job_s = time.perf_counter() - t0
    n = len(subject.trials)
    per_trial = {}
    for name, values in times.items():
        calls_per_trial = len(values) // n
        first = sum(values[:calls_per_trial])
        rest = [sum(values[i:i + calls_per_trial]) for i in range(calls_per_trial, len(values), calls_per_trial)]
        per_trial[name] = {"first_trial_s": round(first, 4), "median_other_trial_s": round(statistics.median(rest), 4)
                           if rest else None, "total_s": round(sum(values), 3)}
    accounted = sum(v["total_s"] for v in per_trial.values())
    print(json.dumps({"subject": subject_id, "trials": n, "imports_s": round(imports_s, 3),
                      "job_function_s": round(job_s, 3), "steps": per_trial,
                      "unaccounted_s": round(job_s - accounted, 3)}))


def breakdown(base: Path, raw: Path, subject_id: str, work: Path) -> dict:
    """:func:`breakdown_main` in a fresh work folder beside ``base`` (its config), plus the process's own start."""
    folder = work / f"breakdown-{subject_id}"
    folder.mkdir()
    shutil.copytree(base / "config", folder / "config")
    _link_tree(raw / subject_id, folder / "raw" / subject_id)
    start = time.perf_counter()
    proc = subprocess.run([str(PYTHON), str(Path(__file__).resolve()), "--breakdown", subject_id], cwd=folder,
                          env=_env(), capture_output=True, text=True, check=True)
    out = json.loads(proc.stdout)
    out["process_s"] = round(time.perf_counter() - start, 3)
    subprocess.run([str(PYTHON), "-c", "pass"], env=_env(), check=True)   # warm the file cache
    start = time.perf_counter()
    subprocess.run([str(PYTHON), "-c", "pass"], env=_env(), check=True)
    out["python_start_s"] = round(time.perf_counter() - start, 3)
    return out


# --------------------------------------------------------------------------- the report

def machine_info() -> dict:
    """CPU, cores, Python, Snakemake and the packages that set the science's speed."""
    model = platform.processor() or platform.machine()
    try:
        model = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                     if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    versions = {}
    for name in ("numpy", "pandas", "scipy", "ezc3d", "matplotlib"):
        try:
            versions[name] = __import__(name).__version__
        except Exception:  # noqa: BLE001 - informational only
            versions[name] = None
    snakemake = subprocess.run([str(SNAKEMAKE), "--version"], capture_output=True, text=True).stdout.strip()
    commit = subprocess.run(["git", "-C", str(ROOT), "log", "-1", "--format=%h %s"], capture_output=True,
                            text=True).stdout.strip()
    return {"date": dt.datetime.now().astimezone().isoformat(timespec="seconds"), "cpu_model": model,
            "logical_cpus": os.cpu_count(), "cpus_available": len(os.sched_getaffinity(0)),
            "python": platform.python_version(), "snakemake": snakemake, "versions": versions,
            "platform": platform.platform(), "commit": commit}


def _uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def _verdict(ok: bool) -> str:
    return "met" if ok else "not met"


def goals(report: dict) -> dict:
    """Each goal of issue #30 with the figure it is judged on and its verdict."""
    out = {}
    fractions = {f"cores_{run['cores']}": run["overhead"]["fraction"] for run in report["cold"]}
    out["overhead"] = {"goal": f"(wall - sum(s) / cores) / wall <= {GOALS['overhead_fraction']}",
                       "value": fractions,
                       "verdict": _verdict(all(v <= GOALS["overhead_fraction"] for v in fractions.values()))}
    sci = report["science"]
    out["science"] = {"goal": f"subject job's s / trials <= {GOALS['science_over_floor']} x each trial's floor",
                      "value": {"median_ratio": sci["median_ratio"], "max_ratio": sci["max_ratio"]},
                      "verdict": _verdict(sci["max_ratio"] <= GOALS["science_over_floor"])}
    add = report["add_subject"]
    out["add_subject"] = {"goal": f"re-run wall <= the new subject's job s + {GOALS['add_subject_plus_s']} s",
                          "value": {"wall_s": add["wall_s"], "subject_job_s": add["subject_job_s"],
                                    "excess_s": add["excess_s"]},
                          "verdict": _verdict(add["excess_s"] <= GOALS["add_subject_plus_s"])}
    growth = {k: v["growth"] for k, v in report["memory"]["kinds"].items()}
    out["memory"] = {"goal": f"each kind's largest max_rss at the larger size <= {GOALS['memory_growth']} x the smaller's",
                     "value": growth,
                     "verdict": _verdict(all(g is not None and g <= GOALS["memory_growth"] for g in growth.values()))}
    return out


def memory(small: dict, large: dict, sizes: tuple[int, int]) -> dict:
    """Per kind: the largest max_rss at each size and their ratio."""
    kinds = {}
    for kind in sorted(set(small) | set(large)):
        a, b = small.get(kind, {}).get("max_rss_mb"), large.get(kind, {}).get("max_rss_mb")
        kinds[kind] = {f"subjects_{sizes[0]}": small.get(kind), f"subjects_{sizes[1]}": large.get(kind),
                       "growth": round(b / a, 3) if a and b else None}
    return {"sizes": list(sizes), "kinds": kinds}


def _study_raw(pool: Path, dest: Path, subjects: list[str]) -> Path:
    """A raw folder of ``subjects`` from the simulated ``pool`` (hard links)."""
    dest.mkdir(parents=True)
    for sid in subjects:
        _link_tree(pool / sid, dest / sid)
    return dest


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--subjects", type=int, default=20, help="subjects of the study (>= 2; default 20)")
    parser.add_argument("--cores", type=int, nargs="+", default=[1, 2],
                        help="cores of the cold runs (default 1 2); the largest is used for the rest")
    parser.add_argument("--seconds", type=float, default=60.0, help="length of each trial, s (default 60)")
    parser.add_argument("--sizes", type=int, nargs=2, default=None, metavar=("SMALL", "LARGE"),
                        help="study sizes of the memory comparison (default: 5 and --subjects)")
    parser.add_argument("--floor-repeats", type=int, default=3, help="reads of each trial for its floor (median)")
    parser.add_argument("--no-demo", action="store_true", help="skip the demo's line")
    parser.add_argument("--no-impedance", action="store_true",
                        help="no impedance fits in the lab runs (one ~10-s job whatever the study's size)")
    parser.add_argument("--work", type=Path, default=None, help="folder for the runs (default: a temporary one)")
    parser.add_argument("--keep", action="store_true", help="keep the work folder")
    parser.add_argument("--out", type=Path, default=None, help="JSON to write (default benchmarks/results/<date>-lab.json)")
    opts = parser.parse_args(argv)
    if opts.subjects < 2:
        parser.error("--subjects must be at least 2: the study's figures need AMP01 and AB02")
    if opts.seconds < 10:
        parser.error("--seconds must be at least 10: shorter trials hold too few strides to align the clocks")
    sizes = tuple(opts.sizes or (min(5, opts.subjects), opts.subjects))
    work = opts.work or Path(tempfile.mkdtemp(prefix="gaitstats-bench-lab-"))
    work.mkdir(parents=True, exist_ok=True)
    short = opts.seconds < 30.0   # fewer than the slope study's 10 cycles: all usable cycles
    report = {"benchmark": "bench_lab", "machine": machine_info(), "uptime_at_start": _uptime(),
              "study": {"name": STUDY, "subjects": opts.subjects, "trials_per_subject": 8,
                        "seconds_per_trial": opts.seconds, "all_cycles": short, "impedance": not opts.no_impedance}}
    try:
        started = time.perf_counter()
        pool = work / "pool"
        written = write_study(pool, max(opts.subjects, *sizes) + 1, opts.seconds)
        order = list(written)
        extra = order[max(opts.subjects, *sizes)]          # the subject added in add_subject
        lab = order[:opts.subjects]
        report["study"]["simulated_s"] = round(time.perf_counter() - started, 1)
        report["study"]["trials"] = sum(len(written[s]) for s in lab)
        report["study"]["data_mb"] = round(sum(f.stat().st_size for s in lab for f in (pool / s).rglob("*")
                                               if f.is_file()) / 2**20, 1)
        raw = _study_raw(pool, work / "raw", lab)

        report["cold"] = []
        for cores in sorted(set(opts.cores)):
            folder = work_folder(work / f"cold-{cores}", raw, all_cycles=short, impedance=not opts.no_impedance)
            run = timed_run(folder, cores)
            run["overhead"] = overhead(run["wall_s"], run["records"], cores)
            report["cold"].append(run)
            print(f"cold --cores {cores}: {run['wall_s']:.1f} s, overhead {run['overhead']['fraction']:.3f}",
                  file=sys.stderr)
        cold2 = report["cold"][-1]   # the most cores: the run the others build on
        base = work / f"cold-{cold2['cores']}"

        floor = input_floor(raw, base / "config" / "config.yaml", opts.floor_repeats)
        report["floor"] = floor
        check = {key: (value["channels"], filtered_columns(base, key))
                 for key, value in floor["trials"].items()}
        report["floor"]["channels_match_pipeline"] = all(a == b for a, b in check.values())
        report["floor"]["channel_mismatches"] = {k: list(v) for k, v in check.items() if v[0] != v[1]}
        report["science"] = science(cold2["records"], floor["trials"], {s: written[s] for s in lab})
        report["science"]["breakdown"] = breakdown(base, raw, lab[-1], work)

        _link_tree(pool / extra, base / "raw" / extra)
        run = timed_run(base, cold2["cores"])
        ran = {f"{kind}/{name}": r["s"] for kind, jobs in run["records"].items() for name, r in jobs.items()
               if r != cold2["records"].get(kind, {}).get(name)}
        job_s = run["records"]["process_subject"][extra]["s"]
        report["add_subject"] = {"subject": extra, "wall_s": run["wall_s"], "subject_job_s": round(job_s, 3),
                                 "excess_s": round(run["wall_s"] - job_s, 3), "jobs_run_s": ran,
                                 "sum_jobs_run_s": round(sum(ran.values()), 3),
                                 "load_average_before": run["load_average_before"],
                                 "others_cores": run.get("others_cores"), "cpu_s": run["cpu_s"]}
        print(f"add {extra}: {run['wall_s']:.1f} s, its job {job_s:.1f} s", file=sys.stderr)

        small = sizes[0]
        if small == opts.subjects:
            small_records = cold2["records"]
        else:
            folder = work_folder(work / f"size-{small}", _study_raw(pool, work / f"raw-{small}", order[:small]),
                                 all_cycles=short, impedance=not opts.no_impedance)
            small_run = timed_run(folder, cold2["cores"])
            small_records = small_run["records"]
            report["size_run"] = {k: v for k, v in small_run.items() if k != "records"}
        if sizes[1] == opts.subjects:
            large_records = cold2["records"]
        else:
            folder = work_folder(work / f"size-{sizes[1]}", _study_raw(pool, work / f"raw-{sizes[1]}",
                                                                       order[:sizes[1]]), all_cycles=short, impedance=not opts.no_impedance)
            large_records = timed_run(folder, cold2["cores"])["records"]
        report["memory"] = memory(peak_memory(small_records), peak_memory(large_records), sizes)

        if not opts.no_demo:
            folder = work_folder(work / "demo", ROOT / "raw")
            demo = timed_run(folder, 2)
            report["demo"] = {"wall_s": demo["wall_s"], "cores": 2, "jobs": demo["records"] and sum(
                len(v) for v in demo["records"].values()), "overhead": overhead(demo["wall_s"], demo["records"], 2),
                "load_average_before": demo["load_average_before"], "others_cores": demo.get("others_cores")}
            print(f"demo: {demo['wall_s']:.1f} s", file=sys.stderr)
        report["uptime_at_end"] = _uptime()
        report["benchmark_s"] = round(time.perf_counter() - started, 1)
        report["goals"] = goals(report)
    finally:
        if not (opts.keep or opts.work):
            shutil.rmtree(work, ignore_errors=True)
    out = opts.out or ROOT / "benchmarks" / "results" / f"{dt.date.today().isoformat()}-lab.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(report, indent=1) + "\n")
    print(json.dumps(report["goals"], indent=1))
    return report


if __name__ == "__main__":
    if sys.argv[1:2] == ["--floor"]:
        floor_main(sys.argv[2], sys.argv[3], int(sys.argv[4]))
    elif sys.argv[1:2] == ["--breakdown"]:
        breakdown_main(sys.argv[2])
    else:
        main()
