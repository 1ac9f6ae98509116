"""Which foot is on which force plate: clean plate strikes, cross-over steps, kinematic events.

A plate's force is one foot's ground reaction force only when that foot, and no other,
stands on the plate for the whole of its stance.  On a split-belt treadmill a foot that
lands on the other belt, or straddles both, puts part of its load on the other foot's
belt: the belt threshold then dates that foot's toe-off late (the other foot is still on
the belt) and the GRF and inverse-dynamics kinetics of both steps are not one foot's
(thesis §2.1 uses the belts' loads for the events, which assumes no such steps).
Overground, a foot may miss a plate, hit its edge or share it with the other foot.

The test here is geometric: foot markers (heel, toe and any other foot markers of the
file) projected on the floor against each plate's corners (FORCE_PLATFORM:CORNERS), while
the foot is in stance.  Stance comes from the events the trial trusts most that do not
themselves depend on the plates: the file's own (Nexus) events when it has them, else the
markers' own events (Zeni et al. 2008: heel strike at the most anterior heel position
relative to the pelvis, toe-off at the most posterior toe position).

A plate contact (a loaded interval of one plate) is *clean* for foot S when, during it,

* S is the only foot in stance whose markers come within ``margin_m`` of the plate;
* S touches no other plate during that stance (it does not straddle two plates);
* the contact starts within ``match_tolerance_s`` of the stance's start, and ends within
  it of the stance's end (the plate holds the whole stance).

Everything is in the lab frame, metres and seconds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError

__all__ = [
    "FOOT_MARKER_NAMES",
    "STANCE_COLUMNS",
    "STRIKE_COLUMNS",
    "belt_sides_from_strikes",
    "clean_plate_strikes",
    "cop_foot_distance_m",
    "cycle_plate_reasons",
    "foot_marker_points",
    "foot_plate_distance_m",
    "marker_gait_events",
    "pelvis_frame",
    "plate_signed_distance_m",
    "side_vertical_forces",
    "stances_from_events",
]

#: Marker names (without the L/R prefix) taken as points of the sole, when the file has them:
#: Plug-in Gait / CGM heel and toe, and the metatarsal-head and calcaneus markers of common
#: foot models.  Malleolus markers (ANK, LM, MM) are left out: they sit above the sole and
#: the medial one overhangs the other belt in ordinary treadmill steps.
FOOT_MARKER_NAMES = ("HEE", "TOE", "MT1", "MT2", "MT5", "FMH", "SMH", "VMH", "CAL")
#: Columns of a stance table.
STANCE_COLUMNS = ("side", "start_s", "end_s")
#: Columns of the plate-strike table of :func:`clean_plate_strikes`.
STRIKE_COLUMNS = ("plate", "start_s", "end_s", "side", "clean", "reason")
_LETTER = {"left": "L", "right": "R"}


def _label_tail(label: str) -> str:
    return label.split(":")[-1].upper()


def _by_tail(markers: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Marker trajectories by upper-case label without the subject prefix (``A22:LHEE`` -> ``LHEE``)."""
    return {_label_tail(k): np.asarray(v, dtype=float) for k, v in markers.items()}


def foot_marker_points(markers: Mapping[str, np.ndarray], side: str) -> dict[str, np.ndarray]:
    """The foot markers of one side that a file has (:data:`FOOT_MARKER_NAMES`), by label.

    Parameters
    ----------
    markers : mapping of str to ndarray, shape (n, 3)
        Marker trajectories, m (``C3DTrial.markers``; NaN in gaps).
    side : {"left", "right"}

    Returns
    -------
    dict of str to ndarray, shape (n, 3)
        Empty when the file has none of them.
    """
    letter = _LETTER[side]
    wanted = {letter + name for name in FOOT_MARKER_NAMES}
    return {label: np.asarray(xyz, dtype=float) for label, xyz in markers.items()
            if _label_tail(label) in wanted and np.isfinite(xyz).any()}


