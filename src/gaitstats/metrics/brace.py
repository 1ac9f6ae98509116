"""Knee-brace metrics: peak strap forces, normalised forces and normalised migration.

The analysis of the knee-brace study (thesis §5.4.2, results in §5.5 and
figure 5.8):

1. each strap-force signal is low-pass filtered at 10 Hz with a zero-lag
   Butterworth filter, and its maximum over the whole trial is the peak force
   ``f*`` of that sensor (:func:`peak_strap_force`);
2. the peak is normalised to the fit force ``f0`` recorded after donning the
   brace, ``F* = (f* - f0) / f0`` (thesis eq. 5.2, :func:`normalized_peak_force`);
3. the migration ``m_i`` of each constrained brace (SA, PPC, PSC) is normalised
   to that of the Control brace of the same subject,
   ``M_i = (m_i - m_Control) / m_Control`` (thesis eq. 5.1,
   :func:`normalized_migration`).

:func:`brace_metrics_table` applies 2 and 3 to a table with one row per trial
and returns the table the statistics stage reads (one row per subject and
brace, one column per metric).  All functions are pure: they read no files.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError

__all__ = [
    "BASELINE_BRACE",
    "METRIC_COLUMNS",
    "brace_metrics_table",
    "lowpass_strap_force",
    "normalized_migration",
    "normalized_peak_force",
    "peak_strap_force",
    "strap_force_peaks",
]

#: The brace every other brace's migration is normalised to (config: studies.brace.baseline).
BASELINE_BRACE = "Control"

#: Input columns :func:`brace_metrics_table` needs, besides the subject and brace columns.
_INPUT_COLUMNS = ("f0_top_N", "f0_bottom_N", "peak_top_N", "peak_bottom_N", "migration_mm")

#: Metric columns of :func:`brace_metrics_table`, each a dependent variable for the statistics stage.
METRIC_COLUMNS = (
    "peak_top_N",
    "peak_bottom_N",
    "force_top_norm",
    "force_bottom_norm",
    "migration_mm",
    "migration_norm",
)


# --------------------------------------------------------------------------- filtering


def lowpass_strap_force(force_N, *, sampling_rate_hz, cutoff_hz=10.0, order=2, source="signal"):
    """Return a strap-force signal low-pass filtered without phase lag (thesis §5.4.2).

    Parameters
    ----------
    force_N : array_like, shape (n_samples,)
        Strap force, N, sampled at a constant rate.
    sampling_rate_hz : float
        Sampling rate, Hz (the brace logger: 90 Hz).
    cutoff_hz : float, optional
        -3 dB frequency of one pass of the filter, Hz (thesis §5.4.2: 10 Hz;
        config ``filter.brace_force.cutoff_hz``).  Must be below the Nyquist
        frequency ``sampling_rate_hz / 2``.
    order : int, optional
        Order of one pass (config ``filter.brace_force.order``).
    source : str, optional
        Name of the signal (file, subject, trial) used in error messages.

    Returns
    -------
    ndarray, shape (n_samples,)
        Filtered force, N.

    Raises
    ------
    GaitDataError
        If the signal is not 1-D, or as :func:`gaitstats.signals.filtering.butterworth_lowpass`
        (cut-off at or above Nyquist, too short for the edge padding, non-finite values).

    Notes
    -----
    The filter is the project's one zero-lag Butterworth,
    :func:`gaitstats.signals.filtering.butterworth_lowpass`: gain 0.5 at ``cutoff_hz``.
    """
    # here, not at the top: scipy.signal costs ~0.7 s to import, and a study's job
    # (brace_metrics_table) never filters
    from gaitstats.signals.filtering import butterworth_lowpass

    x = np.asarray(force_N, dtype=float)
    if x.ndim != 1:
        raise GaitDataError(f"{source}: expected a 1-D force signal; found shape {x.shape}.")
    return butterworth_lowpass(x, sampling_rate_hz=float(sampling_rate_hz), cutoff_hz=float(cutoff_hz),
                               order=order, name=source)


def peak_strap_force(force_N, *, sampling_rate_hz, cutoff_hz=10.0, order=2, source="signal"):
    """Return the largest low-pass filtered strap force of one trial, ``f*``.

    Parameters
    ----------
    force_N : array_like, shape (n_samples,)
        Strap force over the whole trial (leg raises, walking, leg raises), N.
    sampling_rate_hz, cutoff_hz, order, source
        As in :func:`lowpass_strap_force`.

    Returns
    -------
    float
        Peak of the filtered force, N.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 10.0, 1 / 90)
    >>> f = 20.0 + 5.0 * np.sin(2 * np.pi * 0.5 * t)
    >>> round(peak_strap_force(f, sampling_rate_hz=90.0), 3)
    25.0
    """
    filtered = lowpass_strap_force(
        force_N, sampling_rate_hz=sampling_rate_hz, cutoff_hz=cutoff_hz, order=order, source=source
    )
    return float(np.max(filtered))


def strap_force_peaks(strap_top_N, strap_bottom_N, *, sampling_rate_hz, cutoff_hz=10.0, order=2, source="trial"):
    """Return the peak filtered force of the top and the bottom strap sensor.

    Parameters
    ----------
    strap_top_N, strap_bottom_N : array_like, shape (n_samples,)
        Forces at the top (thigh) and bottom (shank) strap sensor, N.
    sampling_rate_hz, cutoff_hz, order, source
        As in :func:`lowpass_strap_force`.

    Returns
    -------
    dict
        ``{"peak_top_N": float, "peak_bottom_N": float}``, N.
    """
    settings = {"sampling_rate_hz": sampling_rate_hz, "cutoff_hz": cutoff_hz, "order": order}
    return {
        "peak_top_N": peak_strap_force(strap_top_N, source=f"{source} strap_top_N", **settings),
        "peak_bottom_N": peak_strap_force(strap_bottom_N, source=f"{source} strap_bottom_N", **settings),
    }


# --------------------------------------------------------------------------- normalisation


def _finite_number(value, *, what, subject):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a number, not {type(value).__name__}")
    if not math.isfinite(value):
        raise GaitDataError(f"subject {subject}: {what} must be a finite number; found {value!r}.")
    return float(value)


def normalized_peak_force(*, peak_N, f0_N, subject, sensor="top"):
    """Return the peak strap force normalised to the fit force, ``F* = (f* - f0) / f0``.

    Thesis eq. 5.2 (§5.4.2).

    Parameters
    ----------
    peak_N : float
        Peak filtered force ``f*`` of the trial, N.
    f0_N : float
        Fit force ``f0`` of the same sensor after donning (``brace_f0_top_N`` or
        ``brace_f0_bottom_N`` in ``subject.yaml``), N; must be positive.
    subject : str
        Subject (and trial) named in error messages.
    sensor : str, optional
        ``"top"`` or ``"bottom"``, for error messages.

    Returns
    -------
    float
        Dimensionless increase of the force over the fit force (0.5 = 50 % above f0).

    Raises
    ------
    GaitDataError
        If ``f0_N`` is zero or negative (the ratio would be infinite or meaningless).

    Examples
    --------
    >>> normalized_peak_force(peak_N=45.0, f0_N=20.0, subject="BR01")
    1.25
    """
    peak = _finite_number(peak_N, what=f"peak {sensor} force (N)", subject=subject)
    f0 = _finite_number(f0_N, what=f"fit force brace_f0_{sensor}_N (N)", subject=subject)
    if f0 <= 0.0:
        raise GaitDataError(
            f"subject {subject}: fit force brace_f0_{sensor}_N is {f0} N; expected a positive force (N), "
            "since the peak force is normalised by it. Fix the trial's measurements in subject.yaml."
        )
    return (peak - f0) / f0


def normalized_migration(migration_mm: Mapping[str, Any], *, subject, baseline=BASELINE_BRACE):
    """Return each brace's migration normalised to the baseline brace, ``M_i = (m_i - m_C) / m_C``.

    Thesis eq. 5.1 (§5.4.2).

    Parameters
    ----------
    migration_mm : mapping of str to float
        Migration of each brace of one subject, mm, e.g.
        ``{"Control": 6.0, "SA": 12.0, "PPC": 13.5, "PSC": 7.0}``.
    subject : str
        Subject named in error messages.
    baseline : str, optional
        The reference brace (default ``"Control"``, config ``studies.brace.baseline``).

    Returns
    -------
    dict of str to float
        ``M_i`` (dimensionless) for every brace except the baseline, in input order.

    Raises
    ------
    GaitDataError
        If the baseline brace is missing, its migration is zero (the ratio would be
        infinite), or any migration is negative or not finite.

    Examples
    --------
    >>> normalized_migration({"Control": 5.0, "SA": 10.0, "PSC": 5.5}, subject="BR01")
    {'SA': 1.0, 'PSC': 0.1}
    """
    if not isinstance(migration_mm, Mapping):
        raise TypeError(f"migration_mm must be a mapping of brace to mm, not {type(migration_mm).__name__}")
    values = {}
    for brace, value in migration_mm.items():
        m = _finite_number(value, what=f"migration_mm of brace {brace}", subject=subject)
        if m < 0:
            raise GaitDataError(
                f"subject {subject}: migration_mm of brace {brace} is {m} mm; expected a distance >= 0 mm. "
                "Fix the trial's measurements in subject.yaml."
            )
        values[brace] = m
    if baseline not in values:
        raise GaitDataError(
            f"subject {subject}: no {baseline} brace trial; expected one, since migration is normalised "
            f"to the {baseline} brace (thesis eq. 5.1); found braces {list(values)}. "
            f"Add the {baseline} trial to the subject's subject.yaml or leave the subject out."
        )
    m_base = values[baseline]
    if m_base == 0.0:
        raise GaitDataError(
            f"subject {subject}: migration_mm of the {baseline} brace is 0 mm; expected a positive distance, "
            f"since the other braces' migration is divided by it (thesis eq. 5.1). "
            "Check the measurement in subject.yaml; a subject without baseline migration cannot be normalised."
        )
    return {brace: (m - m_base) / m_base for brace, m in values.items() if brace != baseline}


# --------------------------------------------------------------------------- study table


def brace_metrics_table(trials, *, within="brace", baseline=BASELINE_BRACE, source="table"):
    """Return the brace study's metric table: one row per subject and brace.

    Parameters
    ----------
    trials : pandas.DataFrame
        One row per trial, with columns ``subject``, ``trial``, ``<within>`` (the brace,
        e.g. Control, SA, PPC, PSC), ``f0_top_N``, ``f0_bottom_N`` (fit forces, N, from
        ``subject.yaml``), ``peak_top_N``, ``peak_bottom_N`` (from
        :func:`strap_force_peaks`, N) and ``migration_mm`` (mm, from ``subject.yaml``).
        Other columns are ignored.
    within : str, optional
        Name of the brace column (config ``studies.brace.within``).
    baseline : str, optional
        Reference brace for migration (config ``studies.brace.baseline``).
    source : str, optional
        Name of the input for error messages.

    Returns
    -------
    pandas.DataFrame
        Columns ``subject, trial, <within>, f0_top_N, f0_bottom_N`` and
        :data:`METRIC_COLUMNS`: ``peak_top_N, peak_bottom_N`` (N),
        ``force_top_norm, force_bottom_norm`` (F*, eq. 5.2, every brace),
        ``migration_mm`` (mm) and ``migration_norm`` (M_i, eq. 5.1; NaN for the
        baseline brace, which is the reference, not an observation).  Rows are
        sorted by subject, then baseline first and the other braces in order of
        first appearance, so the result does not depend on the input row order.
        It is the long format the statistics stage reads
        (``subject="subject", within=<within>, dv=<metric>``); analyse the
        normalised metrics over the constrained braces only (SA, PPC, PSC), as the
        thesis does.

    Raises
    ------
    GaitDataError
        If a column is missing, a value is not finite, a subject has two trials of one
        brace, a subject has no baseline trial or a zero baseline migration, or a fit
        force is not positive; the message names the subject.
    """
    if not isinstance(trials, pd.DataFrame):
        raise TypeError(f"trials must be a pandas DataFrame, not {type(trials).__name__}")
    needed = ("subject", "trial", within, *_INPUT_COLUMNS)
    missing = [c for c in needed if c not in trials.columns]
    if missing:
        raise GaitDataError(
            f"{source}: missing column(s) {missing}; expected {list(needed)}; "
            f"found {list(map(str, trials.columns))}."
        )
    if trials.empty:
        raise GaitDataError(f"{source}: no rows; expected one row per brace trial.")
    table = trials.loc[:, list(needed)].copy()
    table["subject"] = table["subject"].astype(str)
    table[within] = table[within].astype(str)
    for col in _INPUT_COLUMNS:
        values = pd.to_numeric(table[col], errors="coerce").astype(float)
        bad = ~np.isfinite(values.to_numpy())
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            row = table.iloc[i]
            raise GaitDataError(
                f"{source}: subject {row['subject']} trial {row['trial']}: column {col} is "
                f"{trials[col].iloc[i]!r}; expected a finite number."
            )
        table[col] = values
    dup = table.duplicated(["subject", within], keep=False)
    if dup.any():
        row = table[dup].iloc[0]
        trials_of = table.loc[dup & (table["subject"] == row["subject"]) & (table[within] == row[within]), "trial"]
        raise GaitDataError(
            f"{source}: subject {row['subject']} has {int(trials_of.size)} trials of {within} {row[within]} "
            f"({list(trials_of)}); expected one. Keep one trial per {within} in subject.yaml."
        )

    order = [baseline] + [b for b in dict.fromkeys(table[within]) if b != baseline]
    table[within] = pd.Categorical(table[within], categories=order, ordered=True)
    table = table.sort_values(["subject", within], kind="stable").reset_index(drop=True)
    table[within] = table[within].astype(str)

    force_top, force_bottom, migration_norm = [], [], []
    for subject, rows in table.groupby("subject", sort=False):
        norm = normalized_migration(dict(zip(rows[within], rows["migration_mm"])), subject=subject, baseline=baseline)
        for row in rows.itertuples(index=False):
            who = f"{subject} trial {row.trial}"
            force_top.append(normalized_peak_force(peak_N=row.peak_top_N, f0_N=row.f0_top_N, subject=who, sensor="top"))
            force_bottom.append(
                normalized_peak_force(peak_N=row.peak_bottom_N, f0_N=row.f0_bottom_N, subject=who, sensor="bottom")
            )
            migration_norm.append(norm.get(getattr(row, within), math.nan))
    table["force_top_norm"] = force_top
    table["force_bottom_norm"] = force_bottom
    table["migration_norm"] = migration_norm
    return table.loc[:, ["subject", "trial", within, "f0_top_N", "f0_bottom_N", *METRIC_COLUMNS]]
