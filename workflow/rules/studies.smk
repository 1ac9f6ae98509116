# One job per study: the study's metric table, mean curves, Lyapunov table and the
# statistics of each tested metric (Shapiro-Wilk, RM-ANOVA with sphericity, Fisher LSD),
# then the study's thesis figures, drawn from those tables (gaitstats.workflow.jobs says why
# in the same job). Each figure keeps its PDF, PNG (in the report) and data CSV.


for _study in STUDIES:

    rule:
        name:
            f"analyse_{_study}"
        input:
            study_input_files(_study),
            healthy_reference_file(),
        output:
            study_output_files(_study),
            _study_figure_outputs(_study),
            spm_figure_outputs(_study),
        log:
            f"results/logs/analyse_study/{_study}.log",
        benchmark:
            f"results/benchmarks/analyse_study/{_study}.tsv"
        priority: PRIORITY_STUDY
        params:
            study=_study,
            settings=study_settings(_study),
            software=SOFTWARE,
            trials=trials_of(_study),
            figures=study_figures(_study),
            what="Shapiro-Wilk per condition, one-way repeated-measures ANOVA with Mauchly's test and Greenhouse-Geisser / Huynh-Feldt corrections, and Fisher LSD post-hoc tests",
        script:
            "../scripts/analyse_study.py"
