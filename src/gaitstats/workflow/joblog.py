"""Helpers for the Snakemake jobs: logging, one-line failures, table I/O.

A job function (:mod:`gaitstats.workflow.entrypoints`) runs its body inside
:func:`job_log`.  Warnings go to the job's log file; a
:class:`~gaitstats.errors.GaitDataError` (bad data) is written to the log and
ends the job with that one message instead of a traceback.
"""

from __future__ import annotations

import contextlib
import logging
import sys
import warnings
from pathlib import Path

from gaitstats.errors import GaitDataError

__all__ = ["job_log"]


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
