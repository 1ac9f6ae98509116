# The methods text and provenance of a run, shown in `snakemake --report`.


rule write_methods:
    input:
        all_raw_files(),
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
    log:
        "results/logs/write_methods/methods.log",
    script:
        "../scripts/write_methods.py"
