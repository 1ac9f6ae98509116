"""Statistics of one metric of a study (gaitstats.pipeline.compute_study_stats)."""

from gaitstats import pipeline, stats
from gaitstats.results import read_table, write_json, write_table
from gaitstats.workflow_io import job_log

with job_log(snakemake.log[0]):
    report = pipeline.compute_study_stats(read_table(snakemake.input[0]), snakemake.wildcards.study,
                                          snakemake.wildcards.metric, snakemake.config)
    write_json(stats.summary_dict(report), snakemake.output.json)
    tables = stats.summary_tables(report)
    write_table(pipeline.stats_summary_row(report, tables), snakemake.output.anova)
    write_table(tables["posthoc"], snakemake.output.posthoc)
    write_table(tables["shapiro"], snakemake.output.shapiro)
