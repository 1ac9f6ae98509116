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


rule write_folder_provenance:
    input:
        folder_inputs,
    output:
        "results/{step}/provenance.json",
    log:
        "results/logs/write_folder_provenance/{step}.log",
    wildcard_constraints:
        step="validated|ingest|filtered|events|cycles|metrics|curves|lyapunov|portrait|stats|figures",
    params:
        raw=all_raw_files(),
    script:
        "../scripts/write_folder_provenance.py"
