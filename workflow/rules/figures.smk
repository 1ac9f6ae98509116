# The thesis figures drawn from the published coefficients alone, in one job; a study's
# figures are drawn in the study's job (workflow/rules/studies.smk), unless that job does not
# write a table the figure reads (common.smk, OWN_FIGURE_JOBS). Each figure still has its
# own module, PDF, 200-dpi PNG (in the report) and data CSV. gaitstats.figures.catalog lists
# them; docs/figures.md maps them to the thesis numbers.


for _set in OWN_FIGURE_JOBS:

    rule:
        name:
            f"render_{_set}_figures"
        input:
            figure_set_inputs(_set),
        output:
            figure_outputs(OWN_FIGURE_JOBS[_set]),
        log:
            job=f"results/logs/render_figures/{_set}.log",
            resources=f"results/benchmarks/render_figures/{_set}.tsv",
        # the coefficient figures need no data: last, filling a free core
        priority: 0 if _set == catalog.COEFFICIENTS else PRIORITY_STUDY
        params:
            figures=[spec.name for spec in OWN_FIGURE_JOBS[_set]],
            software=SOFTWARE,
        run:
            hand_off("render_figures", input, output, params, log, threads, rule)
