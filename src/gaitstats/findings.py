"""The dissertation's findings about its figures, checked against the results tables of a run.

``gaitstats/data/thesis_findings.yaml`` lists every statement the dissertation makes about
figures 3.3, 3.7-3.9, 4.5-4.8 and 5.8 and their statistics (directions, orderings, curve
features, standard deviations, p-values and their significance classes, Shapiro-Wilk
results, Lyapunov exponents, cycle counts and speeds), each with its section and line in
the dissertation and a machine-readable ``check``.  :func:`evaluate_findings` evaluates
the checks on the tables of one run and returns one row per finding: the thesis value,
this run's value and whether the finding holds (``None`` when it cannot be measured or
its table is absent, with the reason).

Check types (``check.type``)
    ``compare``     every value of selection ``a`` is ``greater`` / ``less`` than every
                    value of ``b`` (directions by sign; ``paired: true`` compares the
                    values of the same group, e.g. the same subject, instead);
    ``threshold``   every value of a selection lies within ``min`` / ``max`` (or
                    ``equals``);
    ``monotonic``   the values of a selection grouped ``per`` a column rise (or fall)
                    strictly along ``order``;
    ``levels``      the distinct values of a column equal a list;
    ``p_value``     a p-value of an RM-ANOVA, Fisher LSD or Shapiro-Wilk table agrees
                    with the thesis: the same significance class (``**`` p < 0.005,
                    ``*`` p < 0.05, ``n.s.``) and, where ``factor`` is set, within that
                    factor of the thesis p; a post-hoc check can also state the
                    direction of the difference;
    ``lyapunov_ci`` the thesis exponent lies inside the run's 95 % confidence interval;
    ``all``         every check of a list holds;
    ``same_as``     the finding restates other findings (ids) and holds when they do.

A selection names its table (``metrics``, ``curves``, ``lyapunov``, ``cycles``,
``anova``, ``posthoc``, ``shapiro``), ``study``, row filter ``where`` (a list value means
"one of"), ``metric`` or ``signal`` and ``field``; on curves a ``window_pct`` and a
``reduce`` (:data:`CURVE_REDUCERS`); ``per`` gives one value per level of a column;
``aggregate`` combines several rows of a group; ``scale`` multiplies (``-1`` turns the
most negative ankle angle into a plantarflexion magnitude).

Notes
-----
The dissertation is N. Anil Kumar, *Towards better user customization of lower-limb
assistive devices*, Texas A&M University, 2021; the significance classes are those of
its figure 5.8 (§5.5), :func:`gaitstats.stats.significance.significance_mark`.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.stats.significance import significance_mark

__all__ = [
    "CHECK_TYPES",
    "CURVE_REDUCERS",
    "FINDINGS_RESOURCE",
    "NOT_SIGNIFICANT",
    "describe_check",
    "evaluate_check",
    "evaluate_findings",
    "findings_markdown",
    "findings_sha256",
    "input_tables",
    "load_findings",
    "p_value_agrees",
    "read_tables",
    "significance_class",
    "summary",
    "table_key",
]

#: Package resource holding the list of findings.
FINDINGS_RESOURCE = "data/thesis_findings.yaml"
#: The class of a p-value at or above 0.05.
NOT_SIGNIFICANT = "n.s."
#: Reducers of a curve window (one value per trial).
CURVE_REDUCERS = ("mean", "max", "min", "argmax", "argmin", "max_abs", "max_abs_step", "max_drop",
                  "first_up_crossing")
_AGGREGATES = ("one", "mean", "min", "max", "sd", "range", "count")
_STATS_TABLES = ("anova", "posthoc", "shapiro")
_TABLES = ("metrics", "curves", "lyapunov", "cycles") + _STATS_TABLES
_REQUIRED = ("id", "figure", "section", "line", "claim", "quantity")


class _Absent(Exception):
    """A table or the rows a check needs are not in this run (the check gives None)."""


# ---------------------------------------------------------------------------------------------
# the list


def load_findings(path: Path | None = None) -> list[dict]:
    """Read and check the list of findings.

    Parameters
    ----------
    path : Path, optional
        A YAML file in the format of ``gaitstats/data/thesis_findings.yaml``; the bundled
        list when omitted.

    Returns
    -------
    list of dict
        One dict per finding, in the file's order.

    Raises
    ------
    GaitDataError
        If an entry lacks a required key, repeats an id, has an unknown check type, or a
        ``same_as`` names an unknown id.
    """
    from gaitstats.schema import load_resource, load_yaml

    if path is None:
        source = f"gaitstats/{FINDINGS_RESOURCE}"
        data = load_resource(FINDINGS_RESOURCE)   # libyaml: 0.16 -> 0.03 s
    else:
        source = str(path)
        data = load_yaml(Path(path))
    entries = data.get("findings") if isinstance(data, dict) else None
    if not isinstance(entries, list):
        raise GaitDataError(f"{source}: expected a mapping with a list under 'findings'; found {type(data).__name__}.")
    ids = set()
    for i, entry in enumerate(entries):
        name = entry.get("id", "no id") if isinstance(entry, dict) else repr(entry)
        where = f"{source}: finding {i + 1} ({name})"
        if not isinstance(entry, dict):
            raise GaitDataError(f"{where}: expected a mapping.")
        missing = [k for k in _REQUIRED if k not in entry]
        if missing:
            raise GaitDataError(f"{where}: missing {missing}. Each finding needs {list(_REQUIRED)}.")
        if entry["id"] in ids:
            raise GaitDataError(f"{where}: id {entry['id']!r} is used twice; ids must be unique.")
        ids.add(entry["id"])
        if entry.get("measurable", True):
            if "check" not in entry:
                raise GaitDataError(f"{where}: a measurable finding needs a 'check' (or measurable: false and a reason).")
            _check_types(entry["check"], where)
        elif not entry.get("reason"):
            raise GaitDataError(f"{where}: measurable: false needs a 'reason'.")
    for entry in entries:
        for ref in _same_as_ids(entry.get("check")):
            if ref not in ids:
                raise GaitDataError(f"{source}: finding {entry['id']}: same_as names unknown id {ref!r}.")
    return entries


def _check_types(check: Any, where: str) -> None:
    if not isinstance(check, dict) or check.get("type") not in CHECK_TYPES:
        raise GaitDataError(f"{where}: check type must be one of {sorted(CHECK_TYPES)}; found {check!r:.80}.")
    for sub in check.get("checks", []) if check["type"] == "all" else []:
        _check_types(sub, where)


def _same_as_ids(check: Any) -> list[str]:
    if not isinstance(check, dict):
        return []
    if check.get("type") == "same_as":
        ids = check.get("ids", check.get("id"))
        return [ids] if isinstance(ids, str) else list(ids or [])
    return [i for sub in check.get("checks", []) for i in _same_as_ids(sub)]


def findings_sha256(path: Path | None = None) -> str:
    """Return the SHA-256 of the findings list (a rule param, so editing the list re-runs its step).

    Parameters
    ----------
    path : Path, optional
        The YAML file; the bundled list when omitted.

    Returns
    -------
    str
        64 hexadecimal digits.
    """
    if path is None:
        data = resources.files("gaitstats").joinpath(FINDINGS_RESOURCE).read_bytes()
    else:
        data = Path(path).read_bytes()
    return hashlib.sha256(data).hexdigest()


# ---------------------------------------------------------------------------------------------
# the tables of a run


def table_key(path: str | Path) -> str | None:
    """Return the key under which a results file is evaluated, or None if no check reads it.

    ``results/metrics/<study>.csv`` -> ``metrics/<study>`` (likewise ``curves``,
    ``lyapunov``); ``results/stats/<study>/<metric>.csv`` -> ``anova/<study>/<metric>``
    (``.posthoc.csv``, ``.shapiro.csv`` -> ``posthoc/...``, ``shapiro/...``);
    ``results/cycles/<subject>/<trial>.table.csv`` -> ``cycles`` (one table for all
    studies; the rows carry their study).

    Parameters
    ----------
    path : str or Path
        A file the workflow writes.

    Returns
    -------
    str or None

    Examples
    --------
    >>> table_key("results/metrics/brace.csv"), table_key("results/metrics/BR01/brace_sa.csv")
    ('metrics/brace', None)
    >>> table_key("results/stats/brace/migration_norm.posthoc.csv")
    'posthoc/brace/migration_norm'
    """
    parts = PurePosixPath(Path(path).as_posix()).parts
    if len(parts) < 2:
        return None
    name = parts[-1]
    if parts[-2] in ("metrics", "curves", "lyapunov") and name.endswith(".csv") and name.count(".") == 1:
        return f"{parts[-2]}/{name[:-4]}"
    if len(parts) >= 3 and parts[-3] == "stats" and name.endswith(".csv"):
        stem = name[:-4]
        for kind in ("posthoc", "shapiro"):
            if stem.endswith(f".{kind}"):
                return f"{kind}/{parts[-2]}/{stem[: -len(kind) - 1]}"
        return None if "." in stem else f"anova/{parts[-2]}/{stem}"
    if len(parts) >= 3 and parts[-3] == "cycles" and name.endswith(".table.csv"):
        return "cycles"
    return None


def input_tables(paths: Sequence[str]) -> list[str]:
    """Return the files among ``paths`` that the findings are evaluated on (see :func:`table_key`).

    Parameters
    ----------
    paths : sequence of str
        Files a run writes.

    Returns
    -------
    list of str
        The result tables, in the given order.
    """
    return [p for p in paths if table_key(p) is not None]


def read_tables(paths: Sequence[str | Path]) -> dict[str, pd.DataFrame]:
    """Read the result tables of a run, keyed as :func:`table_key` names them.

    Parameters
    ----------
    paths : sequence of str or Path
        Result files (others are ignored).

    Returns
    -------
    dict of str to DataFrame
        The per-trial cycle tables are concatenated under ``cycles``.
    """
    tables: dict[str, pd.DataFrame] = {}
    cycles = []
    for path in paths:
        key = table_key(path)
        if key is None:
            continue
        table = pd.read_csv(path)
        if key == "cycles":
            cycles.append(table)
        else:
            tables[key] = table
    if cycles:
        tables["cycles"] = pd.concat(cycles, ignore_index=True)
    return tables


# ---------------------------------------------------------------------------------------------
# p-values


def significance_class(p: float | None) -> str | None:
    """Return the significance class of a p-value: ``"**"`` (p < 0.005), ``"*"`` (p < 0.05) or ``"n.s."``.

    Parameters
    ----------
    p : float or None
        A p-value; None or NaN gives None.

    Returns
    -------
    str or None

    Notes
    -----
    The marks of dissertation figure 5.8 (§5.5).

    Examples
    --------
    >>> significance_class(0.0043), significance_class(0.022), significance_class(0.325)
    ('**', '*', 'n.s.')
    """
    mark = significance_mark(p)
    if p is None or (isinstance(p, float) and math.isnan(p)):
        return None
    return mark or NOT_SIGNIFICANT


def p_value_agrees(run_p: float, *, thesis_p: float | None, classes: Sequence[str],
                   factor: float | None = 3.0) -> tuple[bool, str]:
    """Whether a run's p-value agrees with the thesis: same class and, if ``factor`` is set, within it.

    Parameters
    ----------
    run_p : float
        This run's p-value.
    thesis_p : float or None
        The published p-value (None when the thesis gives only the class).
    classes : sequence of str
        The accepted significance classes (usually the class of ``thesis_p``).
    factor : float or None
        The run's p must lie in [thesis_p / factor, thesis_p * factor]; None: class only.

    Returns
    -------
    (bool, str)
        Whether it agrees, and why not (empty when it does).

    Examples
    --------
    >>> p_value_agrees(0.01, thesis_p=0.022, classes=["*"])
    (True, '')
    >>> p_value_agrees(0.0015, thesis_p=0.022, classes=["*"])[0]
    False
    """
    problems = []
    run_class = significance_class(run_p)
    if run_class not in classes:
        problems.append(f"class {run_class} instead of {'/'.join(classes)}")
    if factor is not None and thesis_p is not None:
        ratio = run_p / thesis_p
        if not (1.0 / factor <= ratio <= factor):
            problems.append(f"{ratio:.3g} x the thesis p (allowed 1/{factor:g}-{factor:g})")
    return (not problems, "; ".join(problems))


# ---------------------------------------------------------------------------------------------
# selections


def _fmt(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        return f"{value:.4g}"
    return str(value)


def _key(value: Any) -> str:
    """A group label: 5.0 -> '5', 0.54 -> '0.54', 'A' -> 'A'."""
    if isinstance(value, (float, np.floating)) and float(value).is_integer():
        return str(int(value))
    return _fmt(value)


def _where_text(where: Mapping | None) -> str:
    if not where:
        return ""
    return ", ".join(f"{k}={'/'.join(map(str, v)) if isinstance(v, list) else v}" for k, v in where.items())


def _label(sel: Mapping) -> str:
    return str(sel.get("label") or _where_text(sel.get("where")) or sel.get("study", "value"))


def _table(tables: Mapping[str, pd.DataFrame], sel: Mapping) -> tuple[pd.DataFrame, str]:
    kind, study = sel.get("table"), sel.get("study")
    if kind not in _TABLES:
        raise GaitDataError(f"selection {dict(sel)}: table must be one of {list(_TABLES)}.")
    if kind in _STATS_TABLES:
        key, name = f"{kind}/{study}/{sel['metric']}", f"results/stats/{study}/{sel['metric']}"
        name += ".csv" if kind == "anova" else f".{kind}.csv"
    elif kind == "cycles":
        key, name = "cycles", "results/cycles/*/*.table.csv"
    else:
        key, name = f"{kind}/{study}", f"results/{kind}/{study}.csv"
    if key not in tables:
        raise _Absent(f"{name} is not in this run")
    table = tables[key]
    if kind == "cycles":
        if "study" not in table.columns:
            raise _Absent(f"{name} has no study column")
        table = table[table["study"] == study]
        if table.empty:
            raise _Absent(f"{name}: no cycles of study {study}")
    return table, name


def _matches(column: pd.Series, wanted: Sequence) -> np.ndarray:
    """Which values of ``column`` are one of ``wanted``: numbers by ``np.isclose``, anything else as text."""
    if pd.api.types.is_numeric_dtype(column):
        numbers = column.to_numpy(dtype=float, na_value=np.nan)   # also nullable (Int64, boolean) columns
        return np.isclose(numbers[:, None], np.asarray(wanted, dtype=float)).any(axis=1)
    return column.astype(str).isin([str(v) for v in wanted]).to_numpy()


def _filter(table: pd.DataFrame, sel: Mapping, name: str) -> pd.DataFrame:
    """The rows of ``table`` the selection's ``where`` (and ``metric`` / ``signal``) keep."""
    where = dict(sel.get("where") or {})
    if "metric" in sel and sel.get("table") == "metrics" and "metric" in table.columns:
        where["metric"] = sel["metric"]
    if "signal" in sel:
        where["signal"] = sel["signal"]
    keep = np.ones(len(table), dtype=bool)
    for column, wanted in where.items():
        if column not in table.columns:
            raise _Absent(f"{name} has no column {column!r}")
        keep &= _matches(table[column], wanted if isinstance(wanted, list) else [wanted])
    if not keep.any():
        raise _Absent(f"{name}: no rows with {_where_text(where)}")
    return table[keep]


