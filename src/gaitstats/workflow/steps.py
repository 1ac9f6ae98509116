"""The steps of the workflow, one function per step of a job (chained by :mod:`gaitstats.workflow.jobs`).

Each function takes tables (and the subject, trial and config) and returns tables;
the job functions (:mod:`gaitstats.workflow.entrypoints`) only read and write the files.  All the
decisions about which reader, which clock, which belt and which signals a trial
has live here, so the rules stay free of ``if``.

Trial kinds
-----------
``gait``
    A trial with a controller log and/or a C3D file: signals on the capture clock
    (C3D / treadmill time; a controller log is shifted by the estimated offset),
    gait events, cycles, metrics.
``brace``
    A trial with a brace strap-force log: filtered strap forces and their peaks.
"""

from __future__ import annotations

import warnings
from typing import Any, Mapping

import numpy as np
import pandas as pd

from gaitstats.conventions import body_weight_N, joint_power_W
from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.manifest import Subject, Trial, trial_kind
from gaitstats.workflow.ingest import GRF_COLUMNS, SIDES, empty_grf, other_side

__all__ = [
    "GRF_COLUMNS",
    "collect_curves",
    "collect_lyapunov",
    "collect_spatiotemporal",
    "compute_study_stats",
    "collect_study_metrics",
    "compute_trial_metrics",
    "compute_trial_spatiotemporal",
    "detect_trial_events",
    "estimate_trial_lyapunov",
    "filter_trial",
    "ingest_trial",
    "normalize_trial_cycles",
    "stats_conditions",
    "stats_summary_row",
    "trial_kind",
]

_JOINTS = ("ankle", "knee")


def _prepend_labels(table: pd.DataFrame, labels: Mapping[str, Any]) -> pd.DataFrame:
    """Prepend one constant column per label (subject, trial, study, conditions...) to a table."""
    front = pd.DataFrame({k: [v] * len(table) for k, v in labels.items()})
    return pd.concat([front, table.reset_index(drop=True)], axis=1)


def _report_labels(report: Mapping, table: pd.DataFrame) -> pd.DataFrame:
    """Prepend subject, trial, study, condition labels and side columns to a per-trial table."""
    return _prepend_labels(table, {"subject": report["subject"], "trial": report["trial"], "study": report["study"],
                                   **report.get("conditions", {})})


def _source(subject: Subject, trial: Trial) -> str:
    return f"{subject.id}/{trial.id}"


# --------------------------------------------------------------------------- ingest
def _belt_options(config: Mapping) -> dict:
    """The event-detection settings of config ``events`` that :func:`gaitstats.signals.events.belt_events` takes."""
    ev = config["events"]
    return {key: ev[key] for key in ("toe_off_fraction_of_body_weight", "heel_strike_threshold_N",
                                      "min_contact_s", "min_swing_s")}


def _belt_event_tables(grf, *, body_weight_N: float, config: Mapping) -> dict[str, pd.DataFrame]:
    """Events on each belt, filtered as config ``filter.grf``, detected as config ``events``."""
    from gaitstats.signals.events import belt_event_tables

    spec = config["filter"]["grf"]
    return belt_event_tables(grf, body_weight_N=body_weight_N, cutoff_hz=spec["cutoff_hz"],
                             order=spec["order"], **_belt_options(config))


def _refine_offset_by_ankle_angle(log, c3d, subject: Subject, initial_offset_s: float, source: str,
                                  report: dict, config: Mapping) -> float:
    """Refine the heel-strike clock offset by matching the logged and the marker ankle angle.

    Heel strikes carry the controller's detection latency (about 10 ms plus up to one
    sample) minus the lag of the belt's load onset, so their offset is typically 5-10 ms
    too large; the least-squares match of the two ankle angles has no such bias
    (:func:`gaitstats.signals.alignment.refine_offset_by_signal`, settings config
    ``alignment.joint_angle``).  Keeps the heel-strike offset, with a report warning,
    when the markers or the fit do not allow the refinement.
    """
    from gaitstats.signals.alignment import refine_offset_by_signal
    from gaitstats.signals.kinematics import ankle_angle_from_c3d

    if "ankle" not in log.joints or subject.device_side not in ("left", "right"):
        return initial_offset_s
    try:
        time, angle = ankle_angle_from_c3d(c3d, subject.device_side)
        fit = refine_offset_by_signal(log.time_s, log.data["ankle_angle_rad"].to_numpy(dtype=float), time, angle,
                                      initial_offset_s=initial_offset_s, source=source,
                                      **config["alignment"]["joint_angle"])
    except GaitDataError as err:
        report["warnings"].append(f"clock offset kept from the heel strikes, not refined by the ankle angle: {err}")
        return initial_offset_s
    report.update(offset_method="heel strikes + joint angle",
                  time_offset_heel_strikes_s=float(initial_offset_s),
                  time_offset_joint_angle_s=float(fit.offset_s),
                  offset_refinement_s=float(fit.shift_s),
                  joint_angle_residual_rms_rad=float(fit.residual_rms),
                  joint_angle_r_squared=float(fit.r_squared),
                  joint_angle_scale=float(fit.scale),
                  joint_angle_bias_rad=float(fit.bias),
                  joint_angle_n_samples=int(fit.n_samples))
    return float(fit.offset_s)


def _new_report(subject: Subject, trial: Trial) -> dict[str, Any]:
    from gaitstats.workflow.provenance import file_sha256

    return {"subject": subject.id, "trial": trial.id, "study": trial.study,
            "conditions": dict(trial.conditions),
            "kind": trial_kind(trial), "warnings": [],
            "n_cycles_expected": trial.measurements.get("n_cycles_expected"),
            "excluded_cycles": [list(c) for c in trial.exclude_cycles],
            "sides": list(subject.sides),
            "inputs_sha256": {kind: file_sha256(path) for kind, path in trial.files.items()}}


def _reader(trial: Trial, report: dict, config: Mapping):
    """A function reading one file kind of the trial; reader warnings go to the report."""
    from gaitstats.workflow.checks import read_trial_file

    def read(kind):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GaitDataWarning)
            obj = read_trial_file(kind, trial.files[kind], config, rate_hz=trial.rate_hz.get(kind))
        report["warnings"].extend(str(w.message) for w in caught if issubclass(w.category, GaitDataWarning))
        for w in caught:
            if not issubclass(w.category, GaitDataWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return obj

    return read


def _ingest_brace(subject: Subject, trial: Trial, read, report: dict, config: Mapping,
                  ) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    from gaitstats.workflow.checks import check_brace_sources

    log = read("brace_force")
    check_brace_sources(subject, trial, log, config)
    report.update(clock="logger", rate_hz=float(log.rate_hz))
    signals = pd.DataFrame({"time_s": log.time_s, "strap_top_N": log.strap_top_N,
                            "strap_bottom_N": log.strap_bottom_N})
    return signals, empty_grf(), report


def _sync_offset_s(trial: Trial, c3d, controller_strikes: np.ndarray, source: str, config: Mapping) -> float:
    from gaitstats.signals.alignment import offset_from_sync

    sync = trial.measurements["sync_channel"]
    if c3d is None or sync not in c3d.analogs:
        raise GaitDataError(
            f"{trial.files.get('c3d', trial.files.get('treadmill'))}: sync channel {sync!r} "
            f"(measurements.sync_channel of trial {trial.id}) not found; analog channels are "
            f"{sorted(c3d.analogs) if c3d is not None else []}."
        )
    fit = offset_from_sync(controller_strikes, c3d.analog_time_s, c3d.analogs[sync], source=source,
                           **config["alignment"]["sync"])
    return fit.offset_s


def _refuse_manifest_offset(subject: Subject, trial: Trial, controller_strikes, strikes, source: str,
                            config: Mapping) -> None:
    """The manifest's clock offset matches no belt: name the field, and the unit when ms explain it.

    Called when the heel strikes do not line up at ``measurements.time_offset_s``; the offset
    the heel strikes give on their own (:func:`gaitstats.signals.events.identify_prosthetic_belt`
    without a known offset) says what the field should hold.  Returns (and the caller raises the
    alignment error) when the heel strikes do not line up at any offset either.
    """
    from gaitstats.signals.events import identify_prosthetic_belt

    known = float(trial.measurements["time_offset_s"])
    options = config["alignment"]["heel_strikes"]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GaitDataWarning)
            found = identify_prosthetic_belt(controller_strikes, strikes, source=source, **options).alignment.offset_s
    except GaitDataError:
        return
    tolerance = options["match_tolerance_s"]
    causes = [(known * 1e-3, "the offset is in ms, not s (/1000)"),
              (-known, "the offset has the opposite sign (expected controller time minus capture time)")]
    cause = next((why for value, why in causes if abs(value - found) <= tolerance),
                 "the offset belongs to another trial or was measured on another clock")
    raise GaitDataError(
        f"{subject.folder / 'subject.yaml'}: field trials[{trial.id}].measurements.time_offset_s: {known:g} s; at "
        f"this offset no belt's heel strikes line up with the heel sensor of {trial.files['controller_log']}, but "
        f"they do at {found:.4g} s (within {tolerance:g} s). Likely cause: {cause}; write {found:.4g} or remove the "
        "field (the offset is then found from the heel strikes)."
    )


