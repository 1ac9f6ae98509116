# Functions only: config validation, subject discovery and the input functions of the rules.
import sys
from pathlib import Path

from snakemake.utils import validate

from gaitstats import layout
from gaitstats.errors import GaitDataError

try:
    layout.check_config(config, source="config/config.yaml")
    validate(config, "../schemas/config.schema.yaml")
    RAW = Path(config["raw_dir"])
    SUBJECTS = layout.find_subjects(RAW, studies=config["studies"])
    SUBJECT_INFO = {s: layout.load_subject(RAW, s, studies=config["studies"]) for s in SUBJECTS}
except GaitDataError as exc:  # bad raw data or config: one clear message, no traceback
    sys.exit(f"gaitstats: the raw data or config cannot be used:\n{exc}")
TRIALS = {s: [t.id for t in SUBJECT_INFO[s].trials] for s in SUBJECTS}


wildcard_constraints:
    subject=r"[A-Za-z0-9]+",
    trial=r"[A-Za-z0-9_]+",


def subject_inputs(wildcards):
    """subject.yaml and every data file of a subject: what validating it reads."""
    subject = SUBJECT_INFO[wildcards.subject]
    files = [subject.folder / "subject.yaml"]
    files += [path for t in subject.trials for path in t.files.values()]
    return [str(f) for f in files]


def subject_folder(wildcards):
    """The raw folder of a subject."""
    return str(RAW / wildcards.subject)


def validated_subjects():
    """One validation stamp per subject."""
    return expand("results/validated/{subject}.txt", subject=SUBJECTS)


def all_outputs():
    """Everything `snakemake` builds by default."""
    return validated_subjects()