def _numbers(rows: pd.DataFrame, column: str, name: str) -> np.ndarray:
    """The floats of ``column``: a numeric column's values, or text that reads as numbers.

    Missing values are NaN.  A column that is not numeric as a whole (e.g. the object column that
    concatenating an empty cycle table gives) is read row by row, as ``Series.astype(float)`` reads it;
    a value that is not a number is refused, naming the column.
    """
    if column not in rows.columns:
        raise _Absent(f"{name} has no column {column!r}")
    values = rows[column]
    if pd.api.types.is_numeric_dtype(values):
        return values.to_numpy(dtype=float, na_value=np.nan)   # also nullable (Int64, boolean) columns
    present = values.notna().to_numpy()
    out = np.full(len(values), np.nan)
    try:
        out[present] = values[present].astype(float).to_numpy()
    except (TypeError, ValueError):
        bad = next(v for v in values[present] if not _reads_as_number(v))
        raise GaitDataError(f"{name}: column {column!r} holds {bad!r} where a check needs numbers.") from None
    return out


def _reads_as_number(value: Any) -> bool:
    try:
        float(value)
    except (TypeError, ValueError):
        return False
    return True


def _reduce_curve(pct: np.ndarray, values: np.ndarray, how: str, level: float) -> float:
    if how == "mean":
        return float(np.mean(values))
    if how == "max":
        return float(np.max(values))
    if how == "min":
        return float(np.min(values))
    if how == "argmax":
        return float(pct[int(np.argmax(values))])
    if how == "argmin":
        return float(pct[int(np.argmin(values))])
    if how == "max_abs":
        return float(np.max(np.abs(values)))
    if how == "max_abs_step":
        return float(np.max(np.abs(np.diff(values)))) if len(values) > 1 else 0.0
    if how == "max_drop":   # the largest fall below an earlier value: 0 for a curve that never decreases
        return float(np.max(np.maximum.accumulate(values) - values))
    if how == "first_up_crossing":   # first rise through `level`, linearly interpolated; NaN when none
        below = values < level
        for i in range(1, len(values)):
            if below[i - 1] and not below[i]:
                frac = (level - values[i - 1]) / (values[i] - values[i - 1])
                return float(pct[i - 1] + frac * (pct[i] - pct[i - 1]))
        return math.nan
    raise GaitDataError(f"curve reduce must be one of {list(CURVE_REDUCERS)}; found {how!r}.")


