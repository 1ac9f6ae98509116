"""The steps of the workflow, one function per Snakemake rule.

Each function takes tables (and the subject, trial and config) and returns tables;
the thin scripts in ``workflow/scripts/`` only read and write the files.  All the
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

__all__ = [
    "GRF_COLUMNS",
    "collect_curves",
    "collect_lyapunov",
    "compute_study_stats",
    "collect_study_metrics",
    "compute_trial_metrics",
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
#: Columns of the ingested / filtered GRF table (capture clock).
GRF_COLUMNS = ("time_s", "prosthetic_vertical_N", "intact_vertical_N",
               "prosthetic_ap_N", "intact_ap_N")


def _prepend_labels(table: pd.DataFrame, labels: Mapping[str, Any]) -> pd.DataFrame:
    """Prepend one constant column per label (subject, trial, study, conditions...) to a table."""
    front = pd.DataFrame({k: [v] * len(table) for k, v in labels.items()})
    return pd.concat([front, table.reset_index(drop=True)], axis=1)


def _report_labels(report: Mapping, table: pd.DataFrame) -> pd.DataFrame:
    """Prepend subject, trial, study, condition labels and side columns to a per-trial table."""
    return _prepend_labels(table, {"subject": report["subject"], "trial": report["trial"], "study": report["study"],
                                   **report.get("conditions", {}), "side": report.get("side")})


def _source(subject: Subject, trial: Trial) -> str:
    return f"{subject.id}/{trial.id}"


# --------------------------------------------------------------------------- ingest
def _belt_options(config: Mapping) -> dict:
    """The event-detection settings of config ``events`` that :func:`gaitstats.signals.events.belt_events` takes."""
    ev = config["events"]
    return {key: ev[key] for key in ("toe_off_fraction_of_body_weight", "heel_strike_threshold_N",
                                      "min_contact_s", "min_swing_s")}


def _belt_strikes(grf, *, body_weight_N: float, config: Mapping) -> dict[str, np.ndarray]:
    """Heel strikes on each belt, filtered as config ``filter.grf``, detected as config ``events``."""
    from gaitstats.signals.events import belt_heel_strikes_s

    spec = config["filter"]["grf"]
    return belt_heel_strikes_s(grf, body_weight_N=body_weight_N, cutoff_hz=spec["cutoff_hz"],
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
            "conditions": dict(trial.conditions), "side": subject.device_side,
            "kind": trial_kind(trial), "warnings": [],
            "n_cycles_expected": trial.measurements.get("n_cycles_expected"),
            "excluded_cycles": [list(c) for c in trial.exclude_cycles],
            "inputs_sha256": {kind: file_sha256(path) for kind, path in trial.files.items()}}


def _reader(trial: Trial, report: dict, config: Mapping):
    """A function reading one file kind of the trial; reader warnings go to the report."""
    from gaitstats.workflow.validation import read_trial_file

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


def _empty_grf() -> pd.DataFrame:
    return pd.DataFrame({c: pd.Series(dtype=float) for c in GRF_COLUMNS})


def _ingest_brace(subject: Subject, trial: Trial, read, report: dict, config: Mapping,
                  ) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    from gaitstats.workflow.validation import check_brace_sources

    log = read("brace_force")
    check_brace_sources(subject, trial, log, config)
    report.update(clock="logger", rate_hz=float(log.rate_hz))
    signals = pd.DataFrame({"time_s": log.time_s, "strap_top_N": log.strap_top_N,
                            "strap_bottom_N": log.strap_bottom_N})
    return signals, _empty_grf(), report


def _gait_sources(trial: Trial, read, config: Mapping):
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


def _device_side(subject: Subject, trial: Trial) -> str:
    if subject.device_side not in ("left", "right"):
        raise GaitDataError(
            f"{subject.folder / 'subject.yaml'}: field device_side: trial {trial.id} has C3D model outputs "
            "only, so the side of the device must be known (left or right); found none."
        )
    return subject.device_side


def _joint_signals(subject: Subject, trial: Trial, log, c3d, report: dict, config: Mapping) -> pd.DataFrame:
    """The joint signals of the trial: the controller log's, else the C3D model outputs of the device side."""
    from gaitstats.signals.kinematics import model_output_body_mass_kg, sagittal_model_outputs

    if log is not None:
        report["rate_hz"] = float(log.rate_hz_measured)
        report["joints"] = list(log.joints)
        return log.signals()
    signals = sagittal_model_outputs(c3d, _device_side(subject, trial),
                                     body_mass_kg=model_output_body_mass_kg(c3d, subject.mass_kg),
                                     label_suffix=config["model_outputs"]["label_suffix"])
    report["rate_hz"] = float(c3d.point_rate_hz)
    report["joints"] = [j for j in _JOINTS if f"{j}_angle_rad" in signals]
    report["model_outputs"] = {"units": dict(c3d.model_output_units), "body_mass_kg_in_file": c3d.body_mass_kg,
                               "power": "file" if any(c.endswith("_power_W") for c in signals) else "moment x velocity"}
    return signals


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
    ident = identify_prosthetic_belt(controller_strikes, strikes, time_offset_s=known, source=source,
                                     **config["alignment"]["heel_strikes"])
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


