"""The checks of a trial's files and signals, the reader of its files, and a validated folder's stamp.

Each ``*_problems`` function returns the problems it finds (one line each, naming the file,
what was expected and what was found); each ``check_*`` function raises the first as a
:class:`~gaitstats.errors.GaitDataError`.  :mod:`gaitstats.workflow.steps` calls them where
a trial's data are ingested, in every subject's job; ``gaitstats validate``
(:mod:`gaitstats.commands.validate`) runs those steps on a whole raw folder before a run.
Both import this module; it imports neither of them, nor :mod:`gaitstats.workflow.ingest`.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from gaitstats.conventions import STANDARD_GRAVITY_M_S2, body_weight_N, joint_power_W
from gaitstats.errors import GaitDataError
from gaitstats.plausibility import (ankle_stance_sign_problem, body_problems, dominant_sign_problem, fit_scale,
                                    flat_run_problem, range_problem, ratio_problem, value_problem)
from gaitstats.signals.kinematics import ankle_angle_from_c3d
from gaitstats.workflow.provenance import file_sha256

__all__ = ["angle_agreement_problems", "brace_problems", "check_brace_sources", "check_gait_sources",
           "duplicate_file_problems", "event_side_problems", "force_flat_run_problems", "grf_problems",
           "joint_signal_problems", "migration_problem", "one_line_per_cause", "read_trial_file",
           "requirement_problems", "strap_order_problem", "subject_plausibility_problems", "write_validation_report"]

# kind -> (module, function, config section with the reader's settings)
_READERS = {
    "c3d": ("gaitstats.io.c3d", "read_c3d", "c3d"),
    "treadmill": ("gaitstats.io.treadmill", "read_treadmill_csv", "treadmill"),
    "controller_log": ("gaitstats.io.prosthesis_log", "read_controller_log", "controller_log"),
    "brace_force": ("gaitstats.io.brace", "read_brace_force", "brace_force"),
}


def read_trial_file(kind: str, path: Path, config: Mapping[str, Any] | None = None, *,
                    rate_hz: float | None = None):
    """Read one raw file with the reader of its kind and the reader settings of ``config``.

    Parameters
    ----------
    rate_hz : float, optional
        Declared sampling rate of this file, Hz: the trial's ``rate_hz.<kind>`` in subject.yaml
        (:attr:`gaitstats.manifest.Trial.rate_hz`), which overrides config ``<kind>.rate_hz``.
        None: the config's.

    Raises
    ------
    GaitDataError
        For any problem in the file (from the reader), or an unknown kind.
    """
    if kind not in _READERS:
        raise GaitDataError(f"{path}: unknown file kind {kind!r}; expected one of {sorted(_READERS)}.")
    module, function, section = _READERS[kind]
    reader = getattr(importlib.import_module(module), function)
    settings = dict((config or {}).get(section) or {}) if section else {}
    if rate_hz is not None:
        if kind == "c3d":
            raise GaitDataError(f"{path}: a C3D file declares its own rates; rate_hz applies to "
                                "treadmill, controller_log and brace_force files.")
        settings["rate_hz"] = float(rate_hz)
    return reader(Path(path), **settings)


def write_validation_report(path: Path, *, folder: Path, notes: list[str]) -> None:
    """Write the stamp of a validated subject folder: the folder and any reader warnings."""
    lines = [f"{folder}: ok"] + [f"warning: {n}" for n in notes]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


# --------------------------------------------------------------------------- plausibility and cross-checks
# Called by gaitstats.workflow.steps where the data are ingested (so also by gaitstats validate):
# each returns the problems found (one line each, naming the file); check_* raise the first.
_JOINTS = ("ankle", "knee")
#: Which joint moment dominates in walking, and the evidence (plausibility.dominant_sign_problem).
_DOMINANT_MOMENT = {"ankle": ("plantarflexor", "dorsiflexor",
                              "Schwartz 2008: peak plantarflexor moment 1.19 +- 0.25 N*m/kg, dorsiflexor above -0.33")}
#: Below this largest ankle moment the foot had no loaded stance to judge the sign by, N*m/kg:
#: under the smallest peak plantarflexor moment of Schwartz 2008's 368 children (0.41).
_MIN_STANCE_MOMENT_N_M_PER_KG = 0.3


def _raise_first(problems: list[str]) -> None:
    if problems:
        raise GaitDataError(problems[0])


#: Fields of subject.yaml that every trial of a subject shares: a mistake in one of them is one cause,
#: however many trials it breaks.
_SUBJECT_FIELDS = ("mass_kg", "height_m", "device_side")


def _cause_key(line: str):
    """What makes two problem lines one cause: the same line, or the same subject-level likely cause."""
    cause = line.split("Likely cause: ", 1)[1] if "Likely cause: " in line else ""
    if cause and any(name in cause for name in _SUBJECT_FIELDS):
        return ("cause", cause)
    return ("line", line)


def one_line_per_cause(problems: list[str]) -> list[str]:
    """Keep the first line of each cause, in order: one mistake in subject.yaml is reported once.

    A body mass in pounds or a wrong ``device_side`` breaks every trial of the subject, each trial
    saying so in the same words; the first of those lines is kept (it names the file, the field
    and the fix) and the repeats are dropped.  Lines of independent problems are all kept.

    Examples
    --------
    >>> one_line_per_cause(["a: x. Likely cause: mass_kg is in pounds.", "b: y. Likely cause: mass_kg is in pounds.",
    ...                     "c: z.", "c: z."])
    ['a: x. Likely cause: mass_kg is in pounds.', 'c: z.']
    """
    seen, out = set(), []
    for line in problems:
        key = _cause_key(line)
        if key not in seen:
            seen.add(key)
            out.append(line)
    return out


def subject_plausibility_problems(subject, config: Mapping[str, Any]) -> list[str]:
    """Body mass, height and BMI of a subject against config ``plausibility`` (a mass in pounds, a height in cm)."""
    p = config["plausibility"]
    return body_problems(subject.mass_kg, subject.height_m, mass_band=p["mass_kg"], height_band=p["height_m"],
                         bmi_band=p["bmi_kg_per_m2"], source=f"{subject.folder / 'subject.yaml'}")


def duplicate_file_problems(subject, trial) -> list[str]:
    """Files of ``trial`` whose bytes equal a file of another trial of the subject (SHA-256).

    The same recording listed under two conditions would enter the statistics twice.
    """
    problems = []
    for kind, path in trial.files.items():
        digest = file_sha256(path)
        for other in subject.trials:   # reported once, in the later of the two trials
            if other.id == trial.id:
                break
            for other_path in other.files.values():
                if Path(other_path).stat().st_size == Path(path).stat().st_size and file_sha256(other_path) == digest:
                    problems.append(
                        f"{path}: the same bytes (SHA-256 {digest[:12]}) as {other_path} of trial {other.id}; "
                        f"expected one recording per trial ({kind} of trial {trial.id}). Remove the copy or list "
                        "the right file in subject.yaml."
                    )
                    return problems
    return problems


def _signal_source(log, c3d) -> str:
    return str(log.path if log is not None else c3d.path)


def joint_signal_problems(signals, *, source: str, mass_kg: float, config: Mapping[str, Any],
                          from_log: bool, only_ankle_angle: bool = False) -> list[str]:
    """Joint angles, velocities, moments and powers per kg against their bands; stuck signals; signs.

    Parameters
    ----------
    signals : DataFrame
        The joint signals of :func:`gaitstats.workflow.steps.ingest_trial` (SI, ``time_s``).
    from_log : bool
        True for a controller log: its columns are named ``<joint>_torque_Nm``, and its velocity
        is checked against the derivative of its angle (the C3D's velocity is that derivative).
    only_ankle_angle : bool
        True when the log's ankle angle is the trial's only one (no C3D markers to compare it with):
        its sign is then judged against the gait phase
        (:func:`gaitstats.plausibility.ankle_stance_sign_problem`, config ``plausibility.ankle_stance``).
    """
    p = config["plausibility"]
    time = signals["time_s"].to_numpy(dtype=float)
    rate = float((time.size - 1) / (time[-1] - time[0])) if time.size > 1 and time[-1] > time[0] else 1.0
    moment_name = "torque_Nm" if from_log else "moment_Nm"
    problems: list[str] = []
    for joint in _JOINTS:
        angle_col, vel_col, mom_col = f"{joint}_angle_rad", f"{joint}_velocity_rad_s", f"{joint}_moment_Nm"
        if angle_col not in signals:
            continue
        angle = signals[angle_col].to_numpy(dtype=float)
        checks = [(angle_col, angle, "rad", p["joint_angle_rad"][joint], f"joint_angle_rad.{joint}")]
        velocity = signals[vel_col].to_numpy(dtype=float) if vel_col in signals else None
        if velocity is not None:
            checks.append((vel_col, velocity, "rad/s", p["joint_velocity_rad_s"], "joint_velocity_rad_s"))
        moment = signals[mom_col].to_numpy(dtype=float) if mom_col in signals else None
        file_moment = f"{joint}_{moment_name}"
        if moment is not None:
            checks.append((f"{file_moment} / mass_kg", moment / mass_kg, "N*m/kg", p["joint_moment_Nm_per_kg"][joint],
                           f"joint_moment_Nm_per_kg.{joint}"))
            power_col = f"{joint}_power_W"
            if power_col in signals:
                power, what = signals[power_col].to_numpy(dtype=float), f"{power_col} / mass_kg"
            elif velocity is not None:
                power, what = joint_power_W(moment, velocity), f"{joint} power ({file_moment} x {vel_col}) / mass_kg"
            else:
                power = None
            if power is not None:
                checks.append((what, power / mass_kg, "W/kg", p["joint_power_W_per_kg"][joint],
                               f"joint_power_W_per_kg.{joint}"))
        for column, values, unit, band, setting in checks:
            problem = range_problem(values, band=band, column=column, unit=unit, source=source, setting=setting,
                                    time_s=time)
            if problem:
                problems.append(problem)
        for column, values in ((angle_col, angle), (vel_col, velocity), (file_moment, moment)):
            if values is not None:
                problem = flat_run_problem(values, sampling_rate_hz=rate, max_s=p["flat_run_max_s"], column=column,
                                           unit="", source=source, time_s=time)
                if problem:
                    problems.append(problem.replace(" ,", ","))
        if from_log and velocity is not None and not problems:
            scale, _, r2 = fit_scale(np.gradient(angle, time), velocity)
            if np.isfinite(scale) and r2 > 0.5:
                problem = ratio_problem(scale, band=p["velocity_scale"], source=source, setting="velocity_scale",
                                        what=f"column {vel_col} / d({angle_col})/dt (least-squares slope)",
                                        causes=[(180 / np.pi, f"{vel_col} is in deg/s, not rad/s (x57.3)"),
                                                (np.pi / 180, f"{angle_col} is in degrees, {vel_col} in rad/s"),
                                                (-1.0, f"the sign of {vel_col} (or of {angle_col}) is flipped")])
                if problem:
                    problems.append(problem)
        if moment is not None and joint in _DOMINANT_MOMENT and not problems:
            positive, negative, reference = _DOMINANT_MOMENT[joint]
            problem = dominant_sign_problem(moment / mass_kg, column=file_moment, unit="N*m/kg", source=source,
                                            positive=positive, negative=negative, reference=reference,
                                            min_peak=_MIN_STANCE_MOMENT_N_M_PER_KG)
            if problem:
                problems.append(problem)
        if (joint == "ankle" and from_log and only_ankle_angle and not problems and velocity is not None
                and moment is not None and {"phase", "state"} <= set(signals.columns)):
            problem = ankle_stance_sign_problem(time, signals["phase"], signals["state"], angle, velocity, moment,
                                                mass_kg=mass_kg, source=source, moment_column=file_moment,
                                                **p["ankle_stance"])
            if problem:
                problems.append(problem)
    return problems


def grf_problems(grf, *, mass_kg: float, config: Mapping[str, Any], continuous: bool | None = None,
                 flat_runs: bool = True, names: Mapping[str, str] | None = None) -> list[str]:
    """Belt / plate forces in body weights, and body weight from the plates against ``mass_kg``.

    Parameters
    ----------
    grf : gaitstats.io.treadmill.TreadmillGRF
        The belts (a treadmill export, or C3D plates through ``belts_from_c3d``).
    continuous : bool, optional
        Whether someone stands on the plates throughout (a treadmill): then every belt must
        be stepped on and the mean total force must equal body weight.  Default: decided
        from the data (the summed vertical force above 20 % of body weight in 95 % of the samples).
    flat_runs : bool, optional
        Also refuse a belt whose vertical force repeats one value for longer than
        ``plausibility.flat_run_max_s`` (a treadmill export).  C3D plates are checked after
        it is known which carry a foot (:func:`force_flat_run_problems`).
    names : mapping of str to str, optional
        Name of each belt in the messages (C3D plates: ``plate1`` ...); default its own.
    """
    names = dict(names or {})
    p = config["plausibility"]
    source = str(grf.path) if grf.path is not None else "force plates"
    weight = body_weight_N(mass_kg)
    total = np.sum([b.vertical_N for b in grf.belts], axis=0)
    if continuous is None:
        continuous = bool(np.mean(total > 0.2 * weight) >= 0.95)
    problems = []
    peaks = {names.get(b.name, b.name): float(np.nanmax(b.vertical_N)) for b in grf.belts}
    checked = list(peaks) if continuous else [max(peaks, key=peaks.get)]
    for name in checked:
        problem = value_problem(peaks[name] / weight, band=p["grf_peak_BW"], field=name, unit="BW", source=source,
                                setting="grf_peak_BW",
                                what=f"{name} peak vertical force {peaks[name]:.4g} N / (mass_kg x g = {weight:.0f} N)")
        if problem:
            problems.append(problem)
    if continuous and not problems:
        ratio = float(np.mean(total)) / weight
        problem = ratio_problem(ratio, band=p["plate_body_weight_ratio"], source=source,
                                setting="plate_body_weight_ratio",
                                what=f"body weight from the plates (mean total vertical force {np.mean(total):.0f} N) "
                                     f"/ mass_kg x g ({mass_kg:g} kg: {weight:.0f} N)",
                                causes=[(1 / 2.20462, "mass_kg is in pounds, not kg"),
                                        (1e-3, "the forces are in kN, not N"), (1 / STANDARD_GRAVITY_M_S2, "the forces are in kgf"),
                                        (0.5, "only one of two belts is connected")])
        if problem:
            problems.append(problem)
    if flat_runs:
        problems += force_flat_run_problems(grf, spans={b.name: [(-np.inf, np.inf)] for b in grf.belts},
                                            names=names, config=config)
    return problems


def force_flat_run_problems(grf, *, spans: Mapping[str, list], config: Mapping[str, Any],
                            names: Mapping[str, str] | None = None) -> list[str]:
    """Stuck or dead force sensors: a vertical force repeating one value longer than ``plausibility.flat_run_max_s``.

    Parameters
    ----------
    grf : gaitstats.io.treadmill.TreadmillGRF
        The belts / plates.
    spans : mapping of str to list of (float, float)
        Per belt / plate, the intervals checked, s (capture clock): a treadmill belt's whole
        recording (``(-inf, inf)``), an overground plate's span from its first to its last
        contact with a foot.  Plates not named (unused, or carrying no foot) are not
        checked: an overground plate reads its unloaded level, often exactly 0 N, while
        nobody stands on it.
    names : mapping of str to str, optional
        Name of each belt in the messages.
    """
    p = config["plausibility"]
    source = str(grf.path) if grf.path is not None else "force plates"
    names = dict(names or {})
    rate = float(grf.rate_hz_measured)
    time = np.asarray(grf.time_s, dtype=float)
    problems = []
    for belt in grf.belts:
        for start, end in spans.get(belt.name, []):
            inside = (time >= start) & (time <= end)
            problem = flat_run_problem(belt.vertical_N[inside], sampling_rate_hz=rate, max_s=p["flat_run_max_s"],
                                       column=f"{names.get(belt.name, belt.name)} vertical force", unit="N",
                                       source=source, time_s=time[inside])
            if problem:
                problems.append(problem)
    return problems


def _fit_start_N(log, column: str) -> float:
    """Median strap force of the first 2 s of the log (the brace at rest, as fitted), N."""
    values = np.asarray(getattr(log, column), dtype=float)
    return float(np.median(values[log.time_s - log.time_s[0] <= 2.0]))


def strap_order_problem(log, trial, *, match_tolerance: float) -> str | None:
    """The two strap columns hold each other's sensor: each starts at the other strap's fit force.

    After the fit, the top and bottom strap forces were recorded as ``brace_f0_top_N`` and
    ``brace_f0_bottom_N`` (thesis §5.4.1), and each log starts at rest with the brace as fitted, so
    its first 2 s read its own strap's fit force (within 0.5 % in every bundled log).  When each
    column is more than twice ``match_tolerance`` (relative) off its own strap's fit force and
    within ``match_tolerance`` of the other's, the columns are swapped.  Fit forces closer than
    that to each other cannot tell the straps apart, and nothing is said.
    """
    f0 = {name: trial.measurements.get(f"brace_f0_{name}_N") for name in ("top", "bottom")}
    if not all(f0.values()):
        return None
    start = {name: _fit_start_N(log, f"strap_{name}_N") for name in ("top", "bottom")}
    own = [abs(start[n] / float(f0[n]) - 1.0) for n in ("top", "bottom")]
    crossed = [abs(start["top"] / float(f0["bottom"]) - 1.0), abs(start["bottom"] / float(f0["top"]) - 1.0)]
    if not (min(own) > 2 * match_tolerance and max(crossed) <= match_tolerance):
        return None
    return (f"{log.path}: columns strap_top_N and strap_bottom_N are swapped: over the first 2 s strap_top_N reads "
            f"{start['top']:.4g} N, the bottom strap's fit force (measurements.brace_f0_bottom_N {float(f0['bottom']):g} N), "
            f"and strap_bottom_N {start['bottom']:.4g} N, the top strap's (brace_f0_top_N {float(f0['top']):g} N); "
            f"expected each column within {100 * match_tolerance:g} % of its own strap's fit force (config "
            "plausibility.strap_fit_match_tolerance). Likely cause: the two sensors' cables or columns are swapped; "
            "swap the columns with brace_force.rename in config/config.yaml (or fix the export).")


def migration_problem(subject, trial, config: Mapping[str, Any], *, source: str) -> str | None:
    """A constrained brace's migration against the subject's baseline (Control) migration, mm.

    Thesis eq. 5.1 normalises each constrained brace's migration to the Control brace's; a value
    whose ratio to it lies outside ``plausibility.migration_baseline_ratio`` while ten times it (or a
    tenth) lies inside was written in cm (or in tenths of a mm).
    """
    baseline = config["studies"].get(trial.study, {}).get("baseline")
    within = config["studies"].get(trial.study, {}).get("within")
    value = trial.measurements.get("migration_mm")
    if baseline is None or within is None or not value or trial.conditions.get(within) == baseline:
        return None
    base = [t for t in subject.trials if t.study == trial.study and t.conditions.get(within) == baseline
            and t.measurements.get("migration_mm")]
    if not base:
        return None
    m_c = float(base[0].measurements["migration_mm"])
    low, high = config["plausibility"]["migration_baseline_ratio"]
    ratio = float(value) / m_c
    if low <= ratio <= high:
        return None
    causes = [(10.0, "migration_mm of this trial is in cm, not mm (x10)"),
              (0.1, "migration_mm of this trial is in tenths of a mm (/10)")]
    cause = next((why for k, why in causes if low <= ratio * k <= high), "")
    why = f"Likely cause: {cause}." if cause else "Check both measurements."
    return (f"{source}: field trials[{trial.id}].measurements.migration_mm: {float(value):g} mm is {ratio:.3g} times "
            f"the {baseline} brace's migration ({m_c:g} mm, trial {base[0].id}); expected a ratio in [{low:g}, {high:g}] "
            f"(config plausibility.migration_baseline_ratio; thesis eq. 5.1, figure 5.8). {why}")


def brace_problems(log, trial, config: Mapping[str, Any], subject=None) -> list[str]:
    """Strap forces against their band, stuck sensors, the strap order, the fit forces and the migration of a brace trial.

    ``subject`` (optional) gives the other trials, so that the migration is also checked against the
    subject's baseline brace (:func:`migration_problem`).
    """
    p = config["plausibility"]
    source = str(log.path)
    problems = []
    swapped = strap_order_problem(log, trial, match_tolerance=p["strap_fit_match_tolerance"])
    if swapped:
        return [swapped]
    for column, key in (("strap_top_N", "brace_f0_top_N"), ("strap_bottom_N", "brace_f0_bottom_N")):
        values = np.asarray(getattr(log, column), dtype=float)
        for problem in (
            range_problem(values, band=p["strap_force_N"], column=column, unit="N", source=source,
                          setting="strap_force_N", time_s=log.time_s),
            flat_run_problem(values, sampling_rate_hz=float(log.rate_hz), max_s=p["flat_run_max_s"], column=column,
                             unit="N", source=source, time_s=log.time_s),
        ):
            if problem:
                problems.append(problem)
        fit = trial.measurements.get(key)
        if fit and not problems:
            start = float(np.median(values[log.time_s - log.time_s[0] <= 2.0]))
            problem = ratio_problem(start / float(fit), band=p["strap_fit_force_ratio"], source=source,
                                    setting="strap_fit_force_ratio",
                                    what=f"column {column}: median of the first 2 s ({start:.4g} N) / "
                                         f"measurements.{key} ({float(fit):g} N)",
                                    causes=[(1 / STANDARD_GRAVITY_M_S2, f"{column} is in kgf, not N (/9.81)"),
                                            (STANDARD_GRAVITY_M_S2, f"measurements.{key} is in kgf, not N"),
                                            (-1.0, f"the sign of {column} is flipped"),
                                            (1e-3, f"{column} is in kN, not N")])
            if problem:
                problems.append(problem)
    migration = trial.measurements.get("migration_mm")
    if migration is not None and float(migration) != 0.0:
        problem = value_problem(float(migration), band=p["migration_mm"], field=f"trials[{trial.id}].measurements."
                                "migration_mm", unit="mm", source=source.rsplit("/brace/", 1)[0] + "/subject.yaml",
                                setting="migration_mm")
        if problem:
            problems.append(problem)
    if subject is not None and not problems:
        problem = migration_problem(subject, trial, config, source=str(subject.folder / "subject.yaml"))
        if problem:
            problems.append(problem)
    return problems


def check_brace_sources(subject, trial, log, config: Mapping[str, Any]) -> None:
    """Refuse a brace trial whose subject, files or strap forces are implausible (the first problem)."""
    _raise_first(subject_plausibility_problems(subject, config) + duplicate_file_problems(subject, trial)
                 + brace_problems(log, trial, config, subject))


def check_gait_sources(subject, trial, config: Mapping[str, Any], *, log, c3d, grf, signals,
                       marker_events: bool = False) -> None:
    """Refuse a gait trial whose subject, files or signals are implausible, or that lacks a sensor it needs.

    Runs where the data are ingested (:func:`gaitstats.workflow.steps.ingest_trial`), before the
    clocks are aligned, so that a unit mistake is named as such and not as a failed alignment.
    ``marker_events``: the C3D's markers gave gait events (a marker-only walking trial).
    """
    problems = subject_plausibility_problems(subject, config) + duplicate_file_problems(subject, trial)
    where = trial.files.get("c3d", next(iter(trial.files.values())))
    if grf is None and log is None and config["events"]["source"] == "force":
        problems.append(
            f"{where}: events.source is 'force' (events from the force plates), but trial {trial.id} has no force "
            "plates (FORCE_PLATFORM with analog channels), no treadmill file and no controller log, so nothing tells "
            "when the feet strike the ground from the forces. Use events.source auto (the file's events, else the "
            "markers'), in config or in subject.yaml settings."
        )
    elif grf is None and log is None and not marker_events and not (c3d is not None and c3d.events):
        problems.append(
            f"{where}: trial {trial.id} has no force plates (FORCE_PLATFORM with analog channels), no treadmill "
            "file, no controller log, no gait events and no pelvis and foot markers (heel, toe, ASIS and PSIS or "
            "sacrum) to find them from, so nothing tells when the feet strike the ground; expected one of them. "
            "If the file has those markers under other names, map them (config markers.map, docs/raw-data.md)."
        )
    if log is not None and grf is None:
        heel = log.heel_contact
        if heel.size and heel.min() == heel.max():
            problems.append(
                f"{log.path}: column heel_contact is {int(heel[0])} in all {heel.size} samples; the heel sensor "
                "never changes, and this trial has no force data to find heel strikes with. Expected 0 (unloaded) "
                "and 1 (loaded): check the sensor's wiring."
            )
    if signals is not None:   # a treadmill-only trial has no joint signals
        problems += joint_signal_problems(signals, source=_signal_source(log, c3d), mass_kg=subject.mass_kg,
                                          config=config, from_log=log is not None,
                                          only_ankle_angle=log is not None and (c3d is None or not c3d.markers))
    if grf is not None:
        treadmill = "treadmill" in trial.files
        problems += grf_problems(grf, mass_kg=subject.mass_kg, config=config, continuous=True if treadmill else None,
                                 flat_runs=treadmill,
                                 names=None if treadmill else {b.name: f"plate{k}" for k, b in enumerate(grf.belts, 1)})
    _raise_first(problems)


def angle_agreement_problems(log, c3d, side: str, offset_s: float, config: Mapping[str, Any]) -> list[str]:
    """Controller ankle angle against the C3D marker ankle angle at the clock offset (scale, sign, offset).

    Skipped (no problem) when the C3D has no markers for the angle.
    """
    if "ankle" not in log.joints or side not in ("left", "right") or not c3d.markers:
        return []
    try:
        time, marker_angle = ankle_angle_from_c3d(c3d, side)
    except GaitDataError:
        return []
    logged = np.interp(time + offset_s, log.time_s, log.data["ankle_angle_rad"].to_numpy(dtype=float),
                       left=np.nan, right=np.nan)
    scale, bias, r2 = fit_scale(logged, marker_angle)
    if not np.isfinite(scale):
        return []
    p = config["plausibility"]
    problems = []
    if not p["angle_scale"][0] <= scale <= p["angle_scale"][1]:
        wrong_side = _other_side_fit(log, c3d, side, offset_s, band=p["angle_scale"])
        if wrong_side:
            return [wrong_side]
    problem = ratio_problem(scale, band=p["angle_scale"], source=str(log.path), setting="angle_scale",
                            what=f"column ankle_angle_rad against the {side} marker ankle angle of {c3d.path} "
                                 f"(least-squares scale, R^2 {r2:.2f})",
                            causes=[(np.pi / 180, "ankle_angle_rad is in degrees, not radians"),
                                    (-1.0, "the sign of ankle_angle_rad is flipped (dorsiflexion must be +)")])
    if problem:
        problems.append(problem)
    elif abs(bias) > p["angle_bias_max_rad"]:
        problems.append(
            f"{log.path}: column ankle_angle_rad differs from the {side} marker ankle angle of {c3d.path} by a "
            f"constant {bias:+.3f} rad ({np.degrees(bias):+.1f} deg); expected at most {p['angle_bias_max_rad']:g} rad "
            "(config plausibility.angle_bias_max_rad). Likely cause: the encoder's zero (or the marker model's "
            "neutral angle) is off; re-zero the encoder or correct the offset."
        )
    return problems


def _other_side_fit(log, c3d, side: str, offset_s: float, *, band) -> str:
    """The controller angle matches the other leg's marker ankle angle: device_side names the wrong leg."""
    other = "left" if side == "right" else "right"
    try:
        time, marker_angle = ankle_angle_from_c3d(c3d, other)
    except GaitDataError:
        return ""
    logged = np.interp(time + offset_s, log.time_s, log.data["ankle_angle_rad"].to_numpy(dtype=float),
                       left=np.nan, right=np.nan)
    scale, _, r2 = fit_scale(logged, marker_angle)
    if not (np.isfinite(scale) and band[0] <= scale <= band[1] and r2 > 0.5):
        return ""
    return (f"{device_side_source(log.path)}: field device_side: {side}, but the ankle angle of {log.path} matches "
            f"the {other} marker ankle angle of {c3d.path} (scale {scale:.2f}, R^2 {r2:.2f}), not the {side}; "
            f"expected the device's log to follow the device leg. {wrong_device_side_cause(other)}")


def device_side_source(path) -> str:
    """The subject.yaml of a trial file (``<subject>/<kind>/<file>``)."""
    return str(Path(path).parent.parent / "subject.yaml")


def wrong_device_side_cause(other: str) -> str:
    """The one likely-cause sentence of a wrong ``device_side`` (the same for every trial it breaks)."""
    return f"Likely cause: device_side is wrong (the device is on the {other}); set device_side: {other} in subject.yaml."


def _heel_marker(c3d, side: str):
    letter = "R" if side == "right" else "L"
    for label, xyz in c3d.markers.items():
        if label.split(":")[-1].upper() == f"{letter}HEE":
            return label, xyz
    return None, None


def event_side_problems(c3d, side: str, belt: str, strikes_s, *, what: str) -> list[str]:
    """The device-side heel marker must be over the plate chosen for the device foot at its heel strikes.

    Parameters
    ----------
    belt : str
        The plate chosen for the device foot (``belt1``, ``belt2``: plate 1, 2 of the C3D).
    strikes_s : array_like
        Heel strikes of that plate, s (capture clock).
    what : str
        How the plate was chosen, for the message.
    """
    other = "left" if side == "right" else "right"
    label, mine = _heel_marker(c3d, side)
    other_label, theirs = _heel_marker(c3d, other)
    plates = {f"belt{k + 1}": p for k, p in enumerate(c3d.force_plates)}
    plate = plates.get(belt)
    if mine is None or theirs is None or plate is None or getattr(plate, "cop_m", None) is None:
        return []
    point_time = np.asarray(c3d.point_time_s, dtype=float)
    analog_time = np.asarray(c3d.analog_time_s, dtype=float) if hasattr(c3d, "analog_time_s") else None
    if analog_time is None or len(analog_time) != len(plate.cop_m):
        return []
    axis = plate.vertical_axis
    closer_mine = closer_theirs = 0
    for t in np.asarray(strikes_s, dtype=float):
        ia = int(np.searchsorted(analog_time, t + 0.1))
        ip = int(np.searchsorted(point_time, t + 0.1))
        if ia >= len(analog_time) or ip >= len(point_time):
            continue
        cop = np.delete(np.asarray(plate.cop_m[ia], dtype=float), axis)
        d_mine = np.linalg.norm(np.delete(np.asarray(mine[ip], dtype=float), axis) - cop)
        d_theirs = np.linalg.norm(np.delete(np.asarray(theirs[ip], dtype=float), axis) - cop)
        if np.isfinite(d_mine) and np.isfinite(d_theirs):
            closer_mine += d_mine < d_theirs
            closer_theirs += d_theirs < d_mine
    if closer_theirs > max(2, 2 * closer_mine):
        return [
            f"{c3d.path}: {what} {belt} for the {side} (device) foot, but at {closer_theirs} of its "
            f"{closer_mine + closer_theirs} heel strikes the centre of pressure is under the {other} heel marker "
            f"{other_label}, not {label}; expected the device foot on its own plate. Likely cause: the Left/Right "
            "contexts of the C3D events are swapped (or device_side in subject.yaml is wrong)."
        ]
    return []


#: A study requirement (config ``studies.<study>.requires``) -> the columns that give it, any of (all of) each.
_REQUIREMENTS = {
    "ankle_angle": [["ankle_angle_rad"]], "knee_angle": [["knee_angle_rad"]],
    "ankle_moment": [["ankle_moment_Nm"]], "knee_moment": [["knee_moment_Nm"]],
    "ankle_power": [["ankle_power_W"], ["ankle_moment_Nm", "ankle_velocity_rad_s"]],
    "knee_power": [["knee_power_W"], ["knee_moment_Nm", "knee_velocity_rad_s"]],
}


def requirement_problems(trial, config: Mapping[str, Any], *, signals, has_force: bool, foot_markers,
                         report) -> list[str]:
    """What the trial's study requires (``studies.<study>.requires``) and the trial lacks, one line each.

    Joint signals count when any side has them (a power also as moment x angular velocity, as
    the filter step derives it); ``grf``: force plates or a treadmill file (``has_force``);
    ``heel_markers``: both heels in the C3D.
    """
    wanted = config["studies"][trial.study]["requires"]
    if not wanted:
        return []
    where = trial.files.get("c3d", next(iter(trial.files.values())))
    have = set(signals.columns)
    problems = []
    for name in wanted:
        if name in _REQUIREMENTS:
            ok = any(set(group) <= have for group in _REQUIREMENTS[name])
            why = report.get("kinematics", "the file's model outputs (or controller log) do not have it")
        elif name == "grf":
            ok = has_force
            why = "the trial has no force plates or treadmill file"
        else:   # heel_markers
            ok = {"left_heel_x_m", "right_heel_x_m"} <= set(foot_markers.columns)
            why = f"heel markers of both feet were not found (marker preset {report.get('markers', {}).get('preset')}; " \
                  "map them with markers.map)"
        if not ok:
            problems.append(f"{where}: study {trial.study!r} requires {name} (studies.{trial.study}.requires), which "
                            f"trial {trial.id} does not give: {why}. Add it to the recording, or leave the trial out "
                            "of the study.")
    return problems