def _aggregate(values: np.ndarray, how: str, what: str) -> float:
    """One number from a group's values (floats; missing values left out)."""
    values = values[~np.isnan(values)]
    if len(values) == 0:
        raise _Absent(f"{what}: no values")
    if how == "one":
        if len(values) != 1:
            raise GaitDataError(f"{what}: {len(values)} rows where one was expected; add 'per' or 'aggregate'.")
        return float(values[0])
    if how == "count":
        return float(len(values))
    if how == "range":
        return float(values.max() - values.min())
    if how == "sd":
        return float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
    return float(getattr(np, how)(values))   # mean, min, max


def _values(tables: Mapping[str, pd.DataFrame], sel: Mapping) -> pd.Series:
    """One number per group of the selection (group ``per``, or a single group ``all``)."""
    table, name = _table(tables, sel)
    rows = _filter(table, sel, name)
    per = sel.get("per")
    if per is not None and per not in rows.columns:
        raise _Absent(f"{name} has no column {per!r}")
    if sel["table"] == "curves":
        values = _curve_values(rows, sel, name)
    else:
        values = _row_values(rows, sel, name)
    return values * float(sel.get("scale", 1.0))


def _curve_values(rows: pd.DataFrame, sel: Mapping, name: str) -> pd.Series:
    """The selection's ``reduce`` of each curve over its ``window_pct``: one value per ``per`` group, or ``all``."""
    per = sel.get("per")
    lo, hi = sel.get("window_pct", [0, 100])
    pct = _numbers(rows, "cycle_pct", name)
    inside = (pct >= lo) & (pct <= hi)
    if not inside.any():
        raise _Absent(f"{name}: no points in {lo}-{hi} %")
    rows = rows[inside]
    by = [per] if per else []   # one curve per group: a trial's two sides are two curves
    by += [c for c in ("subject", "trial", "side") if c in rows.columns and c != per]
    points = rows[by].assign(_pct=pct[inside], _value=_numbers(rows, sel.get("field", "mean"), name))
    how, level = sel.get("reduce", "mean"), float(sel.get("level", 0.0))
    reduced = {}
    for group, curve in points.groupby(by, sort=False) if by else [((), points)]:
        curve = curve.sort_values("_pct", kind="stable")
        # a check reads one curve per group: this run's data holding more (e.g. both sides of a
        # trial) makes it unmeasurable here, said in its note, not a number of mixed curves
        if (np.diff(curve["_pct"].to_numpy()) == 0).any():
            raise _Absent(f"{name}: several points at one cycle_pct in the curve of {dict(zip(by, group))}; "
                          "the check reads one curve per group")
        value = _reduce_curve(curve["_pct"].to_numpy(), curve["_value"].to_numpy(), how, level)
        key = group[0] if per else "all"
        if key in reduced:
            raise _Absent(f"{name}: several curves (trials or sides) for {per or 'the selection'}={_key(key)}; "
                          "the check reads one")
        reduced[key] = value
    return pd.Series(reduced, dtype=float)


