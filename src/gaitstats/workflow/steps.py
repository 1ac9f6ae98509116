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

from gaitstats.conventions import joint_power_W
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

_G = 9.80665  # standard gravity, m/s^2
_JOINTS = ("ankle", "knee")
#: Columns of the ingested / filtered GRF table (capture clock).
GRF_COLUMNS = ("time_s", "prosthetic_vertical_N", "intact_vertical_N",
               "prosthetic_ap_N", "intact_ap_N")


def _sha256(path) -> str:
    from gaitstats.workflow.provenance import file_sha256

    return file_sha256(path)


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
def _controller_signals(log) -> pd.DataFrame:
    data = log.data
    out = {"time_s": data["time_s"].to_numpy(dtype=float)}
    for joint in log.joints:
        out[f"{joint}_angle_rad"] = data[f"{joint}_angle_rad"].to_numpy(dtype=float)
        out[f"{joint}_velocity_rad_s"] = data[f"{joint}_velocity_rad_s"].to_numpy(dtype=float)
        out[f"{joint}_moment_Nm"] = data[f"{joint}_torque_Nm"].to_numpy(dtype=float)
        out[f"{joint}_stiffness_Nm_per_rad"] = data[f"{joint}_stiffness_Nm_per_rad"].to_numpy(dtype=float)
        out[f"{joint}_damping_Nms_per_rad"] = data[f"{joint}_damping_Nms_per_rad"].to_numpy(dtype=float)
        out[f"{joint}_ref_angle_rad"] = data[f"{joint}_ref_angle_rad"].to_numpy(dtype=float)
    for col in ("phase", "state", "heel_contact"):
        out[col] = data[col].to_numpy()
    return pd.DataFrame(out)


def _side_prefix(subject: Subject, trial: Trial) -> str:
    if subject.device_side not in ("left", "right"):
        raise GaitDataError(
            f"{subject.folder / 'subject.yaml'}: field device_side: trial {trial.id} has C3D model outputs "
            "only, so the side of the device must be known (left or right); found none."
        )
    return "R" if subject.device_side == "right" else "L"


def _model_output_signals(c3d, subject: Subject, trial: Trial) -> pd.DataFrame:
    """Sagittal angles, moments and powers of the device side from Plug-in Gait outputs."""
    prefix = _side_prefix(subject, trial)
    outputs = c3d.model_outputs
    time = c3d.point_time_s
    columns = {"time_s": time}
    for joint, label in (("ankle", "Ankle"), ("knee", "Knee")):
        angle = outputs.get("angles", {}).get(f"{prefix}{label}Angles")
        moment = outputs.get("moments", {}).get(f"{prefix}{label}Moment")
        if angle is None:
            continue
        theta = np.asarray(angle, dtype=float)[:, 0]
        columns[f"{joint}_angle_rad"] = theta
        columns[f"{joint}_velocity_rad_s"] = np.gradient(theta, time)
        if moment is not None:
            columns[f"{joint}_moment_Nm"] = np.asarray(moment, dtype=float)[:, 0]
    if "ankle_angle_rad" not in columns:
        raise GaitDataError(
            f"{c3d.path}: no {prefix}AnkleAngles model output (POINT:ANGLES) for the {subject.device_side} side; "
            f"found angles {sorted(outputs.get('angles', {}))}."
        )
    return pd.DataFrame(columns)


def _belt_strikes(grf, *, body_weight_N: float, config: Mapping) -> dict[str, np.ndarray]:
    from gaitstats.signals.events import belt_events
    from gaitstats.signals.filtering import butterworth_lowpass

    grf_filter = config.get("filter", {}).get("grf", {"cutoff_hz": 20.0, "order": 2})
    strikes = {}
    for belt in grf.belts:
        fz = butterworth_lowpass(belt.vertical_N, sampling_rate_hz=grf.rate_hz_measured,
                                 cutoff_hz=grf_filter["cutoff_hz"], order=grf_filter.get("order", 2))
        table = belt_events(grf.time_s, fz, body_weight_N=body_weight_N, belt=belt.name, **_belt_options(config))
        strikes[belt.name] = table.loc[table["kind"] == "heel_strike", "time_s"].to_numpy()
    return strikes


