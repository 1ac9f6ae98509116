"""A capture file's own gait events: the heel strikes and toe-offs stored in a C3D.

These are the events a clinician placed or checked in the capture software (Nexus, Cortex,
QTM ...), not detected ones (those are :mod:`gaitstats.signals.events`).
:func:`classify_file_events` reads the side and kind of each under every common labelling
convention (and says which, and whether the event is used); :func:`file_gait_events` keeps
the heel strikes and toe-offs and warns once, naming each event it leaves out;
:func:`file_events_cover` says whether they can stand for a trial
(config ``events.source: auto``), and :func:`belt_matching_file_events` finds the belt or
plate whose load onsets match one foot's heel strikes from the file.

File-event tables are tidy: one row per event, columns ``side`` (``"left"`` or
``"right"``), ``kind`` (``"heel_strike"`` or ``"toe_off"``), ``time_s`` and ``label`` (as
in the file), sorted by side and time.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataWarning

__all__ = ["CLASSIFIED_COLUMNS", "HEADER_CONTEXT", "belt_matching_file_events", "classify_file_events",
           "file_events_cover", "file_gait_events", "unused_events_message"]

#: Event codes with the side in the code (``LHS``, ``RTO``): side letter + kind code.
_SIDE_LABEL_KINDS = {"HS": "heel_strike", "FS": "heel_strike", "IC": "heel_strike",
                     "TO": "toe_off", "FO": "toe_off"}
#: Event names of the kind (Nexus: ``Foot Strike`` / ``Foot Off``), lower case.
_KIND_NAMES = {"foot strike": "heel_strike", "heel strike": "heel_strike", "initial contact": "heel_strike",
               "foot contact": "heel_strike", "foot off": "toe_off", "toe off": "toe_off"}
_SIDES = {"left": "left", "right": "right", "l": "left", "r": "right"}
#: Context of the events of the C3D header's event block (:attr:`gaitstats.io.c3d.C3DTrial.events`).
HEADER_CONTEXT = "Header"
#: Columns of :func:`classify_file_events`.
CLASSIFIED_COLUMNS = ("context", "label", "time_s", "side", "kind", "convention", "used")


def _words(text: str) -> str:
    """Lower case, separators (``_ - .``) as spaces, single spaces: ``Left_Foot-Strike`` -> ``left foot strike``."""
    return " ".join(re.sub(r"[_\-.]", " ", str(text)).lower().split())


def _code(text: str) -> tuple[str, str] | None:
    """(side, kind) of an event code such as ``LHS``, ``rto``, ``L_FS``, ``R IC``; else None."""
    code = re.sub(r"[\s_\-.]", "", str(text)).upper()
    if len(code) == 3 and code[0] in "LR" and code[1:] in _SIDE_LABEL_KINDS:
        return ("left" if code[0] == "L" else "right"), _SIDE_LABEL_KINDS[code[1:]]
    return None


def _spelled(text: str) -> tuple[str, str] | None:
    """(side, kind) of a spelled-out event: ``Left Foot Strike``, ``right toe off``; else None."""
    words = _words(text).split(maxsplit=1)
    if len(words) == 2 and words[0] in ("left", "right") and words[1] in _KIND_NAMES:
        return words[0], _KIND_NAMES[words[1]]
    return None


def _event_side_kind(context: str, label: str) -> tuple[str | None, str | None, str]:
    """(side, kind, convention) of one C3D event (:func:`classify_file_events`), else (None, None, "")."""
    context, label = str(context).strip(), str(label).strip()
    side, kind = _SIDES.get(context.lower()), _KIND_NAMES.get(_words(label))
    if side and kind:                                   # Nexus: context Left/Right, label Foot Strike/Off
        return side, kind, "side in the context, kind in the label (Nexus)"
    side, kind = _SIDES.get(label.lower()), _KIND_NAMES.get(_words(context))
    if side and kind:                                   # type in CONTEXTS, side in LABELS
        return side, kind, "kind in the context, side in the label"
    found = _code(label)
    if found:                                           # LHS, RTO, ... whatever the context
        return (*found, "side and kind in the label (code)")
    found = _spelled(label)
    if found:                                           # "Left Foot Strike", context General
        return (*found, "side and kind in the label (spelled out)")
    if not label:                                       # Cortex: LABELS empty, LHS / RTO in CONTEXTS
        found = _code(context) or _spelled(context)
        if found:
            return (*found, "side and kind in the context, label empty (Cortex)")
    return None, None, ""


def classify_file_events(events) -> pd.DataFrame:
    """Every event of a capture file with the side and kind gaitstats reads from it, and whether it is used.

    Conventions read (case, spaces, ``_``, ``-`` and ``.`` do not matter):

    * Nexus: context ``Left`` / ``Right``, label ``Foot Strike`` / ``Foot Off`` (also
      ``Heel Strike``, ``Initial Contact``, ``Foot Contact``, ``Toe Off``);
    * the kind in CONTEXTS and the side in LABELS (context ``Foot Strike``, label ``Left``);
    * the side and kind in the label, as a code (``LHS``, ``RTO``, ``LFS``, ``RFO``,
      ``RIC``, ``L_HS``) or spelled out (``Left Foot Strike``), whatever the context
      (``General``, ``Header``, empty);
    * the side and kind in the context with an empty label (Motion Analysis Cortex / EVaRT:
      CONTEXTS ``LHS``, ``RTO``, LABELS empty);
    * the C3D header's event block (context ``Header``, e.g. ``RIC``, ``RHS``, ``RTO``): used
      only when the file's EVENT group holds no event, since capture software that writes
      both writes the same events twice.

    Parameters
    ----------
    events : iterable of (str, str, float)
        ``(context, label, time_s)`` as :attr:`gaitstats.io.c3d.C3DTrial.events`.

    Returns
    -------
    DataFrame
        :data:`CLASSIFIED_COLUMNS`, one row per event in file order: ``side`` and ``kind``
        (None where the event is neither a heel strike nor a toe-off), ``convention`` (how
        they were read) and ``used`` (``""`` when the pipeline uses it, else why not).

    Examples
    --------
    >>> table = classify_file_events([("LHS", "", 1.0), ("General", "Left-FP", 1.1)])
    >>> table[["side", "kind", "used"]].values.tolist()
    [['left', 'heel_strike', ''], [None, None, 'neither a heel strike nor a toe-off']]
    """
    events = [(str(c).strip(), str(lab).strip(), float(t)) for c, lab, t in events]
    has_group = any(c != HEADER_CONTEXT for c, _, _ in events)
    rows = []
    for context, label, time_s in events:
        side, kind, convention = _event_side_kind(context, label)
        if side is None:
            used = "neither a heel strike nor a toe-off"
        elif not np.isfinite(time_s):
            used = "no valid time"
        elif context == HEADER_CONTEXT and has_group:
            used = "a header event; the file's EVENT group holds the events"
        else:
            used = ""
        rows.append((context, label, time_s, side, kind, convention, used))
    table = pd.DataFrame(rows, columns=list(CLASSIFIED_COLUMNS))
    for column in ("side", "kind"):
        table[column] = table[column].astype(object).where(table[column].notna(), None)
    return table


def _event_name(context: str, label: str) -> str:
    return f"{context}:{label}" if context else label


def unused_events_message(classified: pd.DataFrame, *, source: str) -> str | None:
    """One line naming each distinct event (context:label) that :func:`file_gait_events` leaves out, else None."""
    left_out = classified[classified["used"] != ""]
    if not len(left_out):
        return None
    parts = []
    for why, group in left_out.groupby("used", sort=False):
        names = group.apply(lambda r: _event_name(r["context"], r["label"]), axis=1)
        counts = names.value_counts(sort=False)
        listed = ", ".join(f"'{name}' ({n})" for name, n in counts.items())
        parts.append(f"{listed}: {why}")
    fix = ("" if (left_out["used"] != "neither a heel strike nor a toe-off").all() else
           " Expected gait events as context Left/Right with label Foot Strike/Foot Off, or a label such as "
           "LHS, RTO, Left Foot Strike; rename them in the capture software if they are gait events.")
    return f"{source}: {len(left_out)} file event(s) left out: " + "; ".join(parts) + "." + fix


def file_gait_events(events, *, source: str | None = None) -> pd.DataFrame:
    """Heel strikes and toe-offs from a capture file's own events, under every convention of :func:`classify_file_events`.

    Parameters
    ----------
    events : iterable of (str, str, float)
        ``(context, label, time_s)`` as :attr:`gaitstats.io.c3d.C3DTrial.events`.
    source : str, optional
        The file, for the warning.

    Returns
    -------
    DataFrame
        ``side`` (left/right), ``kind`` (heel_strike/toe_off), ``time_s``, ``label`` (as in
        the file), sorted by side and time; repeated events (same side, kind and time) once.

    Warns
    -----
    GaitDataWarning
        Once, naming each distinct event left out (``General:Left-FP``, an unknown label,
        header events beside an EVENT group) and how many times it occurs.

    Examples
    --------
    >>> events = [("Left", "Foot Strike", 1.2), ("", "RTO", 0.9), ("LHS", "", 2.2)]
    >>> file_gait_events(events)[["side", "kind", "time_s"]].values.tolist()
    [['left', 'heel_strike', 1.2], ['left', 'heel_strike', 2.2], ['right', 'toe_off', 0.9]]
    """
    classified = classify_file_events(events)
    message = unused_events_message(classified, source=source or "C3D events")
    if message:
        warnings.warn(message, GaitDataWarning, stacklevel=2)
    used = classified[classified["used"] == ""]
    table = pd.DataFrame({"side": used["side"], "kind": used["kind"], "time_s": used["time_s"].astype(float),
                          "label": used["label"]}, columns=["side", "kind", "time_s", "label"])
    table = table.drop_duplicates(["side", "kind", "time_s"]).sort_values(["side", "time_s"], kind="stable")
    return table.reset_index(drop=True)


def file_events_cover(file_events: pd.DataFrame, *, side: str, start_s: float, end_s: float,
                      min_strikes: int = 3, min_span_fraction: float = 0.5) -> bool:
    """Whether the file's events of one side can stand for the trial (config ``events.source: auto``).

    They do when that side has at least ``min_strikes`` heel strikes and toe-offs between
    them, and its heel strikes span at least ``min_span_fraction`` of ``start_s`` .. ``end_s``.

    >>> ev = file_gait_events([("Left", "Foot Strike", t) for t in (1, 2, 3)] + [("Left", "Foot Off", 1.6)])
    >>> file_events_cover(ev, side="left", start_s=0.5, end_s=4.0)
    True
    >>> file_events_cover(ev, side="right", start_s=0.5, end_s=4.0)
    False
    """
    mine = file_events[file_events["side"] == side]
    strikes = np.sort(mine.loc[mine["kind"] == "heel_strike", "time_s"].to_numpy())
    offs = mine.loc[mine["kind"] == "toe_off", "time_s"].to_numpy()
    if strikes.size < min_strikes or not ((offs > strikes[0]) & (offs < strikes[-1])).any():
        return False
    return bool(strikes[-1] - strikes[0] >= min_span_fraction * (end_s - start_s))


def belt_matching_file_events(file_strikes_s, belt_strikes_s: Mapping[str, np.ndarray], *,
                              match_tolerance_s: float = 0.05, min_matched: int = 2) -> str | None:
    """Return the belt (or plate) whose load onsets match a foot's heel strikes from the file.

    Parameters
    ----------
    file_strikes_s : array_like
        Heel strikes of one foot from the capture file's events (Nexus ``Foot Strike``), s.
    belt_strikes_s : mapping of str to array_like
        Belt name -> heel strikes detected from that belt's load, s, same clock.
    match_tolerance_s : float, optional
        A file event matches a belt when a load onset lies this close, s
        (config ``alignment.file_events.match_tolerance_s``).
    min_matched : int, optional
        Fewest matches the winning belt needs (``alignment.file_events.min_matched``).

    Returns
    -------
    str or None
        The belt with the most matches, or None when the file has fewer than
        ``min_matched`` events or no belt reaches ``min_matched`` matches.

    Examples
    --------
    >>> belt_matching_file_events([1.0, 2.0, 3.0], {"belt1": [0.5, 1.5], "belt2": [1.01, 2.02, 2.99]})
    'belt2'
    """
    strikes = np.sort(np.asarray(file_strikes_s, dtype=float))
    if strikes.size < min_matched:
        return None
    scores = {}
    for belt, onsets in belt_strikes_s.items():
        onsets = np.asarray(onsets, dtype=float)
        if onsets.size == 0:
            continue
        nearest = np.min(np.abs(strikes[:, None] - onsets[None, :]), axis=1)
        scores[belt] = int(np.sum(nearest < match_tolerance_s))
    if not scores or max(scores.values()) < min_matched:
        return None
    return max(scores, key=scores.get)
