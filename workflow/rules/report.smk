# The methods text and the provenance records of a run, and the dissertation's findings
# (gaitstats/data/thesis_findings.yaml) checked on this run's result tables
# (results/report/thesis-findings.csv), all shown in `snakemake --report`. One job: both read
# every result of the run, and a job of its own for the findings cost a process (0.5 s) and its
# imports for 0.1 s of work (benchmarks/README.md).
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
        findings=report(
            "results/report/thesis-findings.csv",
            caption="../report/thesis_findings.rst",
            category="Thesis findings",
        ),
    log:
        job="results/logs/write_provenance/provenance.log",
        resources="results/benchmarks/write_provenance/provenance.tsv",
    params:
        folders=step_files(),
        config_sha256=provenance.config_hash(config),
        software=SOFTWARE,
        excluded=excluded_trials(),
        findings_sha256=_findings.findings_sha256(),
    script:
        "../scripts/write_provenance.py"
