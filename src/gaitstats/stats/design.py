"""The repeated-measures design: validate a long table once and fix the complete-case subjects."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["RepeatedMeasures", "prepare_repeated_measures"]

_MAX_LISTED = 8  # rows or cells named in one message; more are only counted
_MAX_VALUES_SHOWN = 5  # non-numeric values quoted in one message


@dataclass(frozen=True, eq=False)
class RepeatedMeasures:
    """A validated, complete, balanced subject × condition table.

    Attributes
    ----------
    values : pandas.DataFrame, shape (n_subjects, n_conditions)
        The dependent variable, float, in the units of the input column.  Index: the
        subjects used (as strings), columns: the conditions (as strings) in analysis order.
    subject, within, dv : str
        Names of the subject, condition and dependent-variable columns of the input.
    dropped : dict of str to str
        Subjects left out listwise, each with the reason (which cells were missing).
    source : str
        Where the table came from (a file name), used in messages.
    """

    values: pd.DataFrame
    subject: str
    within: str
    dv: str
    dropped: dict[str, str] = field(default_factory=dict)
    source: str = "table"

    @property
    def conditions(self) -> tuple[str, ...]:
        """Condition labels in analysis order."""
        return tuple(self.values.columns)

    @property
    def subjects(self) -> tuple[str, ...]:
        """Subjects used in every test."""
        return tuple(self.values.index)

    @property
    def n_subjects(self) -> int:
        """Number of subjects used."""
        return len(self.values.index)


def _check_data(data):
    if not isinstance(data, RepeatedMeasures):
        raise TypeError(
            "expected the RepeatedMeasures returned by prepare_repeated_measures, "
            f"not {type(data).__name__}"
        )


def _format_cells(pairs, limit=_MAX_LISTED):
    text = ", ".join(f"{s}/{c}" for s, c in pairs[:limit])
    return text + (f" and {len(pairs) - limit} more" if len(pairs) > limit else "")


def prepare_repeated_measures(table, *, subject, within, dv, conditions=None, source="table"):
    """Validate a long table and return the complete-case subject × condition values.

    Parameters
    ----------
    table : pandas.DataFrame
        Long format: one row per subject and condition.  Other columns are ignored.
    subject, within, dv : str
        Column names of the subject identifier, the within-subject condition and the
        dependent variable (numeric, any unit; the unit is carried through unchanged).
    conditions : sequence of str, optional
        Conditions to analyse, in this order.  Rows of other conditions are ignored.
        Default: every condition, in order of first appearance.
    source : str, optional
        Name of the table's file, used in error and warning messages.

    Returns
    -------
    RepeatedMeasures
        Values of the subjects with every cell present and finite, and the subjects
        dropped listwise with the reason.

    Raises
    ------
    GaitDataError
        If a column is missing, a key is empty, the dependent variable is not numeric or
        infinite, a subject has more than one row for a condition, a requested condition
        is absent, or fewer than two conditions remain.

    Warns
    -----
    GaitDataWarning
        When subjects are dropped listwise; the message names them.

    Notes
    -----
    Listwise deletion keeps one subject set for Shapiro-Wilk, the ANOVA and the
    post-hoc tests, as a repeated-measures ANOVA needs every subject in every condition.
    """
    _check_columns(table, subject=subject, within=within, dv=dv, source=source)
    long = _numeric_long_table(table, subject=subject, within=within, dv=dv, source=source)
    # Subjects before filtering: a subject lacking all requested cells is dropped, not forgotten.
    subjects = list(pd.unique(long["subject"]))
    long, levels = _select_conditions(long, conditions, within=within, source=source)
    _check_one_row_per_cell(long, subject=subject, within=within, source=source)
    wide, dropped = _wide_complete_cases(long, subjects=subjects, levels=levels, dv=dv)
    if dropped:
        warnings.warn(
            f"{source}: dropped {len(dropped)} subject(s) listwise for missing cells: "
            + "; ".join(f"{s} ({r})" for s, r in dropped.items()),
            GaitDataWarning,
            stacklevel=2,
        )
    values = wide.drop(index=list(dropped)).astype(float)
    values.index.name = subject
    values.columns.name = within
    return RepeatedMeasures(
        values=values, subject=subject, within=within, dv=dv, dropped=dropped, source=source
    )


def _check_columns(table, *, subject, within, dv, source):
    """Raise unless ``table`` is a non-empty DataFrame with three distinct, present key columns."""
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"table must be a pandas DataFrame, not {type(table).__name__}")
    names = {"subject": subject, "within": within, "dv": dv}
    if len(set(names.values())) < 3:
        raise GaitDataError(f"{source}: the subject, within and dv columns must differ; got {names}.")
    missing = [col for col in names.values() if col not in table.columns]
    if missing:
        raise GaitDataError(
            f"{source}: no column {missing}. Expected subject={subject!r}, within={within!r} "
            f"and dv={dv!r}; found {list(map(str, table.columns))}. "
            "Pass the right names with --subject/--within/--dv."
        )
    if table.empty:
        raise GaitDataError(f"{source}: the table has no rows; expected one row per subject and condition.")
    for role in ("subject", "within"):
        empty = table[names[role]].isna()
        if empty.any():
            rows = [int(i) for i in np.flatnonzero(empty.to_numpy())[:_MAX_LISTED]]
            raise GaitDataError(
                f"{source}: column {names[role]!r} is empty in data row(s) {rows} (0-based); "
                "every row needs a subject and a condition."
            )


def _numeric_long_table(table, *, subject, within, dv, source):
    """Return columns subject, condition (str), raw and value (float); raise on text or infinite values."""
    long = pd.DataFrame(
        {
            "subject": table[subject].astype(str).to_numpy(),
            "condition": table[within].astype(str).to_numpy(),
            "raw": table[dv].to_numpy(),
        }
    )
    long["value"] = pd.to_numeric(long["raw"], errors="coerce").astype(float)
    not_numeric = long["value"].isna() & long["raw"].notna()
    if not_numeric.any():
        bad = long[not_numeric]
        shown = ", ".join(
            f"{s}/{c}: {r!r}"
            for s, c, r in bad[["subject", "condition", "raw"]].to_numpy()[:_MAX_VALUES_SHOWN]
        )
        raise GaitDataError(
            f"{source}: column {dv!r} must be numeric; found {shown}. "
            "Leave a missing value empty (NaN) instead."
        )
    infinite = np.isinf(long["value"].to_numpy())
    if infinite.any():
        cells = list(map(tuple, long.loc[infinite, ["subject", "condition"]].to_numpy()))
        raise GaitDataError(f"{source}: column {dv!r} is infinite for {_format_cells(cells)}.")
    return long


def _select_conditions(long, conditions, *, within, source):
    """Return the rows of the requested conditions and the condition levels in analysis order."""
    present = list(pd.unique(long["condition"]))
    if conditions is None:
        levels = present
    else:
        levels = [str(c) for c in conditions]
        absent = [c for c in levels if c not in present]
        if absent:
            raise GaitDataError(
                f"{source}: condition(s) {absent} not found in column {within!r}; found {present}."
            )
        if len(set(levels)) != len(levels):
            raise GaitDataError(f"{source}: conditions {levels} list a condition twice.")
        long = long[long["condition"].isin(levels)]
    if len(levels) < 2:
        raise GaitDataError(
            f"{source}: column {within!r} has {len(levels)} condition(s) {levels}; "
            "a repeated-measures comparison needs at least 2."
        )
    return long, levels


def _check_one_row_per_cell(long, *, subject, within, source):
    counts = long.groupby(["subject", "condition"], sort=False).size()
    repeated = counts[counts > 1]
    if not repeated.empty:
        cells = [f"{s}/{c} ({n} rows)" for (s, c), n in repeated.items()]
        raise GaitDataError(
            f"{source}: {len(cells)} subject × condition cell(s) have more than one row: "
            f"{', '.join(cells[:_MAX_LISTED])}{' ...' if len(cells) > _MAX_LISTED else ''}. "
            f"Expected one row per {subject!r} and {within!r}; average repeated trials before the statistics."
        )


def _wide_complete_cases(long, *, subjects, levels, dv):
    """Return the subject × condition values and, per incomplete subject, why it is dropped."""
    wide = long.pivot(index="subject", columns="condition", values="value")
    wide = wide.reindex(index=subjects, columns=levels)
    has_row = long.assign(one=1).pivot(index="subject", columns="condition", values="one")
    has_row = has_row.reindex(index=subjects, columns=levels).notna()

    dropped = {}
    for subj in subjects:
        no_row = [c for c in levels if not has_row.at[subj, c]]
        nan_value = [c for c in levels if has_row.at[subj, c] and np.isnan(wide.at[subj, c])]
        reasons = []
        if no_row:
            reasons.append(f"no row for condition(s) {', '.join(no_row)}")
        if nan_value:
            reasons.append(f"{dv} is missing (NaN) for condition(s) {', '.join(nan_value)}")
        if reasons:
            dropped[subj] = "; ".join(reasons)
    return wide, dropped
