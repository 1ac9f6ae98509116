# gaitstats: from a folder of gait-lab raw data to the dissertation's tables and figures.
# Run `snakemake --cores 2` in the activated environment (or `./dev.sh run`); see README.md.
from snakemake.utils import min_version

min_version("9.0")

# One pre-imported worker per local run: each job's run: block hands its work to a fork of it,
# so the jobs do not each import numpy, pandas, scipy and matplotlib
# (gaitstats.workflow.worker; GAITSTATS_WORKER=off runs every job in its own process).
# It starts here, so that its imports overlap with Snakemake reading the rest of the
# workflow; onstart takes it for a local run. Not on a cluster: there each job runs on a
# node of its own (gaitstats.workflow.hooks).
from gaitstats.workflow import hooks as _hooks

_hooks.start_ahead(workflow)
_WORKERS = []


onstart:
    _WORKERS.extend(_hooks.start_run(workflow))


onsuccess:
    _hooks.end_run(_WORKERS)


onerror:
    _hooks.end_run(_WORKERS)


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