def _belt_of_device_from_file_events(subject: Subject, trial: Trial, c3d, strikes, config: Mapping) -> str:
    """The plate under the device foot of a C3D-only trial, from the file's own Foot Strike events."""
    from gaitstats.signals.events import belt_matching_file_events

    context = (subject.device_side or "").capitalize()
    file_strikes = [t for ctx, label, t in c3d.events if ctx == context and label == "Foot Strike"]
    belt = belt_matching_file_events(file_strikes, strikes, **config["alignment"]["file_events"])
    for factor in (2.0, 0.5) if belt is None and file_strikes else ():   # a time base off by 2 is a rate, not events
        if belt_matching_file_events([t * factor for t in file_strikes], strikes,
                                     **config["alignment"]["file_events"]) is not None:
            raise GaitDataError(
                f"{trial.files['c3d']}: the file's {context} Foot Strike events match a plate's load onsets only "
                f"when their times are multiplied by {factor:g}; expected the events and the plates on one time "
                f"base. Likely cause: POINT:RATE and ANALOG:RATE are {'half' if factor == 2 else 'twice'} the "
                f"rates of the capture ({c3d.point_rate_hz:g} Hz, {c3d.analog_rate_hz:g} Hz written)."
            )
    if belt is None:
        raise GaitDataError(
            f"{trial.files['c3d']}: cannot tell which force plate carries the {subject.device_side} "
            "(device) foot: no controller log, and fewer than 2 of the file's "
            f"{(subject.device_side or '?').capitalize()} Foot Strike events match a plate's load onset. "
            "Add Foot Strike events for that side in Nexus."
        )
    return belt


def _grf_table(grf, prosthetic_belt: str, source: str) -> pd.DataFrame:
    """The two belts' forces as :data:`GRF_COLUMNS`: prosthetic and intact foot."""
    names = [b.name for b in grf.belts]
    if len(names) != 2:
        raise GaitDataError(f"{source}: expected two belts (one per foot); found {names}.")
    intact = [n for n in names if n != prosthetic_belt][0]
    pros_belt, intact_belt = grf.belt(prosthetic_belt), grf.belt(intact)
    return pd.DataFrame({
        "time_s": grf.time_s,
        "prosthetic_vertical_N": pros_belt.vertical_N,
        "intact_vertical_N": intact_belt.vertical_N,
        "prosthetic_ap_N": pros_belt.force_N[:, 0],
        "intact_ap_N": intact_belt.force_N[:, 0],
    })


