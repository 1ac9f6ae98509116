# The thesis figures, one job per study (and one for the figures drawn from the published
# coefficients); each figure still has its own module, PDF, 200-dpi PNG (in the report) and
# data CSV. gaitstats.figures.catalog lists them; docs/figures.md maps them to the thesis numbers.


for _set in FIGURE_SETS:

    rule:
        name:
            f"render_{_set}_figures"
        input:
            figure_set_inputs(_set),
        output:
            figure_set_outputs(_set),
        log:
            f"results/logs/render_figures/{_set}.log",
        benchmark:
            f"results/benchmarks/render_figures/{_set}.tsv"
        priority: figure_set_priority(_set)
        params:
            figures=[spec.name for spec in FIGURE_SETS[_set]],
            software=SOFTWARE,
        script:
            "../scripts/render_figures.py"