def plate_signed_distance_m(points_m: np.ndarray, corners_m: np.ndarray, vertical_axis: int) -> np.ndarray:
    """Horizontal signed distance of points from a convex plate outline, m (< 0 inside).

    Parameters
    ----------
    points_m : ndarray, shape (n, 3)
        Points in the lab frame, m (NaN allowed: NaN out).
    corners_m : ndarray, shape (4, 3)
        Plate corners in the lab frame, m, in order round the outline (either way round).
    vertical_axis : int
        Lab axis normal to the floor (0, 1 or 2); it is dropped (projection on the floor).

    Returns
    -------
    ndarray, shape (n,)
        The largest outward distance from the outline's edge lines: the exact distance
        inside the plate (negative) and beside an edge, a lower bound near a corner.

    Examples
    --------
    >>> corners = np.array([[0, 0, 0], [0.5, 0, 0], [0.5, 1, 0], [0, 1, 0]], dtype=float)
    >>> plate_signed_distance_m(np.array([[0.25, 0.5, 0.0], [0.6, 0.5, 0.0]]), corners, 2).round(3)
    array([-0.25,  0.1 ])
    """
    horizontal = [axis for axis in range(3) if axis != vertical_axis]
    poly = np.asarray(corners_m, dtype=float)[:, horizontal]
    pts = np.asarray(points_m, dtype=float).reshape(-1, 3)[:, horizontal]
    centre = poly.mean(axis=0)
    distances = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        if (centre - a) @ normal > 0:   # point the normal outwards
            normal = -normal
        distances.append((pts - a) @ normal)
    return np.max(np.vstack(distances), axis=0)


