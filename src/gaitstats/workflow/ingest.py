"""Reading a gait trial onto one clock: its sources, its sides, which belt or plate carries which foot.

The pieces of :func:`gaitstats.workflow.steps.ingest_trial` for gait trials.  Every table
here is in SI units on the capture clock (C3D / treadmill time).

Sides
-----
The joint signals are one block of rows per analysed side (``side`` column,
:attr:`gaitstats.manifest.Subject.sides`): the device side of a device subject, both sides
(or the declared ``analysed_side``) of a subject without one.  The GRF table has one
column per foot (``left_vertical_N`` ...).

Which foot is on which plate
----------------------------
A controller log names the device's belt (its heel strikes match that belt's load
onsets); a trial without one takes ``belt_sides`` from subject.yaml, else the file's own
Foot Strike events, else the foot markers over the plates
(:mod:`gaitstats.signals.foot_placement`), which also find cross-over steps and the clean
strikes of overground plates (``report["plate_strikes"]``).
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.manifest import Subject, Trial

__all__ = ["GRF_COLUMNS", "SIDES", "empty_grf", "foot_carrying_spans", "gait_sources", "grf_table", "joint_signals",
           "plate_roles", "plate_strikes", "sides_of_belts"]

SIDES = ("left", "right")
#: Columns of the ingested / filtered GRF table (capture clock).
GRF_COLUMNS = ("time_s", "left_vertical_N", "right_vertical_N", "left_ap_N", "right_ap_N")
_KINEMATIC = ("_angle_rad", "_velocity_rad_s")


def empty_grf() -> pd.DataFrame:
    return pd.DataFrame({c: pd.Series(dtype=float) for c in GRF_COLUMNS})


def other_side(side: str) -> str:
    return "left" if side == "right" else "right"


def gait_sources(trial: Trial, read, config: Mapping):
    """The controller log, the C3D file and the GRF recording of a gait trial (None where absent)."""
    log = read("controller_log") if "controller_log" in trial.files else None
    c3d = read("c3d") if "c3d" in trial.files else None
    grf = None
    if "treadmill" in trial.files:
        grf = read("treadmill")
    elif c3d is not None and c3d.force_plates:
        from gaitstats.io.treadmill import belts_from_c3d

        grf = belts_from_c3d(c3d, offset=config["treadmill"]["offset"])
    return log, c3d, grf


def mapped_markers(c3d, report: dict, config: Mapping):
    """The C3D trial with each marker role also under its canonical label (config ``markers``), into the report.

    :func:`gaitstats.io.c3d.marker_names.find_marker_map` finds the file's label of each role
    (heel, toe, pelvis, knee, ankle) from the preset it detects or is told and the explicit
    map; the rest of the pipeline reads the canonical (Plug-in Gait) labels.
    """
    from dataclasses import replace

    from gaitstats.io.c3d.marker_names import canonical_markers, find_marker_map

    spec = config["markers"]
    found = find_marker_map(c3d.markers, preset=spec["preset"], explicit=spec["map"], source=str(c3d.path))
    report["markers"] = found.summary()
    return replace(c3d, markers=canonical_markers(c3d.markers, found))


def foot_marker_table(c3d, report: dict) -> pd.DataFrame:
    """The heel and toe markers of each foot (canonical labels, :func:`mapped_markers`), lab frame, m.

    Columns ``time_s`` (capture clock) and ``<side>_<heel|toe>_<x|y|z>_m`` for the markers the
    file has; the lab's vertical axis goes to ``report["vertical_axis"]`` (from the plates, else
    Z, as C3D files are written).  No rows without a C3D.
    """
    if c3d is None:
        return pd.DataFrame({"time_s": pd.Series(dtype=float)})
    report["vertical_axis"] = int(c3d.vertical_axis if c3d.vertical_axis is not None else 2)
    columns = {"time_s": np.asarray(c3d.point_time_s, dtype=float)}
    for side in SIDES:
        for role, tail in (("heel", "HEE"), ("toe", "TOE")):
            xyz = c3d.markers.get(side[0].upper() + tail)
            if xyz is None:
                continue
            for k, axis in enumerate("xyz"):
                columns[f"{side}_{role}_{axis}_m"] = np.asarray(xyz, dtype=float)[:, k]
    return pd.DataFrame(columns)


# --------------------------------------------------------------------------- joint signals
def _valid_span(table: pd.DataFrame) -> slice:
    """Rows from the first to the last where every angle is known (Nexus leaves the ends empty)."""
    angles = [c for c in table.columns if c.endswith("_angle_rad")]
    known = np.isfinite(table[angles].to_numpy(dtype=float)).all(axis=1)
    if not known.any():
        return slice(0, 0)
    rows = np.flatnonzero(known)
    return slice(int(rows[0]), int(rows[-1]) + 1)


def model_output_signals(subject: Subject, trial: Trial, c3d, side: str, report: dict, config: Mapping) -> pd.DataFrame:
    """One side's sagittal model outputs, trimmed to the frames where its angles are known.

    A model output that is missing in every frame (pyCGM2 writes empty powers) is left out,
    with a note, and the power is then the moment times the angular velocity.
    """
    from gaitstats.signals.kinematics import model_output_body_mass_kg, sagittal_model_outputs

    suffix = config["model_outputs"]["label_suffix"]
    try:
        table = sagittal_model_outputs(c3d, side, body_mass_kg=model_output_body_mass_kg(c3d, subject.mass_kg),
                                       label_suffix=suffix)
    except GaitDataError:
        _refuse_wrong_device_side(subject, c3d, side, suffix)
        raise
    empty = [c for c in table.columns if c != "time_s" and not np.isfinite(table[c].to_numpy(dtype=float)).any()]
    if empty:
        report["warnings"].append(f"{c3d.path}: {side} model output(s) {empty} have no value in any frame; "
                                  "left out (a power is then moment x angular velocity).")
    table = table.drop(columns=empty)
    span = _valid_span(table)
    trimmed = table.iloc[span].reset_index(drop=True)
    for angle in [c for c in trimmed.columns if c.endswith("_angle_rad")]:   # no NaN neighbour at the new ends
        if len(trimmed) > 1:
            trimmed[angle.replace("_angle_rad", "_velocity_rad_s")] = np.gradient(trimmed[angle].to_numpy(dtype=float),
                                                                              trimmed["time_s"].to_numpy(dtype=float))
    if len(trimmed) < len(table):
        report["warnings"].append(
            f"{c3d.path}: {side} joint angles are missing in {len(table) - len(trimmed)} frame(s) at the ends of the "
            f"trial; analysed {trimmed['time_s'].iloc[0]:.3f}-{trimmed['time_s'].iloc[-1]:.3f} s."
            if len(trimmed) else f"{c3d.path}: no frame with every {side} joint angle.")
    if len(trimmed) < 2:
        raise GaitDataError(f"{c3d.path}: the {side} joint angles (model outputs) are missing in every frame; "
                            "expected a processed trial (run the model in Nexus).")
    return trimmed


def _refuse_wrong_device_side(subject: Subject, c3d, side: str, suffix: str) -> None:
    """The C3D has the other leg's ankle model output only, and ``side`` is the device's: device_side is wrong."""
    from gaitstats.workflow.checks import wrong_device_side_cause

    if side != subject.device_side:
        return
    other = other_side(side)
    angles = set((getattr(c3d, "model_outputs", {}) or {}).get("angles", {}))
    own, theirs = f"{side[0].upper()}AnkleAngles{suffix}", f"{other[0].upper()}AnkleAngles{suffix}"
    if theirs in angles and own not in angles:
        raise GaitDataError(
            f"{subject.folder / 'subject.yaml'}: field device_side: {side}, but {c3d.path} has the ankle model "
            f"output of the {other} leg only ({theirs}, no {own}); expected the device leg's. "
            f"{wrong_device_side_cause(other)}"
        )


def joint_signals(subject: Subject, trial: Trial, log, c3d, report: dict, config: Mapping) -> pd.DataFrame:
    """The joint signals of every analysed side, one block of rows per side (``side`` column).

    The controller log's signals are the device side's; otherwise the C3D model outputs
    of each side of :attr:`Subject.sides`.  A treadmill-only trial has none (an empty
    table with ``time_s`` and ``side``).
    """
    if log is not None:
        if subject.device_side not in SIDES:
            raise GaitDataError(f"{subject.folder / 'subject.yaml'}: field device_side: trial {trial.id} has a "
                                "controller log, so the side of the device must be left or right; found none.")
        report.update(rate_hz=float(log.rate_hz_measured), joints=list(log.joints), sides=[subject.device_side])
        return log.signals().assign(side=subject.device_side)
    report["sides"] = list(subject.sides)
    if c3d is None:
        report.update(rate_hz=None, joints=[], kinematics="absent: the trial has no C3D file or controller log")
        return pd.DataFrame({"time_s": pd.Series(dtype=float), "side": pd.Series(dtype=object)})
    unused = not config["model_outputs"]["use"]
    if unused or not c3d.model_outputs.get("angles"):   # markers and plates only: no joints, the point clock kept
        why = ("model_outputs.use is false" if unused
               else f"no model outputs in the file ({c3d.path.name}: POINT:ANGLES lists none)")
        report.update(rate_hz=float(c3d.point_rate_hz), joints=[], kinematics=f"absent: {why}")
        time = np.asarray(c3d.point_time_s, dtype=float)
        return pd.concat([pd.DataFrame({"time_s": time, "side": side}) for side in subject.sides],
                         ignore_index=True)
    blocks = [model_output_signals(subject, trial, c3d, side, report, config).assign(side=side)
              for side in subject.sides]
    signals = pd.concat(blocks, ignore_index=True)
    report["rate_hz"] = float(c3d.point_rate_hz)
    report["joints"] = [j for j in ("ankle", "knee") if f"{j}_angle_rad" in signals]
    report["model_outputs"] = {"units": dict(c3d.model_output_units), "body_mass_kg_in_file": c3d.body_mass_kg,
                               "power": "file" if any(c.endswith("_power_W") for c in signals) else "moment x velocity"}
    return signals


# --------------------------------------------------------------------------- plates and belts
def plate_strikes(c3d, belt_events: Mapping[str, pd.DataFrame], *, start_s: float, file_events: pd.DataFrame,
                  config: Mapping, report: dict) -> pd.DataFrame | None:
    """Each plate contact with its foot and whether it is a clean strike; None when it cannot be told.

    Needs a C3D with force plates (corners) and foot markers.  The contacts are each plate's
    heel strike to toe-off (``belt_events``, the events the plates give); the feet's stances
    come from the file's events when it has them for both sides, else from the markers
    (Zeni et al. 2008, ``report["marker_events"]``); neither depends on the plates.
    """
    from gaitstats.signals.events import belt_contacts_s
    from gaitstats.signals.foot_placement import clean_plate_strikes, foot_marker_points, stances_from_events

    if c3d is None or not c3d.force_plates:
        return None
    if not all(foot_marker_points(c3d.markers, side) for side in SIDES):
        report["warnings"].append(f"{c3d.path}: no heel/toe markers for both feet: which foot is on which plate is "
                                  "not checked (cross-over steps cannot be found).")
        return None
    both = set(file_events["side"]) >= set(SIDES) if len(file_events) else False
    events = file_events if both else pd.DataFrame(report.get("marker_events") or [],
                                                   columns=["side", "kind", "time_s"])
    report["stances_from"] = "file events" if both else "markers (Zeni et al. 2008)"
    contacts = [belt_contacts_s(belt_events[f"belt{k + 1}"], start_s=start_s) for k in range(len(c3d.force_plates))]
    p = config["plates"]
    return clean_plate_strikes(contacts, plate_corners_m=[plate.corners_m for plate in c3d.force_plates],
                               vertical_axis=c3d.vertical_axis, point_time_s=c3d.point_time_s, markers=c3d.markers,
                               stances=stances_from_events(events), margin_m=p["foot_margin_m"],
                               match_tolerance_s=p["match_tolerance_s"],
                               plate_cop_m=[plate.cop_m for plate in c3d.force_plates], analog_time_s=c3d.analog_time_s,
                               cop_max_distance_m=p["cop_max_distance_m"])


def _belts_from_file_events(c3d, strikes: Mapping[str, np.ndarray], config: Mapping, source: str,
                            file_events) -> dict:
    """Belt -> side from the file's heel strikes of each side (any convention) matching a belt's load onsets.

    ``file_events`` is ``report["file_events"]``: ``[side, kind, time_s]`` rows of
    :func:`gaitstats.signals.file_events.file_gait_events`.
    """
    from gaitstats.signals.file_events import belt_matching_file_events

    out = {}
    for side in SIDES:
        context = side.capitalize()
        file_strikes = [t for s, kind, t in file_events if s == side and kind == "heel_strike"]
        belt = belt_matching_file_events(file_strikes, strikes, **config["alignment"]["file_events"])
        for factor in (2.0, 0.5) if belt is None and file_strikes else ():   # a time base off by 2 is a rate
            if belt_matching_file_events([t * factor for t in file_strikes], strikes,
                                         **config["alignment"]["file_events"]) is not None:
                raise GaitDataError(
                    f"{source}: the file's {context} Foot Strike events match a plate's load onsets only "
                    f"when their times are multiplied by {factor:g}; expected the events and the plates on one time "
                    f"base. Likely cause: POINT:RATE and ANALOG:RATE are {'half' if factor == 2 else 'twice'} the "
                    f"rates of the capture ({c3d.point_rate_hz:g} Hz, {c3d.analog_rate_hz:g} Hz written)."
                )
        if belt is not None and belt not in out:
            out[belt] = side
    return out


def sides_of_belts(subject: Subject, trial: Trial, c3d, grf, strikes_by_belt: Mapping[str, np.ndarray],
                   plate_table: pd.DataFrame | None, config: Mapping, report: dict) -> dict[str, str]:
    """Which foot each treadmill belt carries, for a trial without a controller log.

    In order: ``belt_sides`` in subject.yaml; the foot markers over the plates (a plate with
    ``plates.min_belt_contacts`` contacts all of one foot); the file's Foot Strike events.
    Plates that are none of these are overground plates (contacts assigned one by one).
    """
    from gaitstats.signals.foot_placement import belt_sides_from_strikes

    names = [b.name for b in grf.belts]
    if trial.belt_sides:
        unknown = sorted(set(trial.belt_sides) - set(names))
        if unknown:
            raise GaitDataError(f"{subject.folder / 'subject.yaml'}: field trials[{trial.id}].belt_sides names "
                                f"{unknown}; the trial's force data have belts {names}.")
        report["belt_sides_from"] = "subject.yaml"
        return dict(trial.belt_sides)
    from_events = (_belts_from_file_events(c3d, strikes_by_belt, config, str(c3d.path), report.get("file_events") or [])
                   if c3d and c3d.events else {})
    from_markers = (belt_sides_from_strikes(plate_table, min_contacts=config["plates"]["min_belt_contacts"])
                    if plate_table is not None else {})
    conflicts = {b: s for b, s in from_events.items() if b in from_markers and from_markers[b] != s}
    if conflicts:
        _refuse_swapped_events(c3d, conflicts, from_markers, strikes_by_belt, subject.device_side)
    if from_markers:
        report["belt_sides_from"] = "foot markers"
        return from_markers
    if from_events:
        report["belt_sides_from"] = "file events"
        return from_events
    if plate_table is None and len(names) == 2 and "treadmill" in trial.files:
        raise GaitDataError(
            f"{subject.folder / 'subject.yaml'}: trial {trial.id}: cannot tell which foot walks on which belt "
            f"({names}): no controller log, no C3D events or foot markers. Declare it, e.g. "
            f"belt_sides: {{{names[0]}: left, {names[1]}: right}}."
        )
    report["belt_sides_from"] = "none (overground plates)"
    return {}


def _refuse_swapped_events(c3d, conflicts: Mapping[str, str], from_markers: Mapping[str, str],
                           strikes_by_belt: Mapping[str, np.ndarray], device_side: str | None) -> None:
    """The file's Foot Strike events put a foot on the belt its markers say the other foot walks on."""
    from gaitstats.workflow import checks

    for belt, side in conflicts.items():
        if side != device_side:
            continue
        checks._raise_first(checks.event_side_problems(c3d, side, belt, strikes_by_belt[belt],
                                                       what="the file's Foot Strike events chose"))
    belt, side = next(iter(conflicts.items()))
    raise GaitDataError(
        f"{c3d.path}: the file's {side.capitalize()} Foot Strike events match the load onsets of {belt}, but the foot "
        f"markers put the {from_markers[belt]} foot on {belt}; expected the events' Left/Right contexts to name the "
        "foot on the plate. Likely cause: the Left/Right contexts of the C3D events are swapped."
    )