def _align_controller_log(subject: Subject, trial: Trial, log, c3d, strikes, report: dict,
                          config: Mapping) -> float:
    """Offset of the controller clock from the capture clock, and the prosthetic belt (into the report).

    A manifest offset or a sync pulse is exact; otherwise the controller's heel-strike
    detections are matched to the belts' load onsets (they carry the controller's
    detection latency, ~10 ms in AMPRO II) and refined with the marker ankle angle.
    """
    from gaitstats.signals.events import identify_prosthetic_belt, phase_reset_times_s

    source = _source(subject, trial)
    controller_strikes = phase_reset_times_s(log.time_s, log.data["phase"])
    known = trial.measurements.get("time_offset_s")
    if known is None and trial.measurements.get("sync_channel") is not None:
        known = _sync_offset_s(trial, c3d, controller_strikes, source, config)
        report["offset_method"] = "sync"
    try:
        ident = identify_prosthetic_belt(controller_strikes, strikes, time_offset_s=known, source=source,
                                         **config["alignment"]["heel_strikes"])
    except GaitDataError:
        if trial.measurements.get("time_offset_s") is not None:
            _refuse_manifest_offset(subject, trial, controller_strikes, strikes, source, config)
        raise
    offset = known if known is not None else ident.alignment.offset_s
    report.setdefault("offset_method", "manifest" if trial.measurements.get("time_offset_s") is not None
                      else "heel strikes")
    if known is None and c3d is not None and c3d.markers:
        offset = _refine_offset_by_ankle_angle(log, c3d, subject, offset, source, report, config)
    report.update(time_offset_s=float(offset), prosthetic_belt=ident.belt,
                  alignment_residual_rms_s=float(ident.alignment.residual_rms_s),
                  alignment_residual_max_s=float(ident.alignment.residual_max_s),
                  alignment_n_matched=int(ident.alignment.n_matched))
    return float(offset)


def ingest_trial(subject: Subject, trial: Trial, config: Mapping,
                 ) -> tuple[pd.DataFrame, pd.DataFrame, dict, pd.DataFrame]:
    """Read every raw file of a trial and put them on one clock, in SI units.

    Returns
    -------
    signals : DataFrame
        ``time_s`` (capture clock for gait trials with a C3D or treadmill file, else the
        controller or logger clock) and the signals: joint angles, velocities, internal
        moments, controller parameters, ``phase``, ``state``, ``heel_contact``; for brace
        trials ``strap_top_N``, ``strap_bottom_N``.
    grf : DataFrame
        :data:`GRF_COLUMNS` on the capture clock at the GRF rate (no rows when the trial
        has no force data).
    report : dict
        Kind, clock, sampling rates, which belt carries the prosthetic foot, the clock
        offset and how it was found, and every reader warning.
    foot_markers : DataFrame
        ``time_s`` (capture clock) and the heel and toe markers of each foot the C3D has,
        lab frame, m (``left_heel_x_m`` ...; :func:`gaitstats.workflow.ingest.foot_marker_table`);
        no rows without a C3D.
    """
    report = _new_report(subject, trial)
    read = _reader(trial, report, config)
    if report["kind"] == "brace":
        return (*_ingest_brace(subject, trial, read, report, config), ingest_markers_none())
    from gaitstats.workflow import checks

    from gaitstats.workflow import ingest

    log, c3d, grf = ingest.gait_sources(trial, read, config)
    if c3d is not None:
        c3d = ingest.mapped_markers(c3d, report, config)
    signals = ingest.joint_signals(subject, trial, log, c3d, report, config)
    report["device_side"] = subject.device_side
    file_events = _file_event_table(c3d, report)
    report["file_events"] = file_events[["side", "kind", "time_s"]].values.tolist()
    if c3d is not None and c3d.markers:
        from gaitstats.signals.foot_placement import marker_gait_events

        report["marker_events"] = marker_gait_events(c3d.point_time_s, c3d.markers,
                                                     vertical_axis=c3d.vertical_axis or 2).values.tolist()
    marker_events = bool(report.get("marker_events"))
    joint_columns = [c for c in signals.columns if c not in ("time_s", "side")]
    for _, block in signals.groupby("side", sort=False) if joint_columns else ():
        checks.check_gait_sources(subject, trial, config, log=log, c3d=c3d, grf=grf,
                                  signals=block.drop(columns="side"), marker_events=marker_events)
    if not joint_columns:
        checks.check_gait_sources(subject, trial, config, log=log, c3d=c3d, grf=grf, signals=None,
                                  marker_events=marker_events)
    markers = ingest.foot_marker_table(c3d, report)
    checks._raise_first(checks.requirement_problems(trial, config, signals=signals, has_force=grf is not None,
                                                    foot_markers=markers, report=report))
    if grf is None:
        report.update(clock="controller" if log is not None else "capture", belt_sides={},
                      time_offset_s=None if log is not None else 0.0)
        return signals, empty_grf(), report, markers
    weight_N = body_weight_N(subject.mass_kg)
    belt_events = _belt_event_tables(grf, body_weight_N=weight_N, config=config)
    strikes = {b: t.loc[t["kind"] == "heel_strike", "time_s"].to_numpy() for b, t in belt_events.items()}
    plates = None
    if "treadmill" not in trial.files:
        plates = ingest.plate_strikes(c3d, belt_events, start_s=float(grf.time_s[0]), file_events=file_events,
                                      config=config, report=report)
    report["plate_strikes"] = None if plates is None else plates.values.tolist()
    if log is not None:
        offset = _align_controller_log(subject, trial, log, c3d, strikes, report, config)
        signals["time_s"] = signals["time_s"] - offset   # controller clock -> capture clock
        belt = report["prosthetic_belt"]
        sides = {belt: subject.device_side}
        sides.update({b.name: other_side(subject.device_side) for b in grf.belts if b.name != belt})
        report["belt_sides_from"] = "controller heel strikes"
        if c3d is not None:   # cross-checks: the controller's angle and the C3D's events against the capture
            checks._raise_first(checks.angle_agreement_problems(log, c3d, subject.device_side, offset, config))
            report["warnings"].extend(checks.event_side_problems(
                c3d, subject.device_side, belt, strikes[belt], what="the controller's heel strikes chose"))
    else:
        sides = ingest.sides_of_belts(subject, trial, c3d, grf, strikes, plates, config, report)
        _check_device_belt(subject, trial, c3d, sides, strikes)
        report.update(time_offset_s=0.0, offset_method="same clock (C3D)" if c3d is not None else "one file")
    report["belt_sides"] = sides
    if "treadmill" not in trial.files:   # C3D force plates: belts or overground plates, by the verdicts
        _name_c3d_plates(c3d, grf, sides, plates, belt_events, report, config)
    report["clock"] = "capture"
    report["grf_rate_hz"] = float(grf.rate_hz_measured)
    report["body_weight_N"] = weight_N
    return signals, ingest.grf_table(grf, sides, plates), report, markers