def foot_plate_distance_m(foot: Mapping[str, np.ndarray], corners_m: np.ndarray,
                          vertical_axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Per frame: the nearest and the farthest foot marker's signed distance from a plate, m.

    Returns
    -------
    nearest, farthest : ndarray, shape (n,)
        ``nearest <= margin``: some part of the foot is over the plate (or within the
        margin); ``farthest <= 0``: every foot marker is over it.  NaN where no marker
        of the foot is visible.
    """
    stack = np.vstack([plate_signed_distance_m(xyz, corners_m, vertical_axis) for xyz in foot.values()])
    with np.errstate(all="ignore"):
        all_nan = np.isnan(stack).all(axis=0)
        nearest = np.where(all_nan, np.nan, np.nanmin(np.where(all_nan, 0.0, stack), axis=0))
        farthest = np.where(all_nan, np.nan, np.nanmax(np.where(all_nan, 0.0, stack), axis=0))
    return nearest, farthest


def pelvis_frame(markers: Mapping[str, np.ndarray], vertical_axis: int) -> tuple[np.ndarray, np.ndarray] | None:
    """Pelvis centre and its horizontal forward direction per frame, from ASIS and PSIS/SACR markers.

    Without them, overground, the greater trochanters' midpoint and its travel
    (:func:`_trochanter_frame`; canonical labels ``LGTR``, ``RGTR``).

    Returns
    -------
    (centre, forward) : ndarray, shape (n, 3) each, or None
        ``forward`` is the unit vector from the PSIS (or sacrum) midpoint to the ASIS
        midpoint, projected on the floor.  None when the markers are missing.
    """
    by_tail = _by_tail(markers)
    front = [by_tail[n] for n in ("LASI", "RASI") if n in by_tail]
    back = [by_tail[n] for n in ("LPSI", "RPSI") if n in by_tail] or [by_tail[n] for n in ("SACR",) if n in by_tail]
    if len(front) < 2 or not back:
        return _trochanter_frame(by_tail, vertical_axis)
    front_mid = np.mean(front, axis=0)
    back_mid = np.mean(back, axis=0)
    forward = front_mid - back_mid
    forward[:, vertical_axis] = 0.0
    norm = np.linalg.norm(forward, axis=1, keepdims=True)
    with np.errstate(all="ignore"):
        forward = forward / norm
    return (front_mid + back_mid) / 2.0, forward


#: Least horizontal travel of the trochanters' midpoint over a trial for it to give the walking direction, m.
MIN_TROCHANTER_TRAVEL_M = 0.5


def _trochanter_frame(by_tail: Mapping[str, np.ndarray], vertical_axis: int):
    """Without ASIS and PSIS/sacrum markers: the trochanters' midpoint, and its travel as the forward direction.

    Only overground (the midpoint travels at least :data:`MIN_TROCHANTER_TRAVEL_M`); the
    direction is then the same in every frame.  None otherwise.
    """
    if not {"LGTR", "RGTR"} <= set(by_tail):
        return None
    centre = (by_tail["LGTR"] + by_tail["RGTR"]) / 2.0
    ok = np.flatnonzero(np.isfinite(centre).all(axis=1))
    if ok.size < 2:
        return None
    travel = centre[ok[-1]] - centre[ok[0]]
    travel[vertical_axis] = 0.0
    if np.linalg.norm(travel) < MIN_TROCHANTER_TRAVEL_M:
        return None
    return centre, np.tile(travel / np.linalg.norm(travel), (len(centre), 1))


def _fill(x: np.ndarray, time_s: np.ndarray) -> np.ndarray:
    ok = np.isfinite(x)
    return np.interp(time_s, time_s[ok], x[ok]) if ok.sum() >= 2 else np.full_like(x, np.nan)


def _extrema(values: np.ndarray, rate_hz: float, *, maxima: bool, min_separation_s: float) -> np.ndarray:
    from scipy.signal import find_peaks

    finite = values[np.isfinite(values)]
    if finite.size < 3:
        return np.array([], dtype=np.int64)
    prominence = 0.25 * float(np.ptp(finite))
    peaks, _ = find_peaks(values if maxima else -values, distance=max(1, int(min_separation_s * rate_hz)),
                          prominence=prominence)
    return peaks


def marker_gait_events(time_s, markers: Mapping[str, np.ndarray], *, vertical_axis: int,
                       min_stride_s: float = 0.6) -> pd.DataFrame:
    """Heel strikes and toe-offs of both feet from markers alone (Zeni et al. 2008).

    Heel strike at each maximum of the heel marker's position ahead of the pelvis centre,
    toe-off at each minimum of the toe marker's, along the pelvis's forward direction
    (:func:`pelvis_frame`), so it works overground and on a treadmill.  Independent of
    the force plates, typically within 1-3 frames of force-plate events (Zeni 2008).

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Point-frame times, s.
    markers : mapping of str to ndarray, shape (n, 3)
        Needs ``LASI, RASI``, ``LPSI, RPSI`` (or ``SACR``) and per side ``HEE`` and ``TOE``.
    vertical_axis : int
        Lab vertical axis.
    min_stride_s : float, optional
        Two events of one kind and foot are at least half of this apart.

    Returns
    -------
    DataFrame
        ``side, kind, time_s`` (``kind``: ``heel_strike`` or ``toe_off``), sorted by time;
        empty when the markers are missing.
    """
    time = np.asarray(time_s, dtype=float)
    frame = pelvis_frame(markers, vertical_axis)
    by_tail = _by_tail(markers)
    rows = []
    if frame is not None and time.size > 3:
        centre, forward = frame
        rate = 1.0 / float(np.median(np.diff(time)))
        for side, letter in _LETTER.items():
            for kind, name, maxima in (("heel_strike", "HEE", True), ("toe_off", "TOE", False)):
                if letter + name not in by_tail:
                    continue
                ahead = _fill(np.einsum("ij,ij->i", by_tail[letter + name] - centre, forward), time)
                for index in _extrema(ahead, rate, maxima=maxima, min_separation_s=min_stride_s / 2):
                    rows.append((side, kind, float(time[index])))
    table = pd.DataFrame(rows, columns=["side", "kind", "time_s"])
    return table.sort_values("time_s", kind="stable").reset_index(drop=True)


def stances_from_events(events: pd.DataFrame) -> pd.DataFrame:
    """Stance intervals: each heel strike to the next toe-off of the same side.

    Parameters
    ----------
    events : DataFrame
        ``side, kind, time_s`` (``heel_strike`` / ``toe_off``).

    Returns
    -------
    DataFrame
        :data:`STANCE_COLUMNS`; a heel strike with no toe-off before the next heel strike is
        not a stance.  A toe-off before the first heel strike opens a stance at the start
        (``start_s`` NaN), so the first step of a trial is tested too.
    """
    from gaitstats.signals.events import stance_intervals

    rows = [(side, start, end) for side, group in events.groupby("side", sort=True)
            for start, end in stance_intervals(group.loc[group["kind"] == "heel_strike", "time_s"],
                                               group.loc[group["kind"] == "toe_off", "time_s"])]
    return pd.DataFrame(rows, columns=list(STANCE_COLUMNS)).sort_values(["side", "end_s"]).reset_index(drop=True)


def _during(time: np.ndarray, start: float, end: float) -> np.ndarray:
    lo = time[0] if not np.isfinite(start) else start
    return (time >= lo) & (time <= end)


def _contact_verdict(plate_index: int, start: float, end: float, stances: pd.DataFrame,
                     touches, tolerance_s: float, n_plates: int) -> tuple[str | None, bool, str]:
    """Who stands on one plate contact, and whether it is clean (side, clean, reason)."""
    overlapping = stances[(stances["end_s"] > start) & (stances["start_s"].fillna(-np.inf) < end)]
    on_plate = [(row.side, row.start_s, row.end_s) for row in overlapping.itertuples()
                if touches(row.side, plate_index, max(start, row.start_s if np.isfinite(row.start_s) else start),
                           min(end, row.end_s))]
    sides = sorted({s for s, _, _ in on_plate})
    name = f"plate {plate_index + 1}"
    if not sides:
        return None, False, f"{name}: no foot marker over the plate while it is loaded"
    if len(sides) > 1:
        return None, False, f"{name} carries both feet between {start:.3f} and {end:.3f} s (cross-over step)"
    side = sides[0]
    for _, s0, s1 in on_plate:
        others = [p for p in range(n_plates) if p != plate_index and touches(side, p, s0, s1)]
        if others:
            return side, False, (f"the {side} foot straddles {name} and plate {others[0] + 1} "
                                 f"in its stance {s0:.3f}-{s1:.3f} s")
    if len(on_plate) > 1:
        return side, False, f"{name} holds {len(on_plate)} {side} stances in one contact ({start:.3f}-{end:.3f} s)"
    _, s0, s1 = on_plate[0]
    if (np.isfinite(s0) and abs(start - s0) > tolerance_s) or abs(end - s1) > tolerance_s:
        return side, False, (f"{name} holds only part of the {side} stance {s0:.3f}-{s1:.3f} s "
                             f"(loaded {start:.3f}-{end:.3f} s)")
    return side, True, ""


def _segment_distance_m(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of each point from the segment a-b (row-wise), m."""
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", points - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0, 1)
    return np.linalg.norm(points - (a + t[:, None] * ab), axis=1)


def cop_foot_distance_m(cop_m: np.ndarray, analog_time_s, point_time_s, markers: Mapping[str, np.ndarray],
                        side: str, start_s: float, end_s: float, vertical_axis: int) -> float:
    """Median horizontal distance of a plate's centre of pressure from the foot's heel-toe line, m.

    Sampled at 10 instants over the middle 80 % of the contact; NaN when the heel or toe
    marker, or the centre of pressure, is missing there.
    """
    by_tail = _by_tail(markers)
    letter = _LETTER[side]
    if letter + "HEE" not in by_tail or letter + "TOE" not in by_tail:
        return float("nan")
    horizontal = [axis for axis in range(3) if axis != vertical_axis]
    instants = start_s + (end_s - start_s) * np.linspace(0.1, 0.9, 10)
    cop = np.column_stack([np.interp(instants, analog_time_s, np.asarray(cop_m, dtype=float)[:, k])
                           for k in horizontal])
    heel = np.column_stack([np.interp(instants, point_time_s, by_tail[letter + "HEE"][:, k]) for k in horizontal])
    toe = np.column_stack([np.interp(instants, point_time_s, by_tail[letter + "TOE"][:, k]) for k in horizontal])
    distance = _segment_distance_m(cop, heel, toe)
    distance = distance[np.isfinite(distance)]
    return float(np.median(distance)) if distance.size else float("nan")


def clean_plate_strikes(contacts: Sequence[Sequence[tuple[float, float]]], *, plate_corners_m: Sequence[np.ndarray],
                        vertical_axis: int, point_time_s, markers: Mapping[str, np.ndarray],
                        stances: pd.DataFrame, margin_m: float = 0.01,
                        match_tolerance_s: float = 0.1, plate_cop_m: Sequence[np.ndarray] | None = None,
                        analog_time_s=None, cop_max_distance_m: float = 0.1) -> pd.DataFrame:
    """Assign each plate contact to a foot and say whether it is one clean strike.

    Parameters
    ----------
    contacts : sequence (one per plate) of sequence of (start_s, end_s)
        Loaded intervals of each plate, s (capture clock).
    plate_corners_m : sequence of ndarray, shape (4, 3)
        Each plate's corners, lab frame, m (same order as ``contacts``).
    vertical_axis : int
        Lab vertical axis.
    point_time_s : array_like, shape (n,)
        Times of the marker frames, s.
    markers : mapping of str to ndarray, shape (n, 3)
        Marker trajectories, m; the foot markers of :func:`foot_marker_points` are used.
    stances : DataFrame
        :data:`STANCE_COLUMNS` of both feet (:func:`stances_from_events`) from events that
        do not come from these plates.
    margin_m : float, optional
        A foot marker this close to a plate's outline (or over it) counts as the foot
        touching the plate (config ``plates.foot_margin_m``): markers sit inside the
        foot's outline.
    match_tolerance_s : float, optional
        Largest difference between a contact's start / end and the stance's, s.
    plate_cop_m : sequence of ndarray, shape (m, 3), optional
        Each plate's centre of pressure (lab frame, m; NaN when unloaded) at ``analog_time_s``.
        With it, a contact is clean only if the centre of pressure lies under the foot: within
        ``cop_max_distance_m`` of its heel-toe marker line (:func:`cop_foot_distance_m`).  This
        catches plate corners or calibrations that do not fit the markers.

    Returns
    -------
    DataFrame
        :data:`STRIKE_COLUMNS`, one row per contact: the foot (None when no foot or both
        feet), ``clean`` and, when not clean, the reason.

    Raises
    ------
    GaitDataError
        If neither foot has a foot marker (the test cannot be made).
    """
    time = np.asarray(point_time_s, dtype=float)
    feet = {side: foot_marker_points(markers, side) for side in _LETTER}
    if not any(feet.values()):
        raise GaitDataError("no foot markers (HEE, TOE ...) for either side: cannot tell which foot is on "
                            "which plate.")
    distance = {(side, p): foot_plate_distance_m(feet[side], corners, vertical_axis)[0]
                for side in feet if feet[side] for p, corners in enumerate(plate_corners_m)}

    def touches(side, plate, start, end):
        if (side, plate) not in distance:
            return False
        near = distance[(side, plate)][_during(time, start, end)]
        return bool(np.any(near <= margin_m))

    rows = []
    for p, intervals in enumerate(contacts):
        for start, end in intervals:
            side, clean, reason = _contact_verdict(p, float(start), float(end), stances, touches,
                                                   match_tolerance_s, len(plate_corners_m))
            if clean and plate_cop_m is not None:
                gap = cop_foot_distance_m(plate_cop_m[p], analog_time_s, time, markers, side, float(start),
                                          float(end), vertical_axis)
                if np.isfinite(gap) and gap > cop_max_distance_m:
                    clean, reason = False, (f"plate {p + 1}: its centre of pressure is {gap:.2f} m from the {side} "
                                            f"foot's heel-toe line (at most {cop_max_distance_m:g} m expected); "
                                            "check FORCE_PLATFORM:CORNERS / ORIGIN")
            rows.append((f"belt{p + 1}", float(start), float(end), side, clean, reason))
    return pd.DataFrame(rows, columns=list(STRIKE_COLUMNS))


def belt_sides_from_strikes(strikes: pd.DataFrame, *, min_contacts: int = 3) -> dict[str, str]:
    """The plates that are one foot's treadmill belt: many contacts, every assigned one of that foot.

    Parameters
    ----------
    strikes : DataFrame
        :func:`clean_plate_strikes` (``plate``, ``side``; ``side`` None where no single foot).
    min_contacts : int, optional
        Fewest contacts of one foot for a plate to be a belt (config ``plates.min_belt_contacts``);
        an overground plate is stepped on once or twice.

    Returns
    -------
    dict of str to str
        ``{plate: side}`` of the belts; plates that are not belts are left out.
    """
    out = {}
    for plate, group in strikes.groupby("plate", sort=True):
        sides = group["side"].dropna()
        if len(sides) >= min_contacts and sides.nunique() == 1:
            out[str(plate)] = str(sides.iloc[0])
    return out


def side_vertical_forces(time_s, plate_forces: Mapping[str, np.ndarray], *, belt_sides: Mapping[str, str],
                         strikes: pd.DataFrame | None, pad_s: float = 0.05) -> dict[str, np.ndarray]:
    """Each foot's force: its belts whole, plus the overground plate contacts assigned to it.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Analog times, s.
    plate_forces : mapping of str to ndarray, shape (n,) or (n, k)
        Per plate (``belt1`` ...), the force component(s) to add up, N.
    belt_sides : mapping of str to str
        Plates that are one foot's belt (:func:`belt_sides_from_strikes` or declared).
    strikes : DataFrame or None
        :func:`clean_plate_strikes`; the contacts of the other plates with a single foot
        are added to that foot (from ``pad_s`` before to ``pad_s`` after the contact, so
        the load's onset and end are included).

    Returns
    -------
    dict
        ``{"left": ndarray, "right": ndarray}``, zero where no plate carries that foot.
    """
    time = np.asarray(time_s, dtype=float)
    shape = np.shape(next(iter(plate_forces.values()))) if plate_forces else (time.size,)
    out = {side: np.zeros(shape) for side in _LETTER}
    for plate, force in plate_forces.items():
        if plate in belt_sides:
            out[belt_sides[plate]] = out[belt_sides[plate]] + np.asarray(force, dtype=float)
            continue
        if strikes is None:
            continue
        for row in strikes[(strikes["plate"] == plate) & strikes["side"].notna()].itertuples():
            inside = (time >= row.start_s - pad_s) & (time <= row.end_s + pad_s)
            out[row.side][inside] += np.asarray(force, dtype=float)[inside]
    return out


def cycle_plate_reasons(starts_s, *, side: str, strikes: pd.DataFrame, tolerance_s: float) -> list[str]:
    """Why each cycle of one foot has no clean plate strike ("" where it has one).

    Parameters
    ----------
    starts_s : array_like
        The cycles' heel strikes, s.
    side : {"left", "right"}
    strikes : DataFrame
        :func:`clean_plate_strikes`.
    tolerance_s : float
        A contact belongs to the cycle when it starts within this of the heel strike, s.
    """
    reasons = []
    starts = strikes["start_s"].to_numpy(dtype=float)
    for hs in np.asarray(starts_s, dtype=float):
        near = strikes[np.abs(starts - hs) <= tolerance_s]
        mine = near[near["side"] == side]
        if len(mine) and mine["clean"].any():
            reasons.append("")
        elif len(mine):
            reasons.append(str(mine["reason"].iloc[0]))
        elif len(near) and (near["side"].isna()).any():
            reasons.append(str(near.loc[near["side"].isna(), "reason"].iloc[0]))
        else:
            reasons.append(f"no force plate under the {side} foot at its heel strike {hs:.3f} s")
    return reasons