def plate_roles(c3d, grf, belt_sides: Mapping[str, str], plate_table: pd.DataFrame | None,
                belt_sides_from: str) -> dict[str, tuple[str, str]]:
    """Name and role of each C3D force plate once the feet are assigned: treadmill belt, overground or unused.

    A plate is a treadmill belt when one foot walks on it throughout the trial: ``belt_sides``
    (from subject.yaml, a controller log, the foot markers of ``plates.min_belt_contacts``
    contacts all of one foot, or the file's heel strikes matching its load onsets) names it;
    it keeps the name ``belt<k>``.  Every other plate is an overground plate, ``plate<k>``;
    one whose vertical force never changes by 50 N (:attr:`gaitstats.io.c3d.ForcePlate.loaded`,
    e.g. exactly 0 N as BTS writes unused plates) is unused.

    Returns
    -------
    dict of str to (str, str)
        Internal belt name (``belt<k>``, as :func:`gaitstats.io.treadmill.belts_from_c3d`) ->
        (name in reports and messages, role).
    """
    roles = {}
    for k, belt in enumerate(grf.belts, start=1):
        plate = c3d.force_plates[k - 1] if c3d is not None and k <= len(c3d.force_plates) else None
        if belt.name in belt_sides:
            roles[belt.name] = (belt.name, f"treadmill belt of the {belt_sides[belt.name]} foot (from {belt_sides_from})")
        elif plate is not None and not plate.loaded:
            roles[belt.name] = (f"plate{k}", "unused: never loaded (its vertical force stays within 50 N of one "
                                             "level the whole trial)")
        else:
            mine = plate_table[plate_table["plate"] == belt.name] if plate_table is not None else None
            if mine is None:
                roles[belt.name] = (f"plate{k}", "overground (no foot markers to tell which foot)")
            else:
                feet = mine["side"].dropna()
                roles[belt.name] = (f"plate{k}", f"overground: {len(mine)} contact(s), {int(mine['clean'].sum())} "
                                                 f"clean; feet {sorted(set(feet)) or 'none'}")
    return roles


