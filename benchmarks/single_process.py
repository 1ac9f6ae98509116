"""The whole analysis of a project folder in one plain Python process: the yardstick of the workflow.

    cd <a copy of the project> && python /path/to/benchmarks/single_process.py

Every subject's steps, every study's tables and statistics, every figure, the thesis
findings, the impedance fits and the provenance records, with gaitstats' own functions, in the order a one-core run would take
them, written to ``results/`` exactly where the workflow writes them (same functions:
``gaitstats.workflow.jobs``, ``catalog``, ``provenance``), so that the two can be compared
file by file (``compare_results.py``).  No logs and no per-job benchmarks.  Prints one JSON
line: wall and CPU time of each phase and of the figures one by one.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path


def _cpu_s() -> float:
    return time.process_time()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--subject", help="only this subject's steps (what its workflow job does)")
    args = parser.parse_args(argv)
    start_wall, start_cpu = time.perf_counter(), _cpu_s()
    from gaitstats import manifest
    from gaitstats.config import load_config
    from gaitstats.figures import catalog
    from gaitstats.workflow import jobs, provenance
    from gaitstats.workflow.figures import render_figure
    from gaitstats.workflow.products import write_json, write_product
    from gaitstats.workflow.checks import write_validation_report

    phases = {"imports": (time.perf_counter() - start_wall, _cpu_s() - start_cpu)}

    def phase(name, since):
        phases[name] = (time.perf_counter() - since[0], _cpu_s() - since[1])
        return time.perf_counter(), _cpu_s()

    mark = time.perf_counter(), _cpu_s()
    config = load_config(Path("config/config.yaml"))
    raw = Path(config["raw_dir"])
    subjects = {s: manifest.load_subject(raw, s, studies=config["studies"])
                for s in manifest.find_subjects(raw, studies=config["studies"])
                if args.subject in (None, s)}
    written = {}
    for subject in subjects.values():
        notes, paths = [], []
        for trial, products in jobs.process_subject(subject, config):
            for name, path in jobs.trial_outputs(trial, config).items():
                Path(path).parent.mkdir(parents=True, exist_ok=True)
                write_product(products[name], path)
                paths.append(path)
            notes.extend(products["ingest_report"]["warnings"])
        stamp = jobs.subject_outputs(subject, config)[0]
        Path(stamp).parent.mkdir(parents=True, exist_ok=True)
        write_validation_report(stamp, folder=subject.folder, notes=notes)
        written[subject.id] = [stamp, *paths]
    mark = phase("subjects", mark)
    if args.subject:
        return _report(start_wall, start_cpu, phases, {})

    studies = sorted({t.study for s in subjects.values() for t in s.trials})
    study_paths = []
    for study in studies:
        pairs = [(s.id, t.id) for s in subjects.values() for t in s.trials if t.study == study]
        trials = jobs.read_study_inputs(config, pairs)
        products = jobs.analyse_study(study, config, trials)
        for name, path in jobs.study_outputs(study, config, [t for _, t, _ in trials]).items():
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            write_product(products[name], path)
            study_paths.append(path)
    mark = phase("studies", mark)

    figures = {}
    figure_paths = []
    for specs in catalog.figure_sets(studies).values():
        for spec in specs:
            since = time.perf_counter()
            files = catalog.figure_files(spec)
            Path(files["pdf"]).parent.mkdir(parents=True, exist_ok=True)
            render_figure(spec.module, catalog.figure_inputs(spec), pdf_path=files["pdf"], png_path=files["png"],
                          data_path=files["data"])
            figures[spec.name] = round(time.perf_counter() - since, 3)
            figure_paths += list(files.values())
    mark = phase("figures", mark)

    from gaitstats import findings
    from gaitstats.workflow.products import write_table

    Path("results/report").mkdir(parents=True, exist_ok=True)
    produced = [str(p) for paths in written.values() for p in paths] + [str(p) for p in study_paths + figure_paths]
    write_table(findings.evaluate_findings(findings.load_findings(),
                                           findings.read_tables(findings.input_tables(produced))),
                "results/report/thesis-findings.csv")
    mark = phase("findings", mark)

    from gaitstats.workflow import impedance

    impedance_paths = impedance.write_impedance(config, impedance.impedance_outputs(config)) \
        if config["impedance"]["reference"] else []
    mark = phase("impedance", mark)

    raw_files = [str(f) for s in subjects.values()
                 for f in [s.folder / "subject.yaml", *[p for t in s.trials for p in t.files.values()]]]
    Path("results/report").mkdir(parents=True, exist_ok=True)
    Path("results/report/methods.txt").write_text(provenance.methods_text(config) + "\n", encoding="utf-8")
    record = provenance.provenance(config, raw_files)
    write_json(record, "results/provenance.json")
    folders = {}
    for path in [p for paths in written.values() for p in paths] + study_paths + figure_paths + impedance_paths:
        folders.setdefault(str(path).split("/")[1], []).append(str(path))
    for step, files in folders.items():
        write_json(provenance.with_outputs(record, files), f"results/{step}/provenance.json")
    write_table(provenance.excluded_table(
        {"subject": s.id, "trial": t.id, "study": t.study, "reason": t.exclude}
        for s in subjects.values() for t in s.excluded), "results/report/excluded.csv")
    phase("provenance", mark)

    return _report(start_wall, start_cpu, phases, figures)


def _report(start_wall, start_cpu, phases, figures) -> int:
    total = (time.perf_counter() - start_wall, _cpu_s() - start_cpu)
    print(json.dumps({"wall_s": round(total[0], 3), "cpu_s": round(total[1], 3),
                      "phases": {k: {"wall_s": round(w, 3), "cpu_s": round(c, 3)} for k, (w, c) in phases.items()},
                      "figures_s": figures, "pid": os.getpid()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