def ingest_trial(subject: Subject, trial: Trial, config: Mapping) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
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
    """
    report = _new_report(subject, trial)
    read = _reader(trial, report, config)
    if report["kind"] == "brace":
        return _ingest_brace(subject, trial, read, report, config)
    from gaitstats.workflow import validation

    log, c3d, grf = _gait_sources(trial, read, config)
    signals = _joint_signals(subject, trial, log, c3d, report, config)
    report["device_side"] = subject.device_side
    if c3d is not None:
        from gaitstats.signals.events import file_gait_events

        report["file_events"] = file_gait_events(c3d.events)[["side", "kind", "time_s"]].values.tolist()
    validation.check_gait_sources(subject, trial, config, log=log, c3d=c3d, grf=grf, signals=signals)
    if grf is None:
        report.update(clock="controller", prosthetic_belt=None, time_offset_s=None)
        return signals, _empty_grf(), report
    weight_N = body_weight_N(subject.mass_kg)
    strikes = _belt_strikes(grf, body_weight_N=weight_N, config=config)
    if log is not None:
        offset = _align_controller_log(subject, trial, log, c3d, strikes, report, config)
        signals["time_s"] = signals["time_s"] - offset   # controller clock -> capture clock
        if c3d is not None:   # cross-checks: the controller's angle and the C3D's events against the capture
            validation._raise_first(validation.angle_agreement_problems(log, c3d, subject.device_side, offset, config))
            report["warnings"].extend(validation.event_side_problems(
                c3d, subject.device_side, report["prosthetic_belt"], strikes[report["prosthetic_belt"]],
                what="the controller's heel strikes chose"))
    else:
        belt = _belt_of_device_from_file_events(subject, trial, c3d, strikes, config)
        validation._raise_first(validation.event_side_problems(c3d, subject.device_side, belt, strikes[belt],
                                                               what="the file's Foot Strike events chose"))
        report.update(time_offset_s=0.0, prosthetic_belt=belt, offset_method="same clock (C3D)")
    report["clock"] = "capture"
    report["grf_rate_hz"] = float(grf.rate_hz_measured)
    grf_table = _grf_table(grf, report["prosthetic_belt"], _source(subject, trial))
    report["body_weight_N"] = weight_N
    return signals, grf_table, report


# --------------------------------------------------------------------------- filter
def filter_trial(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping,
                 ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Zero-lag low-pass filter every measured signal with the cut-off of its kind.

    Which cut-off a column gets: :func:`gaitstats.signals.filtering.filter_kind`.  Joint
    power is derived here, from the filtered moment and angular velocity
    (:func:`gaitstats.conventions.joint_power_W`).
    """
    from gaitstats.signals.filtering import butterworth_lowpass, filter_kind

    source = f"{report['subject']}/{report['trial']}"

    def run(table, rate):
        out = table.copy()
        for col in table.columns:
            kind = filter_kind(col)
            if kind is None or len(table) == 0:
                continue
            spec = config["filter"][kind]
            out[col] = butterworth_lowpass(table[col].to_numpy(dtype=float), sampling_rate_hz=rate,
                                           cutoff_hz=spec["cutoff_hz"], order=spec["order"],
                                           name=f"{source} {col}")
        return out

    filtered = run(signals, float(report["rate_hz"]))
    for joint in _JOINTS:  # a power the file has (C3D model outputs) is kept, filtered as a moment
        if (f"{joint}_power_W" not in filtered and f"{joint}_moment_Nm" in filtered
                and f"{joint}_velocity_rad_s" in filtered):
            filtered[f"{joint}_power_W"] = joint_power_W(filtered[f"{joint}_moment_Nm"],
                                                         filtered[f"{joint}_velocity_rad_s"])
    filtered_grf = run(grf, float(report["grf_rate_hz"])) if len(grf) else grf
    return filtered, filtered_grf


# --------------------------------------------------------------------------- events
def detect_trial_events(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping) -> pd.DataFrame:
    """Heel strikes and toe-offs of the prosthetic (and intact) foot, capture clock.

    Config ``events.source``: ``file`` takes the capture file's own events (checked by a
    clinician in Nexus; :func:`gaitstats.signals.events.file_gait_events`); ``force``
    detects them on the GRF: heel strike at load onset, toe-off when the belt's vertical
    force falls below the configured fraction of body weight (thesis §2.1,
    :func:`gaitstats.signals.events.belt_events`), and a trial without force data falls back
    to its controller's events; ``controller`` uses the heel sensor and
    the controller's swing state (:func:`gaitstats.signals.events.controller_toe_offs`);
    ``auto`` the file's events when they cover the trial
    (:func:`gaitstats.signals.events.file_events_cover`), else force, else controller.
    The ``source`` column says which, per event.
    """
    source = _event_source(signals, grf, report, config)
    if source == "file":
        events = _file_events(signals, grf, report)
    elif source == "force":
        events = _force_events(grf, report, config)
    else:
        events = _controller_trial_events(signals, report, config)
    return events.sort_values(["foot", "time_s"], kind="stable").reset_index(drop=True)[
        ["foot", "kind", "time_s", "sample", "source"]]