def ingest_markers_none() -> pd.DataFrame:
    """The foot-marker table of a trial without a C3D: ``time_s`` only, no rows."""
    return pd.DataFrame({"time_s": pd.Series(dtype=float)})


def _name_c3d_plates(c3d, grf, sides: Mapping[str, str], plates: pd.DataFrame | None,
                     belt_events: Mapping[str, pd.DataFrame], report: dict, config: Mapping) -> None:
    """Name each C3D plate (``belt<k>`` or ``plate<k>``), note the unused ones, refuse a stuck one that carries a foot."""
    from gaitstats.signals.events import belt_contacts_s
    from gaitstats.workflow import checks, ingest

    roles = ingest.plate_roles(c3d, grf, sides, plates, str(report.get("belt_sides_from")))
    if set(roles) - set(sides):   # overground or unused plates: each plate's name and role (belt_sides names belts)
        report["plates"] = {name: role for name, role in roles.values()}
    report["warnings"].extend(f"{c3d.path}: {name} is {role}; it gives no events or GRF."
                              for name, role in roles.values() if role.startswith("unused"))
    if plates is not None:
        report["plate_strikes"] = plates.assign(plate=plates["plate"].map(lambda b: roles[b][0])).values.tolist()
    contacts = {b: belt_contacts_s(t, start_s=float(grf.time_s[0])) for b, t in belt_events.items()}
    spans = ingest.foot_carrying_spans(grf, sides, plates, contacts, roles)
    checks._raise_first(checks.force_flat_run_problems(grf, spans=spans, config=config,
                                                       names={b: name for b, (name, _) in roles.items()}))


def _file_event_table(c3d, report: dict) -> pd.DataFrame:
    """The file's heel strikes and toe-offs; the warning naming the events left out goes to the report."""
    from gaitstats.signals.file_events import file_gait_events

    if c3d is None:
        return pd.DataFrame({"side": [], "kind": [], "time_s": []})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GaitDataWarning)
        table = file_gait_events(c3d.events, source=str(c3d.path))
    report["warnings"].extend(str(w.message) for w in caught)
    return table


def _check_device_belt(subject: Subject, trial: Trial, c3d, sides: Mapping[str, str], strikes) -> None:
    """A device trial without a controller log: the device foot must have a belt, on the side of its heel marker."""
    from gaitstats.workflow import checks

    if subject.device_side not in SIDES:
        return
    belts = [b for b, s in sides.items() if s == subject.device_side]
    if not belts and len(strikes) == 2:   # a treadmill (a belt per foot); overground plates need no belt
        raise GaitDataError(
            f"{trial.files.get('c3d', trial.files.get('treadmill'))}: cannot tell which force plate carries the "
            f"{subject.device_side} (device) foot: no controller log, no belt_sides in subject.yaml, no foot "
            f"markers over the plates, and fewer than 2 of the file's {subject.device_side.capitalize()} Foot "
            "Strike events match a plate's load onset. Add Foot Strike events for that side in Nexus, or declare "
            "belt_sides."
        )
    if belts and c3d is not None:
        checks._raise_first(checks.event_side_problems(c3d, subject.device_side, belts[0], strikes[belts[0]],
                                                       what="the file's Foot Strike events chose"))