def _row_values(rows: pd.DataFrame, sel: Mapping, name: str) -> pd.Series:
    """The selection's ``aggregate`` of its ``field``: one value per ``per`` group, or ``all``."""
    kind, per, how = sel["table"], sel.get("per"), sel.get("aggregate", "one")
    if kind == "cycles" and sel.get("first_cycles") is not None:
        rows = _first_cycles(rows, int(sel["first_cycles"]), name)
    if kind == "cycles" and how == "one":
        raise GaitDataError(f"{name}: a cycles selection needs an 'aggregate' (e.g. sd).")
    field = sel.get("field", "mean" if kind == "metrics" else "p")
    rows = rows.assign(_value=_numbers(rows, field, name))
    if how not in _AGGREGATES:
        raise GaitDataError(f"aggregate must be one of {list(_AGGREGATES)}; found {how!r}.")
    if not per:
        return pd.Series({"all": _aggregate(rows["_value"].to_numpy(), how, f"{name} ({_label(sel)})")}, dtype=float)
    return pd.Series({key: _aggregate(group.to_numpy(), how, f"{name} {per}={key}")
                      for (key,), group in rows.groupby([per], sort=False)["_value"]}, dtype=float)


def _first_cycles(rows: pd.DataFrame, n_cycles: int, name: str) -> pd.DataFrame:
    """The first ``n_cycles`` cycles of each trial that are not outliers, in table order."""
    if "outlier" in rows.columns:
        rows = rows[~rows["outlier"].to_numpy().astype(bool)]
    for column in ("subject", "trial"):
        if column not in rows.columns:
            raise _Absent(f"{name} has no column {column!r}")
    return rows.groupby(["subject", "trial"], sort=False).head(n_cycles)


