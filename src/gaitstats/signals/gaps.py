"""Runs of missing samples (NaN) in a signal.

The CSV readers of :mod:`gaitstats.io` report them (with the file lines of each run) and
:mod:`gaitstats.signals.filtering` fills the short ones; both find them with
:func:`nan_runs`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["nan_runs"]


def nan_runs(values: np.ndarray) -> list[tuple[int, int]]:
    """Return the runs of NaN in a 1-D array.

    Parameters
    ----------
    values : ndarray, shape (n,)
        Any float array.

    Returns
    -------
    list of (int, int)
        ``(first_index, length)`` of each run of consecutive NaN values, in order.

    Examples
    --------
    >>> nan_runs(np.array([0.0, np.nan, np.nan, 1.0, np.nan]))
    [(1, 2), (4, 1)]
    """
    missing = np.isnan(np.asarray(values, dtype=float)).astype(np.int8)
    edges = np.diff(np.concatenate(([0], missing, [0])))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1)
    return [(int(a), int(b - a)) for a, b in zip(starts, stops, strict=True)]