def _event_source(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping) -> str:
    """Which events a trial uses (config ``events.source``); a source the trial lacks is an error naming it."""
    from gaitstats.signals.events import file_events_cover

    wanted = config["events"]["source"]
    name = f"{report['subject']}/{report['trial']}"
    has = {"file": bool(report.get("file_events")) and report.get("device_side") is not None,
           "force": len(grf) > 0, "controller": "heel_contact" in signals and "state" in signals}
    if wanted == "force" and not has["force"] and has["controller"]:
        return "controller"   # detection: the controller's own events where there are no plates
    if wanted != "auto":
        if not has[wanted]:
            raise GaitDataError(f"{name}: events.source is {wanted!r} but the trial has no "
                                f"{ {'file': 'C3D events of the device side', 'force': 'force data', 'controller': 'controller log'}[wanted]}; "
                                "use events.source auto or another source.")
        return wanted
    if has["file"]:
        time = (grf if len(grf) else signals)["time_s"].to_numpy()
        table = pd.DataFrame(report["file_events"], columns=["side", "kind", "time_s"])
        ev = config["events"]
        if file_events_cover(table, side=report["device_side"], start_s=float(time[0]), end_s=float(time[-1]),
                             min_strikes=ev["file_min_strikes"], min_span_fraction=ev["file_min_span_fraction"]):
            return "file"
    if has["force"]:
        return "force"
    if has["controller"]:
        return "controller"
    raise GaitDataError(f"{name}: no gait events: no C3D events of the device side, no force data and no "
                        "controller log with a heel sensor.")


def _file_events(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping) -> pd.DataFrame:
    """The file's events as the events table: device side = prosthetic foot, the other = intact."""
    table = pd.DataFrame(report["file_events"], columns=["side", "kind", "time_s"])
    table["foot"] = np.where(table["side"] == report["device_side"], "prosthetic", "intact")
    time = (grf if len(grf) else signals)["time_s"].to_numpy()
    table["sample"] = np.clip(np.searchsorted(time, table["time_s"].to_numpy()), 0, len(time) - 1).astype(np.int64)
    table["source"] = "file"
    return table


def _force_events(grf: pd.DataFrame, report: Mapping, config: Mapping) -> pd.DataFrame:
    from gaitstats.signals.events import belt_events

    tables = []
    for foot in ("prosthetic", "intact"):
        t = belt_events(grf["time_s"].to_numpy(), grf[f"{foot}_vertical_N"].to_numpy(),
                        body_weight_N=float(report["body_weight_N"]), belt=foot, **_belt_options(config))
        t = t.rename(columns={"belt": "foot"})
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
    events = pd.concat([strikes, offs], ignore_index=True).rename(columns={"belt": "foot"})
    events["foot"] = "prosthetic"
    events["source"] = "controller"
    return events