def _belt_options(config: Mapping) -> dict:
    """The event-detection settings of config ``events`` that :func:`gaitstats.signals.events.belt_events` takes."""
    ev = config.get("events", {})
    return {
        "toe_off_fraction_of_body_weight": ev.get("toe_off_fraction_of_body_weight", 0.10),
        "heel_strike_threshold_N": ev.get("heel_strike_threshold_N", 20.0),
        "min_contact_s": ev.get("min_contact_s", 0.2),
        "min_swing_s": ev.get("min_swing_s", 0.1),
    }


def _controller_detections(log) -> np.ndarray:
    """Controller-clock instants of the controller's heel-strike detections (phase resets)."""
    phase = log.data["phase"].to_numpy(dtype=float)
    resets = np.flatnonzero(np.diff(phase) < -0.5) + 1
    return log.time_s[resets]


def _prosthetic_belt_from_events(c3d, strikes: Mapping[str, np.ndarray], side: str) -> str | None:
    context = side.capitalize()
    nexus = np.array(sorted(t for ctx, label, t in c3d.events if ctx == context and label == "Foot Strike"))
    if nexus.size < 2:
        return None
    scores = {}
    for belt, hs in strikes.items():
        if hs.size == 0:
            continue
        nearest = np.min(np.abs(nexus[:, None] - hs[None, :]), axis=1)
        scores[belt] = int(np.sum(nearest < 0.05))
    if not scores or max(scores.values()) < 2:
        return None
    return max(scores, key=scores.get)


