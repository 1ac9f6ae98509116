# The thesis figures drawn from the published coefficients alone, one job each; a study's
# figures are drawn in the study's job (workflow/rules/studies.smk), unless that job does not
# write a table the figure reads (common.smk, OWN_FIGURE_JOBS). Each figure still has its
# own module, PDF, 200-dpi PNG (in the report) and data CSV. gaitstats.figures.catalog lists
# them; docs/figures.md maps them to the thesis numbers.


for _figure in OWN_FIGURE_JOBS:

    rule:
        name:
            f"render_{_figure}"
        input:
            figure_set_inputs(_figure),
        output:
            figure_outputs(OWN_FIGURE_JOBS[_figure]),
        log:
            f"results/logs/render_figures/{_figure}.log",
        benchmark:
            f"results/benchmarks/render_figures/{_figure}.tsv"
        # the coefficient figures need no data: last, filling the free cores
        priority: 0 if OWN_FIGURE_JOBS[_figure][0].study is None else PRIORITY_STUDY
        params:
            figures=[spec.name for spec in OWN_FIGURE_JOBS[_figure]],
            software=SOFTWARE,
        script:
            "../scripts/render_figures.py"
