# gaitstats: from a folder of gait-lab raw data to the dissertation's tables and figures.
# Run `snakemake --cores 2` in the activated environment (or `./dev.sh run`); see README.md.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/subjects.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/impedance.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        all_outputs(),


onerror:
    print(failure_summary(log), file=sys.stderr)