def foot_carrying_spans(grf, belt_sides: Mapping[str, str], plate_table: pd.DataFrame | None,
                        contacts: Mapping[str, list], roles: Mapping[str, tuple[str, str]]) -> dict[str, list]:
    """Per plate, the interval over which it carries a foot, s: a belt's whole recording; an overground plate's
    first to last contact assigned to a foot (any contact, without foot markers); none for an unused plate."""
    spans = {}
    for belt in grf.belts:
        if belt.name in belt_sides:
            spans[belt.name] = [(-np.inf, np.inf)]
            continue
        if roles[belt.name][1].startswith("unused"):
            continue
        if plate_table is not None:
            mine = plate_table[(plate_table["plate"] == belt.name) & plate_table["side"].notna()]
            intervals = list(zip(mine["start_s"], mine["end_s"]))
        else:
            intervals = list(contacts.get(belt.name, []))
        if intervals:
            spans[belt.name] = [(min(a for a, _ in intervals), max(b for _, b in intervals))]
    return spans


def grf_table(grf, belt_sides: Mapping[str, str], plate_table: pd.DataFrame | None) -> pd.DataFrame:
    """Each foot's vertical and anterior-posterior force (:data:`GRF_COLUMNS`), N.

    A belt gives its whole force to its foot; an overground plate gives each contact to the
    foot standing on it (:func:`gaitstats.signals.foot_placement.side_vertical_forces`).
    """
    from gaitstats.signals.foot_placement import side_vertical_forces

    forces = {b.name: np.column_stack([b.vertical_N, b.force_N[:, 0]]) for b in grf.belts}
    by_side = side_vertical_forces(grf.time_s, forces, belt_sides=belt_sides, strikes=plate_table)
    table = {"time_s": grf.time_s}
    for side in SIDES:
        table[f"{side}_vertical_N"] = by_side[side][:, 0]
    for side in SIDES:
        table[f"{side}_ap_N"] = by_side[side][:, 1]
    return pd.DataFrame(table)
