"""Helpers for the Snakemake jobs: logging, one-line failures, table I/O.

A job function (:mod:`gaitstats.workflow.entrypoints`) runs its body inside
:func:`job_log`.  Warnings go to the job's log file; a
:class:`~gaitstats.errors.GaitDataError` (bad data) is written to the log and
ends the job with that one message instead of a traceback.
"""

from __future__ import annotations

import contextlib
import logging
import re
import sys
import warnings
from pathlib import Path

from gaitstats.errors import GaitDataError

__all__ = ["failure_summary", "job_log"]


@contextlib.contextmanager
def job_log(log_path: str | Path):
    """Send warnings and log records of the job to ``log_path``; turn bad data into a clean exit."""
    path = Path(log_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8") as log:
        def show(message, category, filename, lineno, file=None, line=None):
            print(f"{category.__name__}: {message}", file=log, flush=True)

        handler = logging.StreamHandler(log)
        logging.getLogger().addHandler(handler)
        previous = warnings.showwarning
        warnings.showwarning = show
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("always")
                yield log
        except GaitDataError as exc:
            print(f"error: {exc}", file=log, flush=True)
            warnings.showwarning = previous
            sys.exit(f"gaitstats: {exc}")
        finally:
            warnings.showwarning = previous
            logging.getLogger().removeHandler(handler)


#: Rule name -> the job log it writes (workflow/rules/): the jobs whose failures name a subject or study.
_JOB_LOGS = (("process_", "results/logs/process_subject/{}.log", "subject"),
             ("analyse_", "results/logs/analyse_study/{}.log", "study"))


def failure_summary(snakemake_log: str | Path, workdir: str | Path = ".") -> str:
    """The failed jobs of a Snakemake run, one line each: who failed and the first line of its error.

    Parameters
    ----------
    snakemake_log : str, Path or list of them
        The run's own log (Snakemake's ``log`` in ``onerror:``, a list in Snakemake 9); its
        ``Error in rule`` lines say which jobs failed in this run.
    workdir : str or Path, optional
        The workflow's folder (the job logs are relative to it).

    Returns
    -------
    str
        Empty when no job failed.
    """
    paths = [snakemake_log] if isinstance(snakemake_log, (str, Path)) else list(snakemake_log or ())
    text = ""
    for path in paths:
        try:
            text += Path(path).read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
    lines = []
    for rule in dict.fromkeys(re.findall(r"Error in rule (\S+?):", text)):
        for prefix, pattern, what in _JOB_LOGS:
            if rule.startswith(prefix):
                name = rule[len(prefix):]
                log = Path(workdir) / pattern.format(name)
                first = ""
                if log.exists():
                    errors = [x for x in log.read_text(encoding="utf-8", errors="replace").splitlines()
                              if x.startswith("error: ")]
                    first = errors[0][len("error: "):] if errors else ""
                lines.append(f"  {what} {name}: {first or f'failed; see {log}'}")
                break
        else:
            lines.append(f"  {rule}: failed; see the Snakemake log {', '.join(map(str, paths))}")
    if not lines:
        return ""
    return "gaitstats: these jobs failed (the others ran; fix and re-run, only they and what needs them run):\n" + \
        "\n".join(lines)