def _refine_offset_by_ankle_angle(log, c3d, subject: Subject, initial_offset_s: float, source: str,
                                  report: dict, config: Mapping) -> float:
    """Refine the heel-strike clock offset by matching the logged and the marker ankle angle.

    Heel strikes carry the controller's detection latency (about 10 ms plus up to one
    sample) minus the lag of the belt's load onset, so their offset is typically 5-10 ms
    too large; the least-squares match of the two ankle angles (within +-20 ms, insensitive
    to a constant marker-placement difference) has no such bias.  Returns the offset to
    use; keeps the heel-strike offset, with a report warning, when the markers or the fit
    do not allow the refinement.  Settings: config ``alignment.joint_angle`` (keyword
    arguments of :func:`gaitstats.signals.alignment.refine_offset_by_signal`, e.g. ``search_s``).
    """
    from gaitstats.signals.alignment import refine_offset_by_signal
    from gaitstats.signals.kinematics import ankle_angle_from_c3d

    if "ankle" not in log.joints or subject.device_side not in ("left", "right"):
        return initial_offset_s
    try:
        time, angle = ankle_angle_from_c3d(c3d, subject.device_side)
        fit = refine_offset_by_signal(log.time_s, log.data["ankle_angle_rad"].to_numpy(dtype=float), time, angle,
                                      initial_offset_s=initial_offset_s, source=source,
                                      **(config.get("alignment") or {}).get("joint_angle", {}))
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
    from gaitstats.workflow.validation import read_trial_file

    source = _source(subject, trial)
    report: dict[str, Any] = {"subject": subject.id, "trial": trial.id, "study": trial.study,
                              "conditions": dict(trial.conditions), "side": subject.device_side,
                              "kind": trial_kind(trial), "warnings": [],
                              "inputs_sha256": {kind: _sha256(path) for kind, path in trial.files.items()}}
    empty_grf = pd.DataFrame({c: pd.Series(dtype=float) for c in GRF_COLUMNS})

    def read(kind):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GaitDataWarning)
            obj = read_trial_file(kind, trial.files[kind], config)
        report["warnings"].extend(str(w.message) for w in caught if issubclass(w.category, GaitDataWarning))
        for w in caught:
            if not issubclass(w.category, GaitDataWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return obj

    if report["kind"] == "brace":
        log = read("brace_force")
        report.update(clock="logger", rate_hz=float(log.rate_hz))
        signals = pd.DataFrame({"time_s": log.time_s, "strap_top_N": log.strap_top_N,
                                "strap_bottom_N": log.strap_bottom_N})
        return signals, empty_grf, report

    log = read("controller_log") if "controller_log" in trial.files else None
    c3d = read("c3d") if "c3d" in trial.files else None
    grf = None
    if "treadmill" in trial.files:
        grf = read("treadmill")
    elif c3d is not None and c3d.force_plates:
        from gaitstats.io.treadmill import belts_from_c3d

        grf = belts_from_c3d(c3d, offset=(config.get("treadmill") or {}).get("offset"))
    body_weight_N = subject.mass_kg * _G

    if log is not None:
        signals = _controller_signals(log)
        report["rate_hz"] = float(log.rate_hz_measured)
        report["joints"] = list(log.joints)
    else:
        signals = _model_output_signals(c3d, subject, trial)
        report["rate_hz"] = float(c3d.point_rate_hz)
        report["joints"] = [j for j in _JOINTS if f"{j}_angle_rad" in signals]

    if grf is None:
        report.update(clock="controller", prosthetic_belt=None, time_offset_s=None)
        return signals, empty_grf, report

    strikes = _belt_strikes(grf, body_weight_N=body_weight_N, config=config)
    known = trial.measurements.get("time_offset_s")
    sync = trial.measurements.get("sync_channel")
    if log is not None:
        from gaitstats.signals.alignment import offset_from_sync
        from gaitstats.signals.events import identify_prosthetic_belt

        ctrl_strikes = _controller_detections(log)
        if known is None and sync is not None:
            if c3d is None or sync not in c3d.analogs:
                raise GaitDataError(
                    f"{trial.files.get('c3d', trial.files.get('treadmill'))}: sync channel {sync!r} "
                    f"(measurements.sync_channel of trial {trial.id}) not found; analog channels are "
                    f"{sorted(c3d.analogs) if c3d is not None else []}."
                )
            fit = offset_from_sync(ctrl_strikes, c3d.analog_time_s, c3d.analogs[sync], source=source,
                                   **(config.get("alignment") or {}).get("sync", {}))
            known = fit.offset_s
            report["offset_method"] = "sync"
        ident = identify_prosthetic_belt(ctrl_strikes, strikes, time_offset_s=known, source=source,
                                         **(config.get("alignment") or {}).get("heel_strikes", {}))
        # a known offset (manifest or sync pulse) is exact; the heel-strike fit then only names the
        # belt.  Matched heel strikes carry the controller's detection latency (~10 ms in AMPRO II).
        offset = known if known is not None else ident.alignment.offset_s
        report.setdefault("offset_method", "manifest" if trial.measurements.get("time_offset_s") is not None
                          else "heel strikes")
        if known is None and c3d is not None and c3d.markers:
            # no sync pulse and no manifest offset: remove the heel-strike bias with the ankle angle
            offset = _refine_offset_by_ankle_angle(log, c3d, subject, offset, source, report, config)
        report.update(time_offset_s=float(offset), prosthetic_belt=ident.belt,
                      alignment_residual_rms_s=float(ident.alignment.residual_rms_s),
                      alignment_residual_max_s=float(ident.alignment.residual_max_s),
                      alignment_n_matched=int(ident.alignment.n_matched))
        signals["time_s"] = signals["time_s"] - offset   # controller clock -> capture clock
    else:
        belt = _prosthetic_belt_from_events(c3d, strikes, subject.device_side or "")
        if belt is None:
            raise GaitDataError(
                f"{trial.files['c3d']}: cannot tell which force plate carries the {subject.device_side} "
                "(device) foot: no controller log, and fewer than 2 of the file's "
                f"{(subject.device_side or '?').capitalize()} Foot Strike events match a plate's load onset. "
                "Add Foot Strike events for that side in Nexus."
            )
        report.update(time_offset_s=0.0, prosthetic_belt=belt, offset_method="same clock (C3D)")
    report["clock"] = "capture"
    report["grf_rate_hz"] = float(grf.rate_hz_measured)
    names = [b.name for b in grf.belts]
    if len(names) != 2:
        raise GaitDataError(f"{source}: expected two belts (one per foot); found {names}.")
    intact = [n for n in names if n != report["prosthetic_belt"]][0]
    pros_belt, intact_belt = grf.belt(report["prosthetic_belt"]), grf.belt(intact)
    grf_table = pd.DataFrame({
        "time_s": grf.time_s,
        "prosthetic_vertical_N": pros_belt.vertical_N,
        "intact_vertical_N": intact_belt.vertical_N,
        "prosthetic_ap_N": pros_belt.force_N[:, 0],
        "intact_ap_N": intact_belt.force_N[:, 0],
    })
    report["body_weight_N"] = body_weight_N
    return signals, grf_table, report


# --------------------------------------------------------------------------- filter
def _filter_kind(column: str) -> str | None:
    if column.endswith(("_angle_rad", "_velocity_rad_s")) and "ref_angle" not in column:
        return "kinematics"
    if column.endswith("_moment_Nm"):
        return "kinetics"
    if column.endswith("_N") and (column.startswith(("prosthetic_", "intact_"))):
        return "grf"
    if column.startswith("strap_"):
        return "brace_force"
    return None   # controller parameters, phase, state, sensor: exact values, not filtered


def filter_trial(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping,
                 ) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Zero-lag low-pass filter every measured signal with the cut-off of its kind.

    Joint power is derived here, from the filtered moment and angular velocity
    (:func:`gaitstats.conventions.joint_power_W`).
    """
    from gaitstats.signals.filtering import butterworth_lowpass

    settings = config.get("filter", {})
    source = f"{report['subject']}/{report['trial']}"

    def run(table, rate):
        out = table.copy()
        for col in table.columns:
            kind = _filter_kind(col)
            if kind is None or len(table) == 0:
                continue
            spec = settings.get(kind, {"cutoff_hz": 20.0 if kind != "brace_force" else 10.0, "order": 2})
            out[col] = butterworth_lowpass(table[col].to_numpy(dtype=float), sampling_rate_hz=rate,
                                           cutoff_hz=spec["cutoff_hz"], order=spec.get("order", 2),
                                           name=f"{source} {col}")
        return out

    filtered = run(signals, float(report["rate_hz"]))
    for joint in _JOINTS:
        if f"{joint}_moment_Nm" in filtered and f"{joint}_velocity_rad_s" in filtered:
            filtered[f"{joint}_power_W"] = joint_power_W(filtered[f"{joint}_moment_Nm"],
                                                         filtered[f"{joint}_velocity_rad_s"])
    filtered_grf = run(grf, float(report["grf_rate_hz"])) if len(grf) else grf
    return filtered, filtered_grf


# --------------------------------------------------------------------------- events
def detect_trial_events(signals: pd.DataFrame, grf: pd.DataFrame, report: Mapping, config: Mapping) -> pd.DataFrame:
    """Heel strikes and toe-offs of the prosthetic (and intact) foot, capture clock.

    With GRF: heel strike at load onset and toe-off when the belt's vertical force
    falls below the configured fraction of body weight (thesis §2.1).  Without GRF
    (controller log only): heel strike from the heel sensor, toe-off at the
    controller's stance-to-swing transition (state 0 begins).
    """
    from gaitstats.signals.events import belt_events, controller_events

    ev = config.get("events", {})
    if len(grf):
        tables = []
        for foot in ("prosthetic", "intact"):
            t = belt_events(grf["time_s"].to_numpy(), grf[f"{foot}_vertical_N"].to_numpy(),
                            body_weight_N=float(report["body_weight_N"]), belt=foot, **_belt_options(config))
            t = t.rename(columns={"belt": "foot"})
            t["source"] = "grf"
            tables.append(t)
        events = pd.concat(tables, ignore_index=True)
    else:
        time = signals["time_s"].to_numpy()
        strikes = controller_events(time, signals["heel_contact"].to_numpy(),
                                    debounce_s=ev.get("controller_debounce_s", 0.05),
                                    source=f"{report['subject']}/{report['trial']}")
        state = signals["state"].to_numpy()
        swing_starts = np.flatnonzero((state[1:] == 0) & (state[:-1] != 0)) + 1
        offs = pd.DataFrame({"belt": "controller", "kind": "toe_off", "time_s": time[swing_starts],
                             "sample": swing_starts})
        events = pd.concat([strikes, offs], ignore_index=True).rename(columns={"belt": "foot"})
        events["foot"] = "prosthetic"
        events["source"] = "controller"
    return events.sort_values(["foot", "time_s"], kind="stable").reset_index(drop=True)[
        ["foot", "kind", "time_s", "sample", "source"]]


# --------------------------------------------------------------------------- cycles
def _signal_columns(signals: pd.DataFrame) -> list[str]:
    return [c for c in signals.columns if c != "time_s" and _filter_kind(c) in ("kinematics", "kinetics")
            or c.endswith("_power_W")]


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
    from gaitstats.signals.cycles import cycle_table, normalize_to_cycles

    cfg = config.get("cycles", {})
    n_points = int(cfg.get("n_points", 101))
    source = f"{report['subject']}/{report['trial']}"
    mine = events[events["foot"] == "prosthetic"]
    strikes = mine.loc[mine["kind"] == "heel_strike", "time_s"].to_numpy()
    offs = mine.loc[mine["kind"] == "toe_off", "time_s"].to_numpy()
    time = signals["time_s"].to_numpy()
    columns = _signal_columns(signals)
    state = {c: signals[c].to_numpy() for c in ("ankle_angle_rad", "ankle_velocity_rad_s") if c in signals}
    table = cycle_table(strikes, toe_offs_s=offs, outlier_max_robust_z=cfg.get("outlier_max_robust_z", 3.5),
                        time_s=time, signals=state)
    long = normalize_to_cycles(time, {c: signals[c].to_numpy() for c in columns}, strikes,
                               n_points=n_points, source=source)
    if len(grf):
        g = normalize_to_cycles(grf["time_s"].to_numpy(), {"grf_vertical_N": grf["prosthetic_vertical_N"].to_numpy()},
                                strikes, n_points=n_points, source=source)
        long = long.merge(g[["cycle", "cycle_pct", "grf_vertical_N"]], on=["cycle", "cycle_pct"], how="inner")
    keep = set(long["cycle"].unique())
    table = table[table["cycle"].isin(keep)].reset_index(drop=True)
    return _report_labels(report, long), _report_labels(report, table)


# --------------------------------------------------------------------------- metrics
def _analysed(cycle_table: pd.DataFrame, study_cfg: Mapping, source: str) -> pd.DataFrame:
    """The cycles the study's metrics use: `count` consecutive usable cycles from `first`."""
    from gaitstats.metrics.gait import select_cycles

    spec = study_cfg.get("cycles") or {}
    usable = cycle_table[~cycle_table["outlier"].astype(bool) & cycle_table["stance_pct"].notna()]
    excluded = sorted(set(cycle_table["cycle"]) - set(usable["cycle"]))
    return select_cycles(cycle_table, first=spec.get("first", 0), count=spec.get("count"),
                         exclude=excluded, source=source)


def compute_trial_metrics(subject: Subject, trial: Trial, config: Mapping, *, cycles: pd.DataFrame | None = None,
                          cycle_table: pd.DataFrame | None = None, signals: pd.DataFrame | None = None,
                          report: Mapping | None = None) -> pd.DataFrame:
    """Per-trial metrics in long form: one row per metric with mean, SD and n.

    Gait trials: the peak metrics of :mod:`gaitstats.metrics.gait` per analysed cycle
    (the study's ``cycles`` setting), their mean and SD, and the stance percentage.
    Brace trials: peak strap force per sensor (already filtered at 10 Hz) with the fit
    forces and the measured migration, for the study-level normalisation.
    """
    source = _source(subject, trial)
    if trial_kind(trial) == "brace":
        m = trial.measurements
        rows = [
            {"metric": "peak_top_N", "mean": float(np.max(signals["strap_top_N"])), "sd": np.nan, "n_cycles": 0},
            {"metric": "peak_bottom_N", "mean": float(np.max(signals["strap_bottom_N"])), "sd": np.nan, "n_cycles": 0},
            {"metric": "f0_top_N", "mean": float(m["brace_f0_top_N"]), "sd": np.nan, "n_cycles": 0},
            {"metric": "f0_bottom_N", "mean": float(m["brace_f0_bottom_N"]), "sd": np.nan, "n_cycles": 0},
            {"metric": "migration_mm", "mean": float(m["migration_mm"]), "sd": np.nan, "n_cycles": 0},
        ]
        return _label(pd.DataFrame(rows), subject, trial)
    from gaitstats.metrics.gait import gait_cycle_metrics, summarize_trial_metrics

    study_cfg = config["studies"][trial.study]
    chosen = _analysed(cycle_table, study_cfg, source)
    per_cycle = gait_cycle_metrics(cycles[cycles["cycle"].isin(chosen["cycle"])], chosen,
                                   mass_kg=subject.mass_kg, source=source)
    per_cycle = per_cycle.merge(chosen[["cycle", "stance_pct"]], on="cycle")
    summary = summarize_trial_metrics(per_cycle)
    return _label(summary, subject, trial)


def _label(table: pd.DataFrame, subject: Subject, trial: Trial) -> pd.DataFrame:
    return _prepend_labels(table, {"subject": subject.id, "trial": trial.id, "study": trial.study,
                                   **trial.conditions})


# --------------------------------------------------------------------------- Lyapunov
def estimate_trial_lyapunov(subject: Subject, trial: Trial, config: Mapping, *, signals: pd.DataFrame,
                            cycles: pd.DataFrame, cycle_table: pd.DataFrame) -> tuple[dict, pd.DataFrame]:
    """Toe-off Lyapunov exponent of the analysed cycles (thesis §3.3.4), plus the portrait samples.

    The analysed cycles are split into halves A and B; each toe-off point (ankle angle,
    angular velocity) is scaled by the SD of the continuous signal over the analysed
    cycles (config ``lyapunov.scale: sd``) or left in rad and rad/s (``raw``).  The
    nolds ``lyap_r`` estimate of the continuous ankle angle is reported beside it.
    """
    from gaitstats.nonlinear import lyapunov_kantz_toe_off, nolds_lyap_r

    source = _source(subject, trial)
    lcfg = config.get("lyapunov", {})
    chosen = _analysed(cycle_table, config["studies"][trial.study], source)
    points = chosen[["ankle_angle_rad_at_toe_off", "ankle_velocity_rad_s_at_toe_off"]].to_numpy(dtype=float)
    time = signals["time_s"].to_numpy()
    inside = np.zeros(time.size, dtype=bool)
    half_of = np.full(time.size, "", dtype=object)
    n_half = len(chosen) // 2
    cycle_of = np.full(time.size, -1)
    for i, row in enumerate(chosen.itertuples()):
        mask = (time >= row.start_s) & (time < row.end_s)
        inside |= mask
        cycle_of[mask] = row.cycle
        half_of[mask] = "A" if i < n_half else ("B" if i < 2 * n_half else "")
    angle = signals["ankle_angle_rad"].to_numpy()
    velocity = signals["ankle_velocity_rad_s"].to_numpy()
    raw = lcfg.get("scale", "sd") == "raw"
    axis_sd = None if raw else (float(np.std(angle[inside], ddof=1)), float(np.std(velocity[inside], ddof=1)))
    window = lcfg.get("fit_window")
    result = lyapunov_kantz_toe_off(points, axis_sd=axis_sd, raw_units=raw,
                                    fit_window=tuple(window) if window else None)
    rate = float(1.0 / np.median(np.diff(time)))
    stride_s = float(np.mean(chosen["duration_s"]))
    # nolds.lyap_r is O(N^2): decimate the (already low-passed) angle to about 50 Hz
    step = max(1, int(round(rate / 50.0)))
    rate_r = rate / step
    nolds_settings = {"emb_dim": 4, "lag_samples": int(round(0.04 * rate_r)),
                      "min_tsep_samples": int(round(stride_s * rate_r)), "trajectory_len": 20,
                      "sampling_rate_hz": rate_r}
    lyap_r = nolds_lyap_r(angle[inside][::step], emb_dim=4, lag=nolds_settings["lag_samples"],
                          min_tsep=nolds_settings["min_tsep_samples"], trajectory_len=20)
    summary = {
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
        "nolds_lyap_r_settings": nolds_settings,
    }
    toe = np.zeros(time.size, dtype=int)
    for t in chosen["toe_off_s"]:
        toe[int(np.argmin(np.abs(time - t)))] = 1
    keep = inside & (half_of != "")
    portrait = pd.DataFrame({
        "cycle": cycle_of[keep], "half": half_of[keep], "time_s": time[keep],
        "ankle_angle_deg": np.rad2deg(angle[keep]), "ankle_velocity_deg_per_s": np.rad2deg(velocity[keep]),
        "is_toe_off": toe[keep],
    })
    return summary, _label(portrait, subject, trial)


# --------------------------------------------------------------------------- study tables
def collect_study_metrics(tables: list[pd.DataFrame], study: str, config: Mapping) -> pd.DataFrame:
    """Join the per-trial metric tables of a study; normalise as the study needs.

    Gait studies: ``mean_norm``/``sd_norm`` against the healthy reference when the study
    names a ``healthy_speed_group`` (thesis fig. 3.8).  A study with a ``baseline`` level (the
    brace study): one row per subject x level with the normalised forces and migration
    (thesis §5.4.2).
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
        return brace_metrics_table(wide, within=within, baseline=study_cfg.get("baseline", "Control"),
                                   source=f"study {study}")
    group = study_cfg.get("healthy_speed_group")
    table["mean_norm"] = np.nan
    table["sd_norm"] = np.nan
    table["healthy_mean"] = np.nan
    if group:
        from gaitstats.metrics.gait import load_healthy_reference

        ref = load_healthy_reference(config.get("healthy_reference"))
        ref = ref[ref["speed_group"] == group].set_index("metric")["mean"]
        hit = table["metric"].isin(ref.index)
        healthy = table.loc[hit, "metric"].map(ref)
        table.loc[hit, "healthy_mean"] = healthy
        table.loc[hit, "mean_norm"] = table.loc[hit, "mean"] / healthy
        table.loc[hit, "sd_norm"] = table.loc[hit, "sd"] / healthy.abs()
    return table


_LYAPUNOV_LIST_FIELDS = ("separations", "cycles", "nolds_lyap_r_settings", "axis_sd")


def collect_lyapunov(summaries: list[Mapping]) -> pd.DataFrame:
    """One row per trial of the toe-off exponents; the per-pair lists stay in the per-trial JSON."""
    first = ["subject", "trial", "study"]
    keep = first + [k for k in summaries[0] if k not in set(first) | set(_LYAPUNOV_LIST_FIELDS)]
    return pd.DataFrame(list(summaries))[keep]


_CURVE_SIGNALS = {
    "ankle_angle_rad": ("ankle_angle_deg", np.rad2deg),
    "ankle_velocity_rad_s": ("ankle_velocity_deg_per_s", np.rad2deg),
    "knee_angle_rad": ("knee_angle_deg", np.rad2deg),
    "knee_velocity_rad_s": ("knee_velocity_deg_per_s", np.rad2deg),
}


def collect_curves(items: list[tuple[Subject, Trial, pd.DataFrame, pd.DataFrame]], study: str,
                   config: Mapping) -> pd.DataFrame:
    """Mean and SD curves over the analysed cycles of every trial of a study (long table)."""
    from gaitstats.signals.cycles import cycle_mean_sd

    out = []
    for subject, trial, cycles, table in items:
        chosen = _analysed(table, config["studies"][study], _source(subject, trial))
        sel = cycles[cycles["cycle"].isin(chosen["cycle"])].copy()
        signals = {}
        for col in sel.columns:
            if not (col in _CURVE_SIGNALS or col == "grf_vertical_N" or col.endswith(("_moment_Nm", "_power_W"))):
                continue   # keys, labels and time
            if col in _CURVE_SIGNALS:
                name, fn = _CURVE_SIGNALS[col]
                signals[name] = fn(sel[col].to_numpy())
            else:
                signals[col] = sel[col].to_numpy()
                if col.endswith(("_moment_Nm", "_power_W")):
                    signals[col.replace("_Nm", "_Nm_per_kg").replace("_W", "_W_per_kg")] = (
                        sel[col].to_numpy() / subject.mass_kg)
                if col == "grf_vertical_N":
                    signals["grf_vertical_BW"] = sel[col].to_numpy() / (subject.mass_kg * _G)
        frame = pd.DataFrame({"cycle": sel["cycle"].to_numpy(), "cycle_pct": sel["cycle_pct"].to_numpy(), **signals})
        stats = cycle_mean_sd(frame, list(signals))
        rows = []
        for name in signals:
            rows.append(pd.DataFrame({"signal": name, "cycle_pct": stats["cycle_pct"],
                                      "mean": stats[f"{name}_mean"], "sd": stats[f"{name}_sd"],
                                      "n_cycles": stats["n_cycles"]}))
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

    scfg = config.get("stats", {})
    settings = StatsSettings(alpha=scfg.get("alpha", 0.05), lsd=scfg.get("lsd", "paired"),
                             correction=scfg.get("correction", "none"))
    within = config["studies"][study]["within"]
    return analyze_repeated_measures(table, subject="subject", within=within, dv=metric, settings=settings,
                                     conditions=stats_conditions(config, study),
                                     source=f"results/metrics/{study}.csv")
