"""Check one subject folder; write its report, or stop with the problems found."""

import sys

from gaitstats.validation import validate_subject, write_validation_report

with open(snakemake.log[0], "w") as log:
    problems, notes = validate_subject(snakemake.params.folder, config=snakemake.config)
    print(*notes, *problems, sep="\n", file=log)
    if problems:
        sys.exit("\n".join(problems))
    write_validation_report(snakemake.output[0], folder=snakemake.params.folder, notes=notes)