def _values_text(sel: Mapping, values: pd.Series) -> str:
    if list(values.index) == ["all"]:
        return f"{_label(sel)}: {_fmt(values.iloc[0])}"
    return f"{_label(sel)}: " + ", ".join(f"{_key(k)} {_fmt(v)}" for k, v in values.items())


# ---------------------------------------------------------------------------------------------
# checks


_RELATION = {"greater": ">", "less": "<"}


def _compare(check: Mapping, tables: Mapping) -> tuple[str, str, bool]:
    rel = check["relation"]
    if rel not in _RELATION:
        raise GaitDataError(f"compare relation must be greater or less; found {rel!r}.")
    a, b = _values(tables, check["a"]), _values(tables, check["b"])
    thesis = f"{_label(check['a'])} {_RELATION[rel]} {_label(check['b'])}"
    run = f"{_values_text(check['a'], a)}; {_values_text(check['b'], b)}"
    if a.isna().any() or b.isna().any():
        raise _Absent(f"a value is undefined ({run})")
    if check.get("paired"):
        common = a.index.intersection(b.index)
        if common.empty:
            raise _Absent("no group in both selections")
        diff = a[common] - b[common]
        holds = bool((diff > 0).all() if rel == "greater" else (diff < 0).all())
    else:
        holds = bool(a.min() > b.max()) if rel == "greater" else bool(a.max() < b.min())
    return thesis, run, holds


def _threshold(check: Mapping, tables: Mapping) -> tuple[str, str, bool]:
    sel = check["value"]
    values = _values(tables, sel)
    if "equals" in check:
        lo = hi = float(check["equals"])
        thesis = f"{_label(sel)} = {_fmt(check['equals'])}"
    else:
        lo, hi = float(check.get("min", -math.inf)), float(check.get("max", math.inf))
        bounds = [f">= {_fmt(lo)}" if "min" in check else "", f"<= {_fmt(hi)}" if "max" in check else ""]
        thesis = f"{_label(sel)} " + " and ".join(b for b in bounds if b)
    tol = float(check.get("tolerance", 1e-9))
    if values.isna().any():
        raise _Absent(f"a value is undefined ({_values_text(sel, values)})")
    holds = bool(((values >= lo - tol) & (values <= hi + tol)).all())
    return thesis, _values_text(sel, values), holds


def _monotonic(check: Mapping, tables: Mapping) -> tuple[str, str, bool]:
    sel = check["value"]
    values = _values(tables, sel)
    order = list(check["order"])
    index = {float(k) if isinstance(k, (int, float, np.number)) else k: v for k, v in values.items()}
    wanted = [float(k) if isinstance(k, (int, float)) else k for k in order]
    missing = [k for k in wanted if k not in index]
    if missing:
        raise _Absent(f"no value for {sel.get('per')}={missing}")
    seq = np.array([index[k] for k in wanted], dtype=float)
    rising = check.get("direction", "increasing") == "increasing"
    steps = np.diff(seq)
    holds = bool((steps > 0).all() if rising else (steps < 0).all())
    arrow = " < " if rising else " > "
    thesis = f"{_label(sel)} {'rises' if rising else 'falls'} along {sel.get('per')} " + arrow.join(map(str, order))
    run = f"{_label(sel)}: " + ", ".join(f"{_key(k)} {_fmt(index[k])}" for k in wanted)
    return thesis, run, holds


