# The methods text and the provenance records of a run (write_provenance), and the
# dissertation's findings (gaitstats/data/thesis_findings.yaml) checked on this run's result
# tables (evaluate_findings: results/report/thesis-findings.csv), all shown in
# `snakemake --report`. Two jobs: the findings need the result tables only, so they run beside
# the last figures and write_provenance instead of before it, and a job in the worker costs
# 0.1-0.3 s (benchmarks/README.md).
from gaitstats import findings as _findings


rule write_provenance:
    input:
        raw=all_raw_files(),
        results=[p for paths in step_files().values() for p in paths],
    output:
        methods=report(
            "results/report/methods.txt",
            caption="../report/methods.rst",
            category="Methods",
        ),
        provenance=report(
            "results/provenance.json",
            caption="../report/provenance.rst",
            category="Methods",
        ),
        folders=provenance_records(),
        excluded=report(
            "results/report/excluded.csv",
            caption="../report/excluded.rst",
            category="Methods",
        ),
    log:
        job="results/logs/write_provenance/provenance.log",
        resources="results/benchmarks/write_provenance/provenance.tsv",
    params:
        folders=step_files(),
        config_sha256=provenance.config_hash(config),
        software=SOFTWARE,
        excluded=excluded_trials(),
    run:
        hand_off("write_provenance", input, output, params, log, threads, rule)


rule evaluate_findings:
    input:
        tables=_findings.input_tables(
            [p for paths in step_files().values() for p in paths]
        ),
    output:
        findings=report(
            "results/report/thesis-findings.csv",
            caption="../report/thesis_findings.rst",
            category="Thesis findings",
        ),
    log:
        job="results/logs/evaluate_findings/findings.log",
        resources="results/benchmarks/evaluate_findings/findings.tsv",
    # as soon as the last study's tables are there: it ends the run otherwise
    priority: PRIORITY_STUDY
    params:
        findings_sha256=_findings.findings_sha256(),
        software=SOFTWARE,
    run:
        hand_off("evaluate_findings", input, output, params, log, threads, rule)
