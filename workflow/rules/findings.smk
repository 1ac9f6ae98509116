# The dissertation's findings about its figures (gaitstats/data/thesis_findings.yaml), each
# checked on this run's result tables: results/report/thesis-findings.csv, in the report.
from gaitstats import findings as _findings


rule evaluate_findings:
    input:
        _findings.input_tables([p for paths in step_files().values() for p in paths]),
    output:
        table=report(
            "results/report/thesis-findings.csv",
            caption="../report/thesis_findings.rst",
            category="Thesis findings",
        ),
    log:
        "results/logs/evaluate_findings/findings.log",
    benchmark:
        "results/benchmarks/evaluate_findings/findings.tsv"
    params:
        findings_sha256=_findings.findings_sha256(),
        software=SOFTWARE,
    script:
        "../scripts/evaluate_findings.py"