def _levels(check: Mapping, tables: Mapping) -> tuple[str, str, bool]:
    sel = check["value"]
    table, name = _table(tables, sel)
    rows = _filter(table, sel, name)
    column = sel["field"]
    if column not in rows.columns:
        raise _Absent(f"{name} has no column {column!r}")
    found = sorted(set(rows[column].tolist()))
    wanted = sorted(set(check["expected"]))
    close = len(found) == len(wanted) and all(
        (np.isclose(float(f), float(w)) if isinstance(w, (int, float)) else str(f) == str(w))
        for f, w in zip(found, wanted))
    return (f"{_label(sel)}: {column} " + ", ".join(_key(w) for w in wanted),
            f"{_label(sel)}: {column} " + ", ".join(_key(f) for f in found), bool(close))


def _p_value(check: Mapping, tables: Mapping) -> tuple[str, str, bool]:
    kind = check["source"]
    sel = {"table": kind, "study": check["study"], "metric": check["metric"]}
    table, name = _table(tables, sel)
    sign = 1.0
    if kind == "posthoc":
        first, second = check["contrast"]
        fwd = table[(table["condition_a"] == first) & (table["condition_b"] == second)]
        back = table[(table["condition_a"] == second) & (table["condition_b"] == first)]
        rows, sign = (fwd, 1.0) if not fwd.empty else (back, -1.0)
        what = f"{first} vs {second}"
    elif kind == "shapiro":
        rows, what = table[table["label"].astype(str) == str(check["label"])], f"{check['label']}"
    else:
        rows, what = table, "RM-ANOVA"
    if rows.empty:
        raise _Absent(f"{name}: no row for {what}")
    row = rows.iloc[0]
    run_p = float(row["p"]) if pd.notna(row["p"]) else math.nan
    if math.isnan(run_p):
        raise _Absent(f"{name}: p of {what} not computed ({row.get('status', '')})")
    thesis_p = check.get("p")
    classes = check.get("class", significance_class(thesis_p) if thesis_p is not None else None)
    classes = [classes] if isinstance(classes, str) else list(classes)
    default_factor = None if kind == "shapiro" else 3.0
    factor = check.get("factor", default_factor)
    holds, why = p_value_agrees(run_p, thesis_p=thesis_p, classes=classes, factor=factor)
    thesis = f"{check['metric']} {what}: " + (f"p = {_fmt(thesis_p)} " if thesis_p is not None else "")
    thesis += f"({'/'.join(classes)})"
    run = f"{check['metric']} {what}: p = {_fmt(run_p)} ({significance_class(run_p)})"
    if "direction" in check:
        diff = sign * float(row["estimate"])
        rel = check["direction"]
        thesis += f", {first} {_RELATION[rel]} {second}"
        run += f", {first} - {second} = {_fmt(diff)}"
        if (diff > 0) != (rel == "greater"):
            holds, why = False, "; ".join(w for w in (why, "direction reversed") if w)
    if why:
        run += f" [{why}]"
    return thesis, run, holds


def _lyapunov_ci(check: Mapping, tables: Mapping) -> tuple[str, str, bool]:
    sel = {"table": "lyapunov", "study": check["study"], "where": check.get("where"), "label": check.get("label")}
    table, name = _table(tables, sel)
    rows = _filter(table, sel, name)
    if len(rows) != 1:
        raise GaitDataError(f"{name}: {len(rows)} rows for {_where_text(check.get('where'))}; expected one.")
    row = rows.iloc[0]
    lo, hi, est = float(row["ci95_low"]), float(row["ci95_high"]), float(row["exponent_per_cycle"])
    value = float(check["value"])
    return (f"{_label(sel)}: {_fmt(value)} per cycle",
            f"{_label(sel)}: {_fmt(est)} per cycle, 95 % CI [{_fmt(lo)}, {_fmt(hi)}]",
            bool(lo <= value <= hi))


def _all(check: Mapping, tables: Mapping, results: Mapping) -> tuple[str, str, bool | None, str]:
    parts = [evaluate_check(sub, tables, results=results) for sub in check["checks"]]
    holds = _combine([p["holds"] for p in parts])
    notes = "; ".join(p["note"] for p in parts if p["note"])
    return (" and ".join(p["thesis"] for p in parts), " | ".join(p["run"] for p in parts if p["run"]), holds, notes)


def _combine(values: Sequence[bool | None]) -> bool | None:
    if any(v is False for v in values):
        return False
    if any(v is None for v in values):
        return None
    return True


_SIMPLE = {"compare": _compare, "threshold": _threshold, "monotonic": _monotonic, "levels": _levels,
           "p_value": _p_value, "lyapunov_ci": _lyapunov_ci}
#: Every check type :func:`evaluate_check` knows.
CHECK_TYPES = frozenset(_SIMPLE) | {"all", "same_as"}