# --------------------------------------------------------------------------- filter
def filter_trial(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping,
                 ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Zero-lag low-pass filter every measured signal with the cut-off of its kind, side by side.

    Which cut-off a column gets: :func:`gaitstats.signals.filtering.filter_kind`.  Joint
    power is derived here, from the filtered moment and angular velocity
    (:func:`gaitstats.conventions.joint_power_W`), unless the file has its own.  C3D model
    outputs may have gaps: :func:`gaitstats.signals.filtering.butterworth_lowpass_with_gaps`
    (config ``filter.max_gap_s``; each gap is noted in the report's warnings).
    """
    source = f"{report['subject']}/{report['trial']}"
    gaps = "model_outputs" in report
    blocks = [_filter_table(block, float(report["rate_hz"]), config, f"{source} {side}", report, gaps=gaps)
              for side, block in signals.groupby("side", sort=False)] if len(signals) and "side" in signals \
        else [_filter_table(signals, float(report["rate_hz"]), config, source, report)] if len(signals) \
        else [signals.copy()]
    filtered = pd.concat(blocks, ignore_index=True) if len(blocks) > 1 else blocks[0]
    for joint in _JOINTS:  # a power the file has (C3D model outputs) is kept, filtered as a moment
        if (f"{joint}_power_W" not in filtered and f"{joint}_moment_Nm" in filtered
                and f"{joint}_velocity_rad_s" in filtered):
            filtered[f"{joint}_power_W"] = joint_power_W(filtered[f"{joint}_moment_Nm"],
                                                         filtered[f"{joint}_velocity_rad_s"])
    filtered_grf = _filter_table(grf, float(report["grf_rate_hz"]), config, source, report) if len(grf) else grf
    return filtered, filtered_grf


def _filter_table(table: pd.DataFrame, rate: float, config: Mapping, source: str, report: Mapping, *,
                  gaps: bool = False) -> pd.DataFrame:
    from gaitstats.signals.filtering import butterworth_lowpass, butterworth_lowpass_with_gaps, filter_kind

    out = table.copy()
    gap_columns: dict[str, list[str]] = {}
    for col in table.columns:
        kind = filter_kind(col)
        if kind is None or len(table) == 0:
            continue
        spec = config["filter"][kind]
        values = table[col].to_numpy(dtype=float)
        if gaps:
            out[col], notes = butterworth_lowpass_with_gaps(values, sampling_rate_hz=rate, cutoff_hz=spec["cutoff_hz"],
                                                            order=spec["order"], max_gap_s=config["filter"]["max_gap_s"],
                                                            name=source)
            for note in notes:
                gap_columns.setdefault(note, []).append(col)
        else:
            out[col] = butterworth_lowpass(values, sampling_rate_hz=rate, cutoff_hz=spec["cutoff_hz"],
                                           order=spec["order"], name=f"{source} {col}")
    for note, columns in gap_columns.items():   # one line per gap, naming its columns
        report["warnings"].append(f"{source} {', '.join(columns)}: {note.removeprefix(f'{source}: ')}")
    return out


# --------------------------------------------------------------------------- events
def detect_trial_events(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping) -> pd.DataFrame:
    """Heel strikes and toe-offs of both feet (the controller's: the device foot), capture clock.

    Config ``events.source``: ``file`` takes the capture file's own events (checked by a
    clinician in Nexus; :func:`gaitstats.signals.file_events.file_gait_events`); ``force``
    detects them on each foot's treadmill belt: heel strike at load onset, toe-off when the
    belt's vertical force falls below the configured fraction of body weight (thesis §2.1,
    :func:`gaitstats.signals.events.belt_events`), and a trial without force data falls back
    to its controller's events; ``controller`` uses the heel sensor and the controller's
    swing state (:func:`gaitstats.signals.events.controller_toe_offs`); ``markers`` the
    foot and pelvis markers (Zeni et al. 2008,
    :func:`gaitstats.signals.foot_placement.marker_gait_events`); ``auto`` the file's events
    when they cover the trial (:func:`gaitstats.signals.file_events.file_events_cover`), else
    force, else controller, else markers.  Columns: ``side`` (left/right), ``limb``
    (prosthetic/intact for a device subject, else empty), ``kind``, ``time_s``, ``sample``,
    ``source`` (which, per event).
    """
    source = _event_source(signals, grf, report, config)
    if source == "file":
        events = _file_events(signals, grf, report)
    elif source == "force":
        events = _force_events(grf, report, config)
    elif source == "markers":
        events = _marker_events(signals, grf, report)
    else:
        events = _controller_trial_events(signals, report, config)
    device = report.get("device_side")
    events["limb"] = ["" if device not in SIDES else ("prosthetic" if s == device else "intact")
                      for s in events["side"]]
    return events.sort_values(["side", "time_s"], kind="stable").reset_index(drop=True)[
        ["side", "limb", "kind", "time_s", "sample", "source"]]


def _belted_sides(report: Mapping) -> set:
    return set((report.get("belt_sides") or {}).values())


def _event_source(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping) -> str:
    """Which events a trial uses (config ``events.source``); a source the trial lacks is an error naming it."""
    from gaitstats.signals.file_events import file_events_cover

    wanted = config["events"]["source"]
    name = f"{report['subject']}/{report['trial']}"
    sides = list(report["sides"])
    has = {"file": bool(report.get("file_events")),
           "force": len(grf) > 0 and set(sides) <= _belted_sides(report),
           "controller": "heel_contact" in signals and "state" in signals,
           "markers": bool(report.get("marker_events"))}
    if wanted == "force" and not len(grf) and has["controller"]:
        return "controller"   # detection: the controller's own events where there are no plates
    if wanted != "auto":
        if not has[wanted]:
            lacks = {"file": "C3D events", "controller": "controller log", "markers": "pelvis and foot markers",
                     "force": (f"treadmill belt for each analysed side {sides} (plates: {report.get('belt_sides')}, "
                               f"found from {report.get('belt_sides_from')}); overground plates do not give every "
                               "event" if len(grf) else "force data")}[wanted]
            raise GaitDataError(f"{name}: events.source is {wanted!r} but the trial has no {lacks}; "
                                "use events.source auto or another source.")
        return wanted
    if has["file"]:
        time = (grf if len(grf) else signals)["time_s"].to_numpy()
        table = pd.DataFrame(report["file_events"], columns=["side", "kind", "time_s"])
        ev = config["events"]
        if all(file_events_cover(table, side=side, start_s=float(np.min(time)), end_s=float(np.max(time)),
                                 min_strikes=ev["file_min_strikes"], min_span_fraction=ev["file_min_span_fraction"])
               for side in sides):
            return "file"
    if has["force"]:
        return "force"
    if has["file"] and all(((table["side"] == side) & (table["kind"] == "heel_strike")).sum() >= 2 for side in sides):
        return "file"   # overground: the file's events are all the events there are
    if has["file"] and not has["markers"] and any(
            ((table["side"] == side) & (table["kind"] == "heel_strike")).sum() >= 2 for side in sides):
        return "file"   # the file's events give one side's cycles, and nothing gives the other's
    for option in ("controller", "markers"):
        if has[option]:
            return option
    markers = report.get("markers") or {}
    missing = [r for r in markers.get("missing", ()) if r.endswith(("heel", "toe", "asis", "psis", "sacrum",
                                                                    "greater_trochanter"))]
    hint = (f" The marker roles {missing} were not found (preset {markers.get('preset')}): if the file has them "
            "under other names, map them (config markers.map or subject.yaml settings.markers.map, "
            "docs/other-labs.md)." if markers else "")
    raise GaitDataError(f"{name}: no gait events: no C3D events covering the trial for {sides}, no treadmill belt "
                        "per foot, no controller log with a heel sensor and no pelvis and foot markers; add "
                        "events to the file, or analyse one side only (analysed_side)." + hint)


def _sampled(table: pd.DataFrame, signals: pd.DataFrame, grf: pd.DataFrame, source: str) -> pd.DataFrame:
    # the signals of a C3D hold one block of rows per side: their frames are the union of the blocks' times
    time = grf["time_s"].to_numpy() if len(grf) else np.unique(signals["time_s"].to_numpy())
    table["sample"] = np.clip(np.searchsorted(time, table["time_s"].to_numpy()), 0, len(time) - 1).astype(np.int64)
    table["source"] = source
    return table


def _file_events(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping) -> pd.DataFrame:
    """The file's own events (both sides) as the events table."""
    return _sampled(pd.DataFrame(report["file_events"], columns=["side", "kind", "time_s"]), signals, grf, "file")


def _marker_events(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping) -> pd.DataFrame:
    """Events from the markers (Zeni et al. 2008), found at ingest."""
    return _sampled(pd.DataFrame(report["marker_events"], columns=["side", "kind", "time_s"]), signals, grf,
                    "markers")


def _force_events(grf: pd.DataFrame, report: Mapping, config: Mapping) -> pd.DataFrame:
    from gaitstats.signals.events import belt_events

    tables = []
    for side in sorted(_belted_sides(report)):
        t = belt_events(grf["time_s"].to_numpy(), grf[f"{side}_vertical_N"].to_numpy(),
                        body_weight_N=float(report["body_weight_N"]), belt=side, **_belt_options(config))
        t = t.rename(columns={"belt": "side"})
        t["source"] = "grf"
        tables.append(t)
    return pd.concat(tables, ignore_index=True)


def _controller_trial_events(signals: pd.DataFrame, report: Mapping, config: Mapping) -> pd.DataFrame:
    from gaitstats.signals.events import controller_events, controller_toe_offs

    time = signals["time_s"].to_numpy()
    strikes = controller_events(time, signals["heel_contact"].to_numpy(),
                                debounce_s=config["events"]["controller_debounce_s"],
                                source=f"{report['subject']}/{report['trial']}")
    offs = controller_toe_offs(time, signals["state"].to_numpy())
    events = pd.concat([strikes, offs], ignore_index=True).rename(columns={"belt": "side"})
    events["side"] = report["device_side"]
    events["source"] = "controller"
    return events


# --------------------------------------------------------------------------- cycles
def normalize_trial_cycles(signals: pd.DataFrame, grf: pd.DataFrame, events: pd.DataFrame, report: Mapping,
                           config: Mapping) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Cycles of each analysed side, heel strike to heel strike, at ``cycles.n_points`` points.

    Returns
    -------
    cycles : DataFrame
        Long table: ``side, cycle, cycle_pct`` and the joint signals (SI) plus, where the
        trial has force data, ``grf_vertical_N`` (that foot's belt or plate).  Kinetics and
        GRF are NaN in a cycle whose ``kinetics_excluded`` says why.
    cycle_table : DataFrame
        One row per cycle: ``side``, times, ``stance_pct``, outlier flag, the toe-off state
        (``ankle_angle_rad_at_toe_off``, ``ankle_velocity_rad_s_at_toe_off``), ``excluded``
        (why the cycle is left out of everything: subject.yaml, a stance % outside
        ``cycles.stance_pct_band``, a cross-over step dating its events, missing angles) and
        ``kinetics_excluded`` (why its kinetics and GRF are not used: no clean plate strike,
        missing moments).
    """
    from gaitstats.plausibility import cycle_count_warning

    source = f"{report['subject']}/{report['trial']}"
    longs, tables = [], []
    strikes = {side: int(((events["side"] == side) & (events["kind"] == "heel_strike")).sum())
               for side in report["sides"]}
    for side in report["sides"]:
        if strikes[side] < 2 and any(n >= 2 for n in strikes.values()):   # the file allows the other side only
            note = (f"{source} {side}: no cycles: {strikes[side]} heel strike(s) of the {side} foot (events from "
                    f"{', '.join(sorted(set(events['source']))) or 'nowhere'})")
            report["warnings"].append(note + "; the other side is analysed alone.")
            report.setdefault("sides_without_cycles", {})[side] = note
            continue
        block = signals[signals["side"] == side].drop(columns="side").reset_index(drop=True)
        long, table = _side_cycles(block, grf, events[events["side"] == side], side, report, config,
                                   f"{source} {side}")
        if len(table) and not table["stance_pct"].notna().any():   # no toe-off inside any cycle
            offs = events.loc[(events["side"] == side) & (events["kind"] == "toe_off"), "time_s"].round(3).tolist()
            why = (f"{source} {side}: no gait cycle of the {side} foot has a toe-off between its heel strikes "
                   f"(cycles {[(round(a, 3), round(b, 3)) for a, b in zip(table['start_s'], table['end_s'])]} s, "
                   f"toe-offs at {offs} s, events from {', '.join(sorted(set(events['source'])))})")
            report["warnings"].append(why + "; the side is left out.")
            report.setdefault("sides_without_cycles", {})[side] = why
            continue
        longs.append(long)
        tables.append(table)
    if not tables:
        raise GaitDataError("; ".join(report["sides_without_cycles"].values()) + ". Expected a toe-off in each "
                            "stance: check the file's events (or events.source).")
    long = pd.concat(longs, ignore_index=True)
    table = _mark_excluded_cycles(pd.concat(tables, ignore_index=True), report, source)
    expected = report.get("n_cycles_expected")
    counted = next(s for s in report["sides"] if s not in report.get("sides_without_cycles", {}))
    note = cycle_count_warning(int((table["side"] == counted).sum()), expected,
                               tolerance=config["plausibility"]["n_cycles_tolerance"], source=source)
    if note and note not in report["warnings"]:
        report["warnings"].append(note)
    return _report_labels(report, long), _report_labels(report, table)


def _kinetic_columns(columns, report: Mapping) -> list[str]:
    """Columns that need a clean plate strike: the GRF, and inverse-dynamics kinetics of a C3D file."""
    inverse_dynamics = "model_outputs" in report
    return [c for c in columns if c == "grf_vertical_N"
            or (inverse_dynamics and c.endswith(("_moment_Nm", "_power_W")))]


def _side_cycles(signals: pd.DataFrame, grf: pd.DataFrame, events: pd.DataFrame, side: str, report: Mapping,
                 config: Mapping, source: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    from gaitstats.signals.cycles import cycle_signal_columns, cycle_table, missing_in_cycles, normalize_to_cycles

    cfg = config["cycles"]
    strikes = events.loc[events["kind"] == "heel_strike", "time_s"].to_numpy()
    offs = events.loc[events["kind"] == "toe_off", "time_s"].to_numpy()
    if strikes.size < 2:
        raise GaitDataError(f"{source}: {strikes.size} heel strike(s) of the {side} foot; a gait cycle needs two "
                            f"(events from {', '.join(sorted(set(events['source']))) or 'nowhere'}). Add the "
                            f"events, or analyse the other side only (analysed_side in subject.yaml).")
    if not len(signals):   # a treadmill-only trial: cycles on the GRF's clock
        signals = grf[["time_s"]]
    time = signals["time_s"].to_numpy()
    arrays = {c: signals[c].to_numpy(dtype=float) for c in cycle_signal_columns(list(signals.columns))}
    state = {c: signals[c].to_numpy() for c in ("ankle_angle_rad", "ankle_velocity_rad_s") if c in signals}
    table = cycle_table(strikes, toe_offs_s=offs, outlier_max_robust_z=cfg["outlier_max_robust_z"],
                        time_s=time, signals=state)
    table = table[(table["start_s"] >= time[0]) & (table["end_s"] <= time[-1])].reset_index(drop=True)
    bounds = np.append(table["start_s"].to_numpy(), table["end_s"].to_numpy()[-1:]) if len(table) else strikes
    kinetic = _kinetic_columns([*arrays, "grf_vertical_N"] if len(grf) else arrays, report)
    missing = missing_in_cycles(time, arrays, table["start_s"].to_numpy(), table["end_s"].to_numpy())
    excluded, kinetics = _cycle_verdicts(table, side, missing, kinetic, report, config,
                                         events_from_plates=bool(len(events)) and (events["source"] == "grf").all())
    long = normalize_to_cycles(time, {c: _bridge(v) for c, v in arrays.items()}, bounds,
                               n_points=int(cfg["n_points"]), source=source)
    if len(grf):   # on the GRF's own clock (its rate is higher than the joint signals')
        g = normalize_to_cycles(grf["time_s"].to_numpy(), {"grf_vertical_N": grf[f"{side}_vertical_N"].to_numpy()},
                                bounds, n_points=int(cfg["n_points"]), source=source)
        long = long.merge(g[["cycle", "cycle_pct", "grf_vertical_N"]], on=["cycle", "cycle_pct"], how="inner")
    if len(table):
        long["cycle"] = table["cycle"].to_numpy()[long["cycle"].to_numpy()]
    kinematics_gone = {c for k, c in enumerate(table["cycle"])
                       if any(m[k] for col, m in missing.items() if col not in kinetic)}
    long = long[~long["cycle"].isin(kinematics_gone)].copy()
    no_kinetics = {c for c, why in zip(table["cycle"], kinetics) if why}
    long.loc[long["cycle"].isin(no_kinetics), kinetic] = np.nan
    table = table.assign(excluded=excluded, kinetics_excluded=kinetics)
    table.insert(0, "side", side)
    long.insert(0, "side", side)
    return long.reset_index(drop=True), table


def _bridge(values: np.ndarray) -> np.ndarray:
    """Missing samples bridged linearly, only so a cycle can be resampled; its verdict says it is missing."""
    ok = np.isfinite(values)
    if ok.all() or ok.sum() < 2:
        return values
    out = values.copy()
    out[~ok] = np.interp(np.flatnonzero(~ok), np.flatnonzero(ok), values[ok])
    return out


def _cycle_verdicts(table: pd.DataFrame, side: str, missing: Mapping[str, np.ndarray], kinetic: list[str],
                    report: Mapping, config: Mapping, *, events_from_plates: bool) -> tuple[list[str], list[str]]:
    """Per cycle: why it is excluded, and why its kinetics are (empty strings where not)."""
    from gaitstats.signals.foot_placement import STRIKE_COLUMNS, cycle_plate_reasons

    low, high = config["cycles"]["stance_pct_band"]
    plates = report.get("plate_strikes")
    starts = table["start_s"].to_numpy()
    if plates is not None:
        strikes = pd.DataFrame(plates, columns=list(STRIKE_COLUMNS))
        plate = cycle_plate_reasons(starts, side=side, strikes=strikes,
                                    tolerance_s=config["plates"]["match_tolerance_s"])
    elif "grf_vertical_N" in kinetic and side not in _belted_sides(report):
        plate = [f"no force plate is assigned to the {side} foot"] * len(table)
    else:
        plate = [""] * len(table)
    excluded, kinetics = [], []
    for k, stance in enumerate(table["stance_pct"].to_numpy(dtype=float)):
        gone = [c for c, m in missing.items() if m[k] and c not in kinetic]
        lost = [c for c, m in missing.items() if m[k] and c in kinetic]
        why = ""
        if gone:
            why = f"missing {', '.join(gone)} inside the cycle (a gap longer than filter.max_gap_s)"
        elif plate[k] and events_from_plates and side in _belted_sides(report):
            why = f"events dated by a plate that is not this foot's alone: {plate[k]}"
        elif np.isfinite(stance) and not low <= stance <= high:
            why = f"stance {stance:.1f} % outside cycles.stance_pct_band [{low:g}, {high:g}] %"
        excluded.append(why)
        kinetics.append(plate[k] or (f"missing {', '.join(lost)} inside the cycle" if lost else ""))
    return excluded, kinetics


def _mark_excluded_cycles(table: pd.DataFrame, report: Mapping, source: str) -> pd.DataFrame:
    """Add subject.yaml's ``exclude_cycles`` reasons to the cycle table's ``excluded`` column."""
    sides = list(report["sides"])
    reasons = {}
    for cycle, reason, side in report.get("excluded_cycles") or ():
        if side is None and len(sides) > 1:
            raise GaitDataError(f"{source}: exclude_cycles names cycle {cycle} without a side, but both sides are "
                                "analysed; add side: left or side: right.")
        reasons[(side or sides[0], int(cycle))] = str(reason)
    have = set(zip(table["side"], table["cycle"]))
    unknown = sorted(set(reasons) - have)
    if unknown:
        report["warnings"].append(f"{source}: exclude_cycles names cycle(s) {[c for _, c in unknown]}, which the "
                                  f"trial does not have (cycles {table['cycle'].min()}..{table['cycle'].max()}); "
                                  "ignored.")
    mine = [reasons.get((s, int(c)), "") for s, c in zip(table["side"], table["cycle"])]
    return table.assign(excluded=[m or e for m, e in zip(mine, table["excluded"])])


# --------------------------------------------------------------------------- metrics
def _analysed(cycle_table: pd.DataFrame, study_cfg: Mapping, source: str) -> pd.DataFrame:
    """The cycles the study's metrics use (config ``studies.<study>.cycles``)."""
    from gaitstats.metrics.gait import analysed_cycles

    spec = study_cfg["cycles"]
    return analysed_cycles(cycle_table, first=spec["first"], count=spec["count"], source=source)


def _brace_trial_metrics(subject: Subject, trial: Trial, config: Mapping, signals: pd.DataFrame,
                         report: Mapping) -> pd.DataFrame:
    from gaitstats.metrics.brace import strap_force_peaks

    spec = config["filter"]["brace_force"]
    peaks = strap_force_peaks(signals["strap_top_N"], signals["strap_bottom_N"],
                              sampling_rate_hz=float(report["rate_hz"]),
                              cutoff_hz=spec["cutoff_hz"], order=spec["order"], source=_source(subject, trial))
    m = trial.measurements
    values = {**peaks, "f0_top_N": m["brace_f0_top_N"], "f0_bottom_N": m["brace_f0_bottom_N"],
              "migration_mm": m["migration_mm"]}
    rows = [{"metric": name, "mean": float(value), "sd": np.nan, "n_cycles": 0} for name, value in values.items()]
    return _label(pd.DataFrame(rows), subject, trial)


def compute_trial_metrics(subject: Subject, trial: Trial, config: Mapping, *, cycles: pd.DataFrame | None = None,
                          cycle_table: pd.DataFrame | None = None, signals: pd.DataFrame | None = None,
                          report: Mapping | None = None) -> pd.DataFrame:
    """Per-trial metrics in long form: one row per metric with mean, SD and n.

    Gait trials: the peak metrics of :mod:`gaitstats.metrics.gait` per analysed cycle
    (the study's ``cycles`` setting), their mean and SD, and the stance percentage.
    Brace trials (``signals`` and ``report``: the ingested strap forces and their
    ingest report): the peak of each sensor's 10-Hz filtered force (:func:`gaitstats.metrics.brace.strap_force_peaks`) with the
    fit forces and the measured migration, for the study-level normalisation.
    """
    if trial_kind(trial) == "brace":
        return _brace_trial_metrics(subject, trial, config, signals, report)
    from gaitstats.metrics.gait import gait_cycle_metrics, summarize_trial_metrics

    out = []
    for side in cycle_table["side"].unique():
        source = f"{_source(subject, trial)} {side}"
        table = cycle_table[cycle_table["side"] == side]
        chosen = _analysed(table, config["studies"][trial.study], source)
        mine = cycles[(cycles["side"] == side) & cycles["cycle"].isin(chosen["cycle"])]
        per_cycle = gait_cycle_metrics(mine, chosen, mass_kg=subject.mass_kg, source=source)
        per_cycle = per_cycle.merge(chosen[["cycle", "stance_pct"]], on="cycle")
        out.append(_label(summarize_trial_metrics(per_cycle), subject, trial, side=side))
    return pd.concat(out, ignore_index=True)


def _belt_speed_m_s(trial: Trial, config: Mapping) -> float:
    """A treadmill trial's belt speed: ``measurements.belt_speed_m_s``, else the condition config names; NaN."""
    speed = trial.measurements.get("belt_speed_m_s")
    if speed is None:
        speed = trial.conditions.get(config["spatiotemporal"]["belt_speed_condition"])
    try:
        return float(speed)
    except (TypeError, ValueError):
        return float("nan")


def compute_trial_spatiotemporal(subject: Subject, trial: Trial, config: Mapping, *, events: pd.DataFrame,
                                 cycle_table: pd.DataFrame, foot_markers: pd.DataFrame, report: dict,
                                 ) -> pd.DataFrame:
    """Stride and step times, cadence, stance / swing / double support, step length and width, speed per cycle.

    :func:`gaitstats.metrics.spatiotemporal.cycle_spatiotemporal` on the trial's events and
    cycles; the distances need both heel markers on the capture clock.  The walking
    direction and whether the subject walks in place come from the heels
    (:func:`gaitstats.metrics.spatiotemporal.forward_direction`, config
    ``spatiotemporal.stationary_speed_m_s``); on a treadmill the belt speed is the trial's
    ``measurements.belt_speed_m_s`` or its condition ``spatiotemporal.belt_speed_condition``.
    What was (not) computed and why goes to ``report["spatiotemporal"]``.
    """
    from gaitstats.metrics.spatiotemporal import cycle_spatiotemporal, forward_direction

    heels = {side: foot_markers[[f"{side}_heel_{a}_m" for a in "xyz"]].to_numpy(dtype=float) for side in SIDES
             if f"{side}_heel_x_m" in foot_markers}
    toes = {side: foot_markers[[f"{side}_toe_{a}_m" for a in "xyz"]].to_numpy(dtype=float) for side in SIDES
            if f"{side}_toe_x_m" in foot_markers}
    note = {"times": "from the events"}
    forward, belt = None, 0.0
    time = foot_markers["time_s"].to_numpy(dtype=float)
    if len(heels) == 2 and report.get("clock") == "capture":
        forward, in_place, how = forward_direction(heels, toes, vertical_axis=int(report["vertical_axis"]),
                                                   stationary_speed_m_s=config["spatiotemporal"][
                                                       "stationary_speed_m_s"], time_s=time)
        note["walking"] = how
        if in_place:
            belt = _belt_speed_m_s(trial, config)
            note["belt_speed_m_s"] = belt if np.isfinite(belt) else (
                f"unknown: no measurements.belt_speed_m_s or condition "
                f"{config['spatiotemporal']['belt_speed_condition']!r}; stride length and speed not computed")
        note["distances"] = "from the heel markers" if forward is not None else f"absent: {how}"
    else:
        note["distances"] = ("absent: no heel markers of both feet in the C3D" if len(heels) < 2
                             else "absent: the markers are not on the clock of the events")
    report["spatiotemporal"] = note
    table = cycle_spatiotemporal(cycle_table, events, heels_m=heels if forward is not None else None,
                                 point_time_s=time, forward=forward,
                                 vertical_axis=report.get("vertical_axis"), belt_speed_m_s=belt)
    table = table.merge(cycle_table[["side", "cycle", "excluded"]], on=["side", "cycle"], how="left")
    return _label(table, subject, trial)


def _label(table: pd.DataFrame, subject: Subject, trial: Trial, side: str | None = None) -> pd.DataFrame:
    extra = {} if side is None else {"side": side}
    return _prepend_labels(table, {"subject": subject.id, "trial": trial.id, "study": trial.study,
                                   **trial.conditions, **extra})


# --------------------------------------------------------------------------- Lyapunov
def _toe_off_portrait(time: np.ndarray, angle: np.ndarray, velocity: np.ndarray, chosen: pd.DataFrame,
                      labels: tuple[np.ndarray, np.ndarray, np.ndarray]) -> pd.DataFrame:
    """The phase-portrait samples of the two halves, in degrees, with the toe-off samples marked."""
    inside, cycle_of, half_of = labels
    toe = np.zeros(time.size, dtype=int)
    for t in chosen["toe_off_s"]:
        toe[int(np.argmin(np.abs(time - t)))] = 1
    keep = inside & (half_of != "")
    return pd.DataFrame({
        "cycle": cycle_of[keep], "half": half_of[keep], "time_s": time[keep],
        "ankle_angle_deg": np.rad2deg(angle[keep]), "ankle_velocity_deg_per_s": np.rad2deg(velocity[keep]),
        "is_toe_off": toe[keep],
    })


def _lyapunov_summary(subject: Subject, trial: Trial, result, chosen: pd.DataFrame, axis_sd, stride_s: float,
                      lyap_r: float, nolds_settings: Mapping) -> dict:
    return {
        "subject": subject.id, "trial": trial.id, "study": trial.study, **trial.conditions,
        "exponent_per_cycle": result.exponent_per_cycle,
        "standard_error": result.standard_error,
        "ci95_low": result.ci95_per_cycle[0], "ci95_high": result.ci95_per_cycle[1],
        "intercept": result.intercept, "r_squared": result.r_squared,
        "multiplier_per_cycle": result.multiplier_per_cycle, "n_pairs": result.n_pairs,
        "fit_window": list(result.fit_window), "scaled": result.scaled,
        "separations": list(result.separations),
        "axis_sd": list(axis_sd) if axis_sd else None,
        "mean_stride_s": stride_s,
        "exponent_per_s": result.exponent_per_cycle / stride_s,
        "cycles": [int(c) for c in chosen["cycle"]],
        "nolds_lyap_r_per_sample": lyap_r,
        "nolds_lyap_r_settings": dict(nolds_settings),
    }


def estimate_trial_lyapunov(subject: Subject, trial: Trial, config: Mapping, *, signals: pd.DataFrame,
                            cycles: pd.DataFrame, cycle_table: pd.DataFrame) -> tuple[dict, pd.DataFrame]:
    """Toe-off Lyapunov exponent of the analysed cycles (thesis §3.3.4), plus the portrait samples.

    The analysed cycles are split into halves A and B
    (:func:`gaitstats.signals.cycles.label_samples_by_cycle`); each toe-off point (ankle
    angle, angular velocity) is scaled by the SD of the continuous signal over the
    analysed cycles (config ``lyapunov.scale: sd``) or left in rad and rad/s (``raw``);
    :func:`gaitstats.nonlinear.lyapunov_kantz_toe_off` fits the exponent.  The nolds
    ``lyap_r`` estimate of the continuous ankle angle is reported beside it
    (:func:`gaitstats.nonlinear.nolds_cross_check_settings`).
    """
    from gaitstats.nonlinear import lyapunov_kantz_toe_off, nolds_cross_check_settings, nolds_lyap_r
    from gaitstats.signals.cycles import label_samples_by_cycle

    lcfg = config["lyapunov"]
    side = _lyapunov_side(subject, trial, cycle_table)
    signals = signals[signals["side"] == side]
    chosen = _analysed(cycle_table[cycle_table["side"] == side], config["studies"][trial.study],
                       _source(subject, trial))
    points = chosen[["ankle_angle_rad_at_toe_off", "ankle_velocity_rad_s_at_toe_off"]].to_numpy(dtype=float)
    time = signals["time_s"].to_numpy()
    labels = label_samples_by_cycle(time, chosen)
    inside = labels[0]
    angle = signals["ankle_angle_rad"].to_numpy()
    velocity = signals["ankle_velocity_rad_s"].to_numpy()
    raw = lcfg["scale"] == "raw"
    axis_sd = None if raw else (float(np.std(angle[inside], ddof=1)), float(np.std(velocity[inside], ddof=1)))
    window = lcfg["fit_window"]
    result = lyapunov_kantz_toe_off(points, axis_sd=axis_sd, raw_units=raw,
                                    fit_window=tuple(window) if window else None)
    stride_s = float(np.mean(chosen["duration_s"]))
    settings = nolds_cross_check_settings(sampling_rate_hz=float(1.0 / np.median(np.diff(time))), stride_s=stride_s)
    step = settings.pop("step")
    lyap_r = nolds_lyap_r(angle[inside][::step], emb_dim=settings["emb_dim"], lag=settings["lag_samples"],
                          min_tsep=settings["min_tsep_samples"], trajectory_len=settings["trajectory_len"])
    summary = _lyapunov_summary(subject, trial, result, chosen, axis_sd, stride_s, lyap_r, settings)
    return summary, _label(_toe_off_portrait(time, angle, velocity, chosen, labels), subject, trial)


def _lyapunov_side(subject: Subject, trial: Trial, cycle_table: pd.DataFrame) -> str:
    """The side whose toe-off exponent is estimated: the device side, or the one analysed side."""
    sides = list(cycle_table["side"].unique())
    if subject.device_side in sides:
        return subject.device_side
    if len(sides) == 1:
        return sides[0]
    raise GaitDataError(f"{subject.folder / 'subject.yaml'}: trial {trial.id}: study {trial.study} asks for the "
                        f"toe-off Lyapunov exponent of one leg, but sides {sides} are analysed and there is no "
                        "device side; set analysed_side: left or right.")


# --------------------------------------------------------------------------- study tables
def collect_study_metrics(tables: list[pd.DataFrame], study: str, config: Mapping,
                          heights_m: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Join the per-trial metric tables of a study; normalise as the study needs.

    Gait studies: ``mean_norm``/``sd_norm`` against the healthy reference when the study
    names a ``healthy_speed_group`` (thesis fig. 3.8,
    :func:`gaitstats.metrics.gait.normalize_to_healthy`): ``auto`` follows each trial's
    dimensionless speed (``speed_m_s`` and the subject's height, ``heights_m``).  A study with a ``baseline``
    level (the brace study): one row per subject x level with the normalised forces and
    migration (thesis §5.4.2, :func:`gaitstats.metrics.brace.brace_metrics_table`).
    """
    if not tables:
        raise GaitDataError(f"study {study!r}: no trials in raw/ name this study.")
    table = pd.concat(tables, ignore_index=True)
    study_cfg = config["studies"][study]
    if study_cfg.get("baseline"):
        from gaitstats.metrics.brace import brace_metrics_table

        within = study_cfg["within"]
        wide = table.pivot_table(index=["subject", "trial", within], columns="metric", values="mean").reset_index()
        wide.columns.name = None
        return brace_metrics_table(wide, within=within, baseline=study_cfg["baseline"], source=f"study {study}")
    group = study_cfg.get("healthy_speed_group")
    if group:
        from gaitstats.metrics.gait import load_healthy_reference, normalize_to_healthy

        reference = load_healthy_reference(config["healthy_reference"])
        if group == "auto":
            norm = normalize_to_healthy(table, reference,
                                        dimensionless_speed=_dimensionless_speeds(table, heights_m or {}, study))
        else:
            norm = normalize_to_healthy(table, reference, speed_group=group)
        norm["healthy_reference"] = config["healthy_reference"] or "Schwartz et al. 2008 (children)"
    else:
        norm = pd.DataFrame(np.nan, index=table.index, columns=["mean_norm", "sd_norm", "healthy_mean"])
    return pd.concat([table, norm], axis=1)


def _dimensionless_speeds(table: pd.DataFrame, heights_m: Mapping[str, float], study: str) -> pd.Series:
    """Each row's walking speed (condition ``speed_m_s``) over sqrt(g x leg length of its subject)."""
    from gaitstats.metrics.gait import dimensionless_speed

    if "speed_m_s" not in table.columns:
        raise GaitDataError(f"study {study!r}: healthy_speed_group auto needs a speed_m_s condition for every "
                            f"trial; the trials have {sorted(set(table.columns) - {'metric', 'mean', 'sd'})}. "
                            "Name a speed group instead.")
    return pd.Series([dimensionless_speed(float(v), heights_m[s]) for s, v in zip(table["subject"], table["speed_m_s"])],
                     index=table.index)


_LYAPUNOV_LIST_FIELDS = ("separations", "cycles", "nolds_lyap_r_settings", "axis_sd")


def collect_lyapunov(summaries: list[Mapping]) -> pd.DataFrame:
    """One row per trial of the toe-off exponents; the per-pair lists stay in the per-trial JSON."""
    first = ["subject", "trial", "study"]
    keep = first + [k for k in summaries[0] if k not in set(first) | set(_LYAPUNOV_LIST_FIELDS)]
    return pd.DataFrame(list(summaries))[keep]


def _analysed_sides(items, study: str, config: Mapping):
    """Each (subject, trial, per-cycle table, cycle table) of ``items``, side by side, with the study's analysed cycles.

    Yields ``(subject, trial, side, rows)``: ``rows`` is the part of the item's per-cycle table
    (its third element) of that side and the cycles the study analyses (config
    ``studies.<study>.cycles``, :func:`_analysed` on the cycle table).
    """
    for subject, trial, rows, table in items:
        for side in table["side"].unique():
            chosen = _analysed(table[table["side"] == side], config["studies"][study],
                               f"{_source(subject, trial)} {side}")
            yield subject, trial, side, rows[(rows["side"] == side) & rows["cycle"].isin(chosen["cycle"])]


def collect_curves(items: list[tuple[Subject, Trial, pd.DataFrame, pd.DataFrame]], study: str,
                   config: Mapping) -> pd.DataFrame:
    """Mean and SD curves over the analysed cycles of every trial of a study (long table).

    The signals and their units: :func:`gaitstats.metrics.gait.curve_signals`.
    """
    from gaitstats.metrics.gait import curve_signals
    from gaitstats.signals.cycles import cycle_mean_sd

    out = []
    for subject, trial, side, sel in _analysed_sides(items, study, config):
        signals = curve_signals(sel, mass_kg=subject.mass_kg)
        frame = pd.DataFrame({"cycle": sel["cycle"].to_numpy(), "cycle_pct": sel["cycle_pct"].to_numpy(),
                              **signals})
        stats = cycle_mean_sd(frame, list(signals))
        counts = frame.groupby("cycle_pct", sort=True)[list(signals)].count()   # kinetics: clean strikes only
        rows = [pd.DataFrame({"signal": name, "cycle_pct": stats["cycle_pct"], "mean": stats[f"{name}_mean"],
                              "sd": stats[f"{name}_sd"], "n_cycles": counts[name].to_numpy()})
                for name in signals if counts[name].max() > 0]
        if rows:   # a side with no signal in any analysed cycle (no angles, no clean strike) has no curves
            out.append(_label(pd.concat(rows, ignore_index=True), subject, trial, side=side))
    if not items:
        raise GaitDataError(f"study {study!r}: no gait trials.")
    if not out:
        return pd.DataFrame(columns=["subject", "trial", "study", "side", "signal", "cycle_pct", "mean", "sd",
                                     "n_cycles"])
    return pd.concat(out, ignore_index=True)


def collect_spatiotemporal(items: list[tuple[Subject, Trial, pd.DataFrame, pd.DataFrame]], study: str,
                           config: Mapping) -> pd.DataFrame:
    """Mean, SD and n of each spatio-temporal parameter over each trial side's analysed cycles (long table).

    ``items``: (subject, trial, spatio-temporal table, cycle table) of the study's gait trials;
    the analysed cycles are the study's (config ``studies.<study>.cycles``), as for the metrics.
    """
    from gaitstats.metrics.spatiotemporal import SPATIOTEMPORAL_COLUMNS

    rows = []
    for subject, trial, side, mine in _analysed_sides(items, study, config):
        for name in SPATIOTEMPORAL_COLUMNS:
            values = mine[name].to_numpy(dtype=float)
            values = values[np.isfinite(values)]
            rows.append({"subject": subject.id, "trial": trial.id, "study": study, **trial.conditions,
                         "side": side, "parameter": name,
                         "mean": float(values.mean()) if values.size else np.nan,
                         "sd": float(values.std(ddof=1)) if values.size > 1 else np.nan,
                         "n_cycles": int(values.size)})
    return pd.DataFrame(rows)


def collect_cycle_curves(items: list[tuple[Subject, Trial, pd.DataFrame, pd.DataFrame]], study: str,
                         config: Mapping, *, signals: list[str]) -> pd.DataFrame:
    """Every analysed cycle of a study's trials, one row per cycle and node, the ``signals`` as columns.

    The cycles and units of :func:`collect_curves` (the mean curves of ``results/curves/``), kept
    cycle by cycle for :func:`gaitstats.stats.spm.spm_tables`.
    """
    from gaitstats.metrics.gait import curve_signals

    out = []
    for subject, trial, side, sel in _analysed_sides(items, study, config):
        found = curve_signals(sel, mass_kg=subject.mass_kg)
        frame = pd.DataFrame({"cycle": sel["cycle"].to_numpy(), "cycle_pct": sel["cycle_pct"].to_numpy(),
                              **{name: found[name] for name in signals if name in found}})
        out.append(_label(frame, subject, trial, side=side))
    if not out:
        raise GaitDataError(f"study {study!r}: no gait trials.")
    return pd.concat(out, ignore_index=True)


def compute_study_spm(items: list[tuple[Subject, Trial, pd.DataFrame, pd.DataFrame]], study: str,
                      config: Mapping) -> dict[str, pd.DataFrame]:
    """SPM of the curves config ``spm.studies.<study>`` names (:func:`gaitstats.stats.spm.spm_tables`)."""
    from gaitstats.stats.spm import SpmSettings, spm_tables

    scfg, study_cfg = config["spm"], config["studies"][study]
    wanted = scfg["studies"][study]
    within = study_cfg["within"]
    cycles = collect_cycle_curves(items, study, config, signals=wanted["signals"])
    levels = study_cfg["conditions"][within].get("levels") or sorted(cycles[within].unique().tolist())
    settings = SpmSettings(alpha=config["stats"]["alpha"], min_subjects=scfg["min_subjects"],
                           nonparametric=scfg["nonparametric"], min_sample=scfg["min_sample"],
                           iterations=scfg["iterations"], seed=scfg["seed"])
    return spm_tables(cycles, signals=wanted["signals"], within=within, levels=levels, by=wanted["by"],
                      settings=settings, source=f"study {study} (config spm.studies.{study})")


# --------------------------------------------------------------------------- glue for the job functions
def stats_conditions(config: Mapping, study: str) -> list:
    """The within-subject levels the statistics compare: the declared levels minus the baseline."""
    cfg = config["studies"][study]
    levels = cfg["conditions"][cfg["within"]].get("levels")
    if levels is None:
        return None
    return [lvl for lvl in levels if lvl != cfg.get("baseline")]


def stats_summary_row(report, tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """The one-row table of a metric's statistics: ANOVA, sphericity, LSD definition, subjects."""
    row = tables["anova"].copy()
    subjects = tables["subjects"]
    row["lsd_definition"] = report.posthoc.definition
    row["lsd_description"] = report.posthoc.description
    row["subjects_used"] = " ".join(map(str, subjects.loc[subjects["used"] == True, "subject"]))  # noqa: E712
    dropped = subjects[subjects["used"] == False]  # noqa: E712
    row["subjects_dropped"] = "; ".join(f"{s}: {r}" for s, r in zip(dropped["subject"], dropped["reason"]))
    return row


def subject_level_values(table: pd.DataFrame, *, within: str, metric: str, source: str) -> pd.DataFrame:
    """One value per subject and condition of a gait study's long metric table (``metric``, ``mean`` rows).

    A subject's sides (both legs of a subject without a device) and repeated trials of one
    condition are averaged, so the statistics count each subject once.  A wide table (the
    brace study's) is returned as it is.
    """
    if "metric" not in table.columns:
        return table
    rows = table[table["metric"] == metric]
    if rows.empty:
        raise GaitDataError(f"{source}: no {metric!r} rows; the study's metrics are {sorted(set(table['metric']))}.")
    return rows.groupby(["subject", within], as_index=False, sort=False)["mean"].mean().rename(columns={"mean": metric})


def compute_study_stats(table: pd.DataFrame, study: str, metric: str, config: Mapping):
    """Shapiro-Wilk, RM-ANOVA and Fisher LSD of one metric of a study (thesis §5.4.2).

    Gait studies: on each subject's mean over its sides and trials per condition
    (:func:`subject_level_values`).
    """
    from gaitstats.stats import StatsSettings, analyze_repeated_measures

    scfg = config["stats"]
    settings = StatsSettings(alpha=scfg["alpha"], lsd=scfg["lsd"], correction=scfg["correction"])
    within = config["studies"][study]["within"]
    table = subject_level_values(table, within=within, metric=metric, source=f"results/metrics/{study}.csv")
    return analyze_repeated_measures(table, subject="subject", within=within, dv=metric, settings=settings,
                                     conditions=stats_conditions(config, study),
                                     source=f"results/metrics/{study}.csv")
