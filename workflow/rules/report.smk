# The methods text and the provenance records of a run, shown in `snakemake --report`.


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