def evaluate_check(check: Mapping, tables: Mapping[str, pd.DataFrame], *,
                   results: Mapping[str, Mapping] | None = None) -> dict:
    """Evaluate one check on the tables of a run.

    Parameters
    ----------
    check : mapping
        A ``check`` of the findings list (module docstring).
    tables : mapping of str to DataFrame
        The run's tables, keyed as :func:`table_key` names them.
    results : mapping, optional
        Results of findings evaluated before (id -> row), for ``same_as``.

    Returns
    -------
    dict
        ``thesis`` and ``run`` (text), ``holds`` (True, False, or None when a table or
        the rows it needs are absent) and ``note`` (why it is None or does not hold).

    Raises
    ------
    GaitDataError
        If the check is malformed (unknown type, reducer or aggregate; an ambiguous selection).
    """
    kind = check.get("type")
    if kind == "same_as":
        ids = _same_as_ids(check)
        rows = [(results or {}).get(i) for i in ids]
        if any(r is None for r in rows):
            return {"thesis": ", ".join(ids), "run": "", "holds": None,
                    "note": f"same_as {ids}: evaluate those findings first"}
        held = _combine([r["holds"] for r in rows])
        return {"thesis": "as " + ", ".join(ids), "run": "; ".join(f"{i}: {r['holds']}" for i, r in zip(ids, rows)),
                "holds": held, "note": ""}
    if kind == "all":
        thesis, run, holds, note = _all(check, tables, results or {})
        return {"thesis": thesis, "run": run, "holds": holds, "note": note}
    if kind not in _SIMPLE:
        raise GaitDataError(f"check type must be one of {sorted(CHECK_TYPES)}; found {kind!r}.")
    try:
        thesis, run, holds = _SIMPLE[kind](check, tables)
    except _Absent as absent:
        return {"thesis": describe_check(check), "run": "", "holds": None, "note": str(absent)}
    return {"thesis": thesis, "run": run, "holds": holds, "note": "" if holds else "does not hold"}


