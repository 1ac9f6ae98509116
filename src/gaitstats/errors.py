"""Exceptions raised by gaitstats for bad input data.

A :class:`GaitDataError` always carries a message that names the file (and the
line, column or field where that makes sense), says what was expected and what
was found, and where possible how to fix it.  The command-line interface and the
Snakemake jobs print that message on one line instead of a traceback.
"""

from __future__ import annotations

__all__ = ["GaitDataError", "GaitDataWarning"]


class GaitDataError(ValueError):
    """Raised when input data or metadata cannot be used as they are."""


class GaitDataWarning(UserWarning):
    """Issued for a recoverable oddity in the data (a dropped damaged line, a filled gap)."""