# --------------------------------------------------------------------------- cycles
def normalize_trial_cycles(signals: pd.DataFrame, grf: pd.DataFrame, events: pd.DataFrame, report: Mapping,
                           config: Mapping) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Cycles of the prosthetic foot, heel strike to heel strike, at ``cycles.n_points`` points.

    Returns
    -------
    cycles : DataFrame
        Long table: ``cycle, cycle_pct`` and the joint signals (SI) plus, where the trial
        has force data, ``grf_vertical_N`` (the prosthetic belt).
    cycle_table : DataFrame
        One row per cycle: times, ``stance_pct``, outlier flag and the toe-off state
        (``ankle_angle_rad_at_toe_off``, ``ankle_velocity_rad_s_at_toe_off``).
    """
    from gaitstats.signals.cycles import cycle_signal_columns, cycle_table, normalize_to_cycles

    cfg = config["cycles"]
    n_points = int(cfg["n_points"])
    source = f"{report['subject']}/{report['trial']}"
    mine = events[events["foot"] == "prosthetic"]
    strikes = mine.loc[mine["kind"] == "heel_strike", "time_s"].to_numpy()
    offs = mine.loc[mine["kind"] == "toe_off", "time_s"].to_numpy()
    time = signals["time_s"].to_numpy()
    columns = cycle_signal_columns(list(signals.columns))
    state = {c: signals[c].to_numpy() for c in ("ankle_angle_rad", "ankle_velocity_rad_s") if c in signals}
    table = cycle_table(strikes, toe_offs_s=offs, outlier_max_robust_z=cfg["outlier_max_robust_z"],
                        time_s=time, signals=state)
    long = normalize_to_cycles(time, {c: signals[c].to_numpy() for c in columns}, strikes,
                               n_points=n_points, source=source)
    if len(grf):
        g = normalize_to_cycles(grf["time_s"].to_numpy(), {"grf_vertical_N": grf["prosthetic_vertical_N"].to_numpy()},
                                strikes, n_points=n_points, source=source)
        long = long.merge(g[["cycle", "cycle_pct", "grf_vertical_N"]], on=["cycle", "cycle_pct"], how="inner")
    keep = set(long["cycle"].unique())
    table = table[table["cycle"].isin(keep)].reset_index(drop=True)
    table = _mark_excluded_cycles(table, report, source)
    from gaitstats.plausibility import cycle_count_warning

    expected = report.get("n_cycles_expected")
    note = cycle_count_warning(len(table), expected, tolerance=config["plausibility"]["n_cycles_tolerance"],
                               source=source)
    if note and note not in report["warnings"]:
        report["warnings"].append(note)
    return _report_labels(report, long), _report_labels(report, table)


def _mark_excluded_cycles(table: pd.DataFrame, report: Mapping, source: str) -> pd.DataFrame:
    """The cycle table with an ``excluded`` column: the reason subject.yaml gives, or empty."""
    reasons = {int(c): str(r) for c, r in report.get("excluded_cycles") or ()}
    unknown = sorted(set(reasons) - set(table["cycle"]))
    if unknown:
        report["warnings"].append(f"{source}: exclude_cycles names cycle(s) {unknown}, which the trial does not "
                                  f"have (cycles {table['cycle'].min()}..{table['cycle'].max()}); ignored.")
    return table.assign(excluded=[reasons.get(int(c), "") for c in table["cycle"]])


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

    source = _source(subject, trial)
    chosen = _analysed(cycle_table, config["studies"][trial.study], source)
    per_cycle = gait_cycle_metrics(cycles[cycles["cycle"].isin(chosen["cycle"])], chosen,
                                   mass_kg=subject.mass_kg, source=source)
    per_cycle = per_cycle.merge(chosen[["cycle", "stance_pct"]], on="cycle")
    summary = summarize_trial_metrics(per_cycle)
    return _label(summary, subject, trial)


def _label(table: pd.DataFrame, subject: Subject, trial: Trial) -> pd.DataFrame:
    return _prepend_labels(table, {"subject": subject.id, "trial": trial.id, "study": trial.study,
                                   **trial.conditions})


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
    chosen = _analysed(cycle_table, config["studies"][trial.study], _source(subject, trial))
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


def collect_curves(items: list[tuple[Subject, Trial, pd.DataFrame, pd.DataFrame]], study: str,
                   config: Mapping) -> pd.DataFrame:
    """Mean and SD curves over the analysed cycles of every trial of a study (long table).

    The signals and their units: :func:`gaitstats.metrics.gait.curve_signals`.
    """
    from gaitstats.metrics.gait import curve_signals
    from gaitstats.signals.cycles import cycle_mean_sd

    out = []
    for subject, trial, cycles, table in items:
        chosen = _analysed(table, config["studies"][study], _source(subject, trial))
        sel = cycles[cycles["cycle"].isin(chosen["cycle"])].copy()
        signals = curve_signals(sel, mass_kg=subject.mass_kg)
        frame = pd.DataFrame({"cycle": sel["cycle"].to_numpy(), "cycle_pct": sel["cycle_pct"].to_numpy(), **signals})
        stats = cycle_mean_sd(frame, list(signals))
        rows = [pd.DataFrame({"signal": name, "cycle_pct": stats["cycle_pct"], "mean": stats[f"{name}_mean"],
                              "sd": stats[f"{name}_sd"], "n_cycles": stats["n_cycles"]}) for name in signals]
        out.append(_label(pd.concat(rows, ignore_index=True), subject, trial))
    if not out:
        raise GaitDataError(f"study {study!r}: no gait trials.")
    return pd.concat(out, ignore_index=True)


# --------------------------------------------------------------------------- glue for the scripts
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


def compute_study_stats(table: pd.DataFrame, study: str, metric: str, config: Mapping):
    """Shapiro-Wilk, RM-ANOVA and Fisher LSD of one metric of a study (thesis §5.4.2)."""
    from gaitstats.stats import StatsSettings, analyze_repeated_measures

    scfg = config["stats"]
    settings = StatsSettings(alpha=scfg["alpha"], lsd=scfg["lsd"], correction=scfg["correction"])
    within = config["studies"][study]["within"]
    return analyze_repeated_measures(table, subject="subject", within=within, dv=metric, settings=settings,
                                     conditions=stats_conditions(config, study),
                                     source=f"results/metrics/{study}.csv")
