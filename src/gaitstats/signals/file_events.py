"""A capture file's own gait events: the heel strikes and toe-offs stored in a C3D.

These are the events a clinician placed or checked in Nexus, not detected ones (those are
:mod:`gaitstats.signals.events`).  :func:`file_gait_events` reads them under every common
labelling convention, :func:`file_events_cover` says whether they can stand for a trial
(config ``events.source: auto``), and :func:`belt_matching_file_events` finds the belt or
plate whose load onsets match one foot's heel strikes from the file.

File-event tables are tidy: one row per event, columns ``side`` (``"left"`` or
``"right"``), ``kind`` (``"heel_strike"`` or ``"toe_off"``), ``time_s`` and ``label`` (as
in the file), sorted by side and time.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

__all__ = ["belt_matching_file_events", "file_events_cover", "file_gait_events"]

#: Event labels with the side in the label (no usable context): side letter + kind code.
_SIDE_LABEL_KINDS = {"HS": "heel_strike", "FS": "heel_strike", "IC": "heel_strike",
                     "TO": "toe_off", "FO": "toe_off"}
#: Event names of the kind (Nexus: ``Foot Strike`` / ``Foot Off``), lower case.
_KIND_NAMES = {"foot strike": "heel_strike", "heel strike": "heel_strike", "initial contact": "heel_strike",
               "foot off": "toe_off", "toe off": "toe_off"}
_SIDES = {"left": "left", "right": "right", "l": "left", "r": "right"}


def _event_side_kind(context: str, label: str) -> tuple[str | None, str | None]:
    """(side, kind) of one C3D event under the conventions of :func:`file_gait_events`, else (None, None)."""
    context, label = str(context).strip(), str(label).strip()
    side, kind = _SIDES.get(context.lower()), _KIND_NAMES.get(label.lower())
    if side and kind:                                   # Nexus: context Left/Right, label Foot Strike/Off
        return side, kind
    side, kind = _SIDES.get(label.lower()), _KIND_NAMES.get(context.lower())
    if side and kind:                                   # type in CONTEXTS, side in LABELS
        return side, kind
    code = label.upper()
    if len(code) == 3 and code[0] in "LR" and code[1:] in _SIDE_LABEL_KINDS:   # LHS, RTO, ... (no context)
        return ("left" if code[0] == "L" else "right"), _SIDE_LABEL_KINDS[code[1:]]
    words = label.lower().split(maxsplit=1)             # "Left Foot Strike"
    if len(words) == 2 and words[0] in ("left", "right") and words[1] in _KIND_NAMES:
        return words[0], _KIND_NAMES[words[1]]
    return None, None


def file_gait_events(events) -> pd.DataFrame:
    """Heel strikes and toe-offs from a capture file's own events (those a clinician checked in Nexus).

    Conventions read: Nexus ``Foot Strike`` / ``Foot Off`` with context ``Left`` / ``Right``;
    the type in CONTEXTS and the side in LABELS; the side in the label (``LHS``, ``RTO``,
    ``LFS``, ``RFO``, ``RIC``, ``Left Foot Strike``) whatever the context.  Events of
    other kinds (``General`` events such as ``Left-FP``, or ``LSC``) are not gait events
    and are left out.

    Parameters
    ----------
    events : iterable of (str, str, float)
        ``(context, label, time_s)`` as :attr:`gaitstats.io.c3d.C3DTrial.events`.

    Returns
    -------
    DataFrame
        ``side`` (left/right), ``kind`` (heel_strike/toe_off), ``time_s``, ``label`` (as in
        the file), sorted by side and time; repeated events (same side, kind and time) once.

    Examples
    --------
    >>> events = [("Left", "Foot Strike", 1.2), ("Header", "RTO", 0.9), ("General", "Left-FP", 1.0)]
    >>> file_gait_events(events)[["side", "kind", "time_s"]].values.tolist()
    [['left', 'heel_strike', 1.2], ['right', 'toe_off', 0.9]]
    """
    rows = []
    for context, label, time_s in events:
        side, kind = _event_side_kind(context, label)
        if side is not None and np.isfinite(time_s):
            rows.append({"side": side, "kind": kind, "time_s": float(time_s), "label": str(label).strip()})
    table = pd.DataFrame(rows, columns=["side", "kind", "time_s", "label"])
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
