# The methods text and the provenance records of a run (write_provenance), and the
# dissertation's findings (gaitstats/data/thesis_findings.yaml) checked on this run's result
# tables (evaluate_findings: results/report/thesis-findings.csv), all shown in
# `snakemake --report`. Two jobs: the findings need the result tables only, so they run beside
# the last figures and write_provenance instead of after them.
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
        "results/logs/write_provenance/provenance.log",
    benchmark:
        "results/benchmarks/write_provenance/provenance.tsv"
    params:
        folders=step_files(),
        config_sha256=provenance.config_hash(config),
        software=SOFTWARE,
        excluded=excluded_trials(),
    script:
        "../scripts/write_provenance.py"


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
        "results/logs/evaluate_findings/findings.log",
    benchmark:
        "results/benchmarks/evaluate_findings/findings.tsv"
    # as soon as the last study's tables are there: it ends the run otherwise
    priority: PRIORITY_STUDY
    params:
        findings_sha256=_findings.findings_sha256(),
        software=SOFTWARE,
    script:
        "../scripts/evaluate_findings.py"
