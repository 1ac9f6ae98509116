"""Mean and standard deviation of each condition."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitstats.stats.design import _check_data

__all__ = ["Descriptive", "describe_conditions"]


@dataclass(frozen=True)
class Descriptive:
    """Mean and sample standard deviation (ddof = 1) of one condition, in the dv's unit."""

    condition: str
    n: int
    mean: float | None
    sd: float | None


def describe_conditions(data):
    """Return the mean and standard deviation of each condition over the subjects used.

    Parameters
    ----------
    data : RepeatedMeasures
        From :func:`prepare_repeated_measures`.

    Returns
    -------
    tuple of Descriptive
        One per condition, in analysis order.  ``sd`` is ``None`` for fewer than two
        subjects and ``mean`` for none.
    """
    _check_data(data)
    n = data.n_subjects
    out = []
    for cond in data.conditions:
        x = data.values[cond].to_numpy()
        out.append(
            Descriptive(
                condition=cond,
                n=n,
                mean=float(np.mean(x)) if n >= 1 else None,
                sd=float(np.std(x, ddof=1)) if n >= 2 else None,
            )
        )
    return tuple(out)