def evaluate_findings(findings: Sequence[Mapping], tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Evaluate every finding on the tables of a run.

    Parameters
    ----------
    findings : sequence of mapping
        The list of :func:`load_findings`.
    tables : mapping of str to DataFrame
        The run's tables (:func:`read_tables`).

    Returns
    -------
    DataFrame
        One row per finding, in list order: ``id, figure, section, line, claim, thesis,
        this_run, holds, note``; ``holds`` is True, False or None (not measurable, or its
        table absent: ``note`` says which).
    """
    results: dict[str, dict] = {}
    # same_as rows refer to others, possibly later in the list: evaluate the rest first (sorted is stable)
    for finding in sorted(findings, key=lambda f: bool(_same_as_ids(f.get("check")))):
        if not finding.get("measurable", True):
            result = {"thesis": str(finding.get("thesis", "")), "run": "", "holds": None,
                      "note": f"not measurable: {finding['reason']}"}
        else:
            result = evaluate_check(finding["check"], tables, results=results)
        results[finding["id"]] = result
    rows = []
    for finding in findings:
        result = results[finding["id"]]
        rows.append({"id": finding["id"], "figure": str(finding["figure"]), "section": str(finding["section"]),
                     "line": int(finding["line"]), "claim": finding["claim"], "thesis": result["thesis"],
                     "this_run": result["run"], "holds": result["holds"], "note": result["note"]})
    table = pd.DataFrame(rows, columns=["id", "figure", "section", "line", "claim", "thesis", "this_run", "holds",
                                        "note"])
    table["holds"] = table["holds"].astype(object)
    return table


def summary(table: pd.DataFrame) -> str:
    """One line counting the verdicts of :func:`evaluate_findings`.

    Parameters
    ----------
    table : DataFrame
        The table of :func:`evaluate_findings`.

    Returns
    -------
    str

    Examples
    --------
    >>> summary(pd.DataFrame({"holds": [True, False, None, True]}))
    'thesis findings: 2 hold, 1 do not, 1 without a verdict (of 4)'
    """
    verdicts = [None if v is None or (isinstance(v, float) and math.isnan(v)) else bool(v) for v in table["holds"]]
    n_true, n_false = verdicts.count(True), verdicts.count(False)
    n_none = len(verdicts) - n_true - n_false
    return f"thesis findings: {n_true} hold, {n_false} do not, {n_none} without a verdict (of {len(verdicts)})"


# ---------------------------------------------------------------------------------------------
# the human-readable list


def describe_check(check: Mapping | None) -> str:
    """Say in words how a check is computed from the results tables.

    Parameters
    ----------
    check : mapping or None

    Returns
    -------
    str
    """
    if not check:
        return ""
    kind = check.get("type")
    if kind == "compare":
        rel = _RELATION.get(check.get("relation"), "?")
        paired = " (per group, paired)" if check.get("paired") else " (every value of one side vs every value of the other)"
        return f"{_describe_selection(check['a'])} {rel} {_describe_selection(check['b'])}{paired}"
    if kind == "threshold":
        if "equals" in check:
            bound = f"= {_fmt(check['equals'])}"
        else:
            bound = " and ".join(b for b in (f">= {check['min']}" if "min" in check else "",
                                             f"<= {check['max']}" if "max" in check else "") if b)
        return f"{_describe_selection(check['value'])} {bound}"
    if kind == "monotonic":
        return (f"{_describe_selection(check['value'])} strictly {check.get('direction', 'increasing')} along "
                f"{check['value'].get('per')} = {check['order']}")
    if kind == "levels":
        return f"distinct {check['value']['field']} of {_describe_selection(check['value'])} = {check['expected']}"
    if kind == "p_value":
        src = {"anova": "results/stats/{s}/{m}.csv", "posthoc": "results/stats/{s}/{m}.posthoc.csv",
               "shapiro": "results/stats/{s}/{m}.shapiro.csv"}[check["source"]].format(s=check["study"], m=check["metric"])
        what = (" ".join(check["contrast"]) if check["source"] == "posthoc" else check.get("label", "omnibus"))
        factor = check.get("factor", None if check["source"] == "shapiro" else 3.0)
        tol = f", within a factor of {factor:g}" if factor is not None and check.get("p") is not None else ""
        direction = f", direction {check['direction']}" if "direction" in check else ""
        return f"p of {what} in {src}: same significance class{tol}{direction}"
    if kind == "lyapunov_ci":
        return (f"thesis exponent inside [ci95_low, ci95_high] of results/lyapunov/{check['study']}.csv "
                f"({_where_text(check.get('where'))})")
    if kind == "all":
        return "; and ".join(describe_check(c) for c in check["checks"])
    if kind == "same_as":
        return "holds when " + ", ".join(_same_as_ids(check)) + " hold"
    return ""


def _describe_selection(sel: Mapping) -> str:
    kind = sel.get("table")
    if kind in _STATS_TABLES:
        src = f"results/stats/{sel.get('study')}/{sel.get('metric')}"
    elif kind == "cycles":
        src = "results/cycles/*/*.table.csv"
    else:
        src = f"results/{kind}/{sel.get('study')}.csv"
    what = sel.get("metric") if kind == "metrics" else sel.get("signal", "")
    field = sel.get("field", "mean" if kind in ("metrics", "curves") else "p")
    text = f"{what} {field}".strip() if what else field
    if kind == "curves":
        lo, hi = sel.get("window_pct", [0, 100])
        reduce = sel.get("reduce", "mean")
        level = f" {sel.get('level', 0)}" if reduce == "first_up_crossing" else ""
        text = f"{reduce}{level} of {text} over {lo}-{hi} %"
    if kind == "cycles" and sel.get("first_cycles"):
        text += f" of the first {sel['first_cycles']} usable cycles"
    if sel.get("aggregate", "one") != "one":
        text = f"{sel['aggregate']} of {text}"
    if sel.get("scale", 1) != 1:
        text = f"{sel['scale']} x {text}"
    where = _where_text(sel.get("where"))
    per = f" per {sel['per']}" if sel.get("per") else ""
    return f"[{text} in {src}" + (f" where {where}" if where else "") + per + "]"


def findings_markdown(findings: Sequence[Mapping]) -> str:
    """Render the findings list as Markdown (``docs/thesis-findings.md`` is this text).

    Parameters
    ----------
    findings : sequence of mapping
        The list of :func:`load_findings`.

    Returns
    -------
    str
    """
    lines = [
        "# The dissertation's findings, and how a run checks them",
        "",
        "<!-- Generated from src/gaitstats/data/thesis_findings.yaml by gaitstats.findings.findings_markdown;",
        "     edit the YAML, then regenerate (tests/test_findings.py fails while the two differ):",
        "     .venv/bin/python -c 'from gaitstats import findings as f; "
        "print(f.findings_markdown(f.load_findings()), end=\"\")' > docs/thesis-findings.md -->",
        "",
        "Every statement the dissertation (`../shared/thesis/dissertation.txt`) makes about figures 3.3, 3.7-3.9,",
        "4.5-4.8 and 5.8 and their statistics, in our words, with its section and line. Each run evaluates the",
        "measurable ones (`gaitstats.findings`, rule `evaluate_findings`) and writes",
        "`results/report/thesis-findings.csv` (finding | thesis | this run | holds), also shown in",
        "`snakemake --report`.",
        "",
        "Agreement: directions by sign (every value of one side beyond every value of the other); p-values of",
        "the RM-ANOVA and Fisher LSD in the same significance class (`**` p < 0.005, `*` p < 0.05, `n.s.`) and",
        "within a factor of 3 of the published p; Shapiro-Wilk p in the published class; a Lyapunov exponent",
        "holds when the published value lies inside the run's 95 % confidence interval. A finding whose table",
        "is absent (a lab without that study) gives no verdict, with the reason.",
        "",
    ]
    n_measurable = sum(1 for f in findings if f.get("measurable", True))
    lines += [f"{len(findings)} findings, {n_measurable} measurable.", ""]
    figure = None
    for i, f in enumerate(findings):
        if str(f["figure"]) != figure:
            figure = str(f["figure"])
            lines += [f"## Figure {figure}", "", "| id | § | line | finding | quantity | how a run checks it |",
                      "|---|---|---|---|---|---|"]
        how = describe_check(f.get("check")) if f.get("measurable", True) else f"not measurable: {f['reason']}"
        if f.get("note"):
            how += f" ({f['note']})"
        cells = [f"`{f['id']}`", str(f["section"]), str(f["line"]), f["claim"], f["quantity"], how]
        lines.append("| " + " | ".join(c.replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
        if i + 1 == len(findings) or str(findings[i + 1]["figure"]) != figure:
            lines.append("")
    return "\n".join(lines)
