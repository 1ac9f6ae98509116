"""``gaitstats inspect FILE``: say what a raw file holds.

For a C3D file: rates, frames, first frame, markers, analog channels, force plates
(type, corners, vertical axis, peak vertical force, the contacts found after
removing each plate's unloaded offset, and the detected gait events), and the
file's own events.  Other files go to :func:`gaitstats.manifest.inspect_table`.

Detected gait events are those of the pipeline (:func:`gaitstats.signals.events.belt_events`):
the offset-corrected vertical force of each plate, low-pass filtered as in
``config/config.yaml`` (``filter.grf``: 20 Hz, order 2), toe-off below 10 % of body
weight, heel strike at the load onset (20 N, or the toe-off threshold if lower).
Body weight is ``--body-mass-kg`` × g, or else the plates' estimate of
:func:`gaitstats.metrics.body_mass.body_mass_from_plates` (quiet standing, else the mean
total vertical force over whole gait cycles on the plates, / g; ``body_mass_estimate`` says
which, with its uncertainty, and what to do when there is none or it is implausible against
config ``plausibility.mass_kg``).  Without an estimate the detection falls back to the mean
total vertical force of the loaded plates
(:func:`gaitstats.signals.events.estimate_body_weight_N`), with a note that it is too low.

As the pipeline will use them (config: ``--config``, else ``config/config.yaml`` of the
working folder, else the schema's defaults):

* each file event's side and kind, the convention it was read by and whether it is used
  (:func:`gaitstats.signals.file_events.classify_file_events`);
* with foot markers for both feet, the plate-to-foot verdicts: each plate contact's foot
  and whether it is a clean strike (:func:`gaitstats.workflow.ingest.plate_strikes`),
  which plates are one foot's treadmill belt and which are overground plates or unused
  (:func:`gaitstats.workflow.ingest.plate_roles`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError
from gaitstats.io.c3d import read_c3d, remove_plate_offset
from gaitstats.manifest import inspect_table

__all__ = ["HELP", "NAME", "add_arguments", "c3d_summary", "run"]

NAME = "inspect"
HELP = ("Show what a raw file holds (C3D: rates, markers, analogs, force plates, contacts, "
        "detected heel strikes and toe-offs, the file's events).")

_AXES = "xyz"
#: As config/config.yaml: filter.grf and events.toe_off_fraction_of_body_weight.
_GRF_CUTOFF_HZ, _GRF_ORDER = 20.0, 2
_TOE_OFF_FRACTION = 0.10
_HEEL_STRIKE_N = 20.0
#: Total vertical force below which the subject is taken to be off the plates, N.
_OFF_PLATES_N = 20.0


def add_arguments(parser):
    """Add the ``inspect`` arguments to ``parser``."""
    parser.add_argument("file", type=Path, help="the file to inspect (.c3d, or a table the layout knows)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")
    parser.add_argument("--threshold-n", type=float, default=None,
                        help="contact threshold, N (default: gaitstats.signals.contacts default)")
    parser.add_argument("--body-mass-kg", type=float, default=None,
                        help="body mass, kg, for the 10 %% body-weight toe-off threshold of the detected "
                             "events (default: body weight estimated from the plates)")
    parser.add_argument("--config", type=Path, default=None,
                        help="config/config.yaml whose event, plate and plausibility settings to use (default: "
                             "config/config.yaml of the working folder, else the schema's defaults)")


def _detected_events(trial, corrected, *, body_mass_kg=None, estimate=None):
    """Heel strikes and toe-offs per plate (:func:`gaitstats.signals.events.belt_events`), and how."""
    from gaitstats.signals.events import STANDARD_GRAVITY_M_S2, belt_events, estimate_body_weight_N
    from gaitstats.signals.filtering import butterworth_lowpass

    time = trial.analog_time_s
    loaded = [p for p in corrected if p.loaded]
    info = {"body_weight_N": None, "body_weight_source": None, "toe_off_threshold_N": None,
            "heel_strike_threshold_N": None, "filter": None, "note": None}
    if body_mass_kg is not None:
        if not body_mass_kg > 0:
            raise GaitDataError(f"--body-mass-kg must be positive; got {body_mass_kg} kg.")
        body_weight = body_mass_kg * STANDARD_GRAVITY_M_S2
        info["body_weight_source"] = f"--body-mass-kg {body_mass_kg:g} x g"
    elif estimate is not None and estimate.mass_kg is not None:
        body_weight = estimate.mass_kg * STANDARD_GRAVITY_M_S2
        info["body_weight_source"] = f"estimated from the plates ({estimate.method}; body_mass_estimate)"
    elif loaded:
        total = np.sum([p.vertical_force_N for p in loaded], axis=0)
        body_weight = estimate_body_weight_N(time, [p.vertical_force_N for p in loaded])
        info["body_weight_source"] = "estimated: mean total vertical force of the loaded plates"
        off = float(np.mean(total < _OFF_PLATES_N))
        if off > 0.10:
            info["note"] = (f"the total vertical force is below {_OFF_PLATES_N:g} N for {100 * off:.0f} % of "
                            "the trial, so the subject is not on the plates throughout and the estimated "
                            "body weight is too low; pass --body-mass-kg (and set mass_kg in subject.yaml).")
    else:
        return info, {p.number: None for p in corrected}
    if not body_weight > 0:
        info["note"] = f"body weight {body_weight:.4g} N is not positive; no events detected."
        return info, {p.number: None for p in corrected}
    threshold = _TOE_OFF_FRACTION * body_weight
    onset = min(_HEEL_STRIKE_N, threshold)
    rate = trial.analog_rate_hz
    filtered = _GRF_CUTOFF_HZ < rate / 2
    info.update(body_weight_N=round(float(body_weight), 1), toe_off_threshold_N=round(float(threshold), 1),
                heel_strike_threshold_N=round(float(onset), 1),
                filter=(f"Butterworth low-pass {_GRF_CUTOFF_HZ:g} Hz, order {_GRF_ORDER}, zero lag"
                        if filtered else None))
    events = {}
    for plate in corrected:
        name = f"{trial.path}: plate {plate.number}"
        try:
            fz = plate.vertical_force_N
            if filtered:
                fz = butterworth_lowpass(fz, sampling_rate_hz=rate, cutoff_hz=_GRF_CUTOFF_HZ,
                                         order=_GRF_ORDER, name=name)
            table = belt_events(time, fz, body_weight_N=body_weight,
                                toe_off_fraction_of_body_weight=_TOE_OFF_FRACTION,
                                heel_strike_threshold_N=onset, belt=name)
        except GaitDataError as exc:
            events[plate.number] = {"error": str(exc)}
            continue
        events[plate.number] = {
            kind + "s_s": [round(float(t), 4) for t in table.loc[table["kind"] == kind, "time_s"]]
            for kind in ("heel_strike", "toe_off")
        }
    return info, events


def c3d_summary(path, *, threshold_N=None, body_mass_kg=None, config=None):
    """Return a JSON-ready summary of a C3D file.

    Parameters
    ----------
    path : str or Path
        The C3D file.
    threshold_N : float, optional
        Contact threshold, N; default that of :func:`gaitstats.signals.contacts.detect_contacts`.
    body_mass_kg : float, optional
        Body mass for the detected events, kg; default: body weight estimated from
        the plates (module notes).
    config : mapping, optional
        A loaded config (:func:`gaitstats.config.load_config`); default the schema's defaults.

    Returns
    -------
    dict
        Keys ``file, kind, processor, point_rate_hz, analog_rate_hz, n_frames,
        first_frame, start_time_s, n_points, n_analog_channels, declared_plate_types,
        manufacturer, subjects, markers, model_outputs, model_output_units, body_mass_kg,
        analog_channels, force_plates, walking_direction, detected_events, body_mass_estimate,
        events, plate_verdicts, warnings``.  The file is read as
        ezc3d 1.7.2 reads it (``read_c3d(strict=False)``): ``warnings`` lists each odd
        parameter, what was found and what was assumed.
        Each plate has ``detected_events`` (``heel_strikes_s``, ``toe_offs_s``, or
        ``error``, or None without a body weight); the top-level ``detected_events``
        says how they were found.  ``events`` are the file's own events, each with the
        ``side`` and ``kind`` the pipeline reads from it, the ``convention`` and ``used``
        (``""``, or why it is left out).  ``body_mass_estimate``: ``mass_kg``,
        ``uncertainty_kg``, ``method``, ``detail``, ``plausible`` and ``advice``.
        ``marker_map``: the marker preset and each role's label
        (:meth:`gaitstats.io.c3d.marker_names.MarkerMap.summary`).
        ``plate_verdicts``: None without force plates, else ``body_weight_from`` (the mass
        whose 10 % sets the toe-off threshold: ``--body-mass-kg``, the estimate, the file's
        PROCESSING:Bodymass), ``stances_from``, ``plates``
        (name -> role), ``belt_sides``, ``strikes`` (one per plate contact: ``plate``,
        ``start_s``, ``end_s``, ``side``, ``clean``, ``reason``) and ``note``.
    """
    from gaitstats.config import apply_defaults

    from dataclasses import replace

    from gaitstats.io.c3d.marker_names import canonical_markers, find_marker_map

    config = apply_defaults({}) if config is None else config
    trial = read_c3d(path, strict=False)
    spec = config["markers"]
    marker_map = find_marker_map(trial.markers, preset=spec["preset"], explicit=spec["map"], source=str(path))
    as_read = trial
    trial = replace(trial, markers=canonical_markers(trial.markers, marker_map))   # as the pipeline reads them
    t0 = float(trial.analog_time_s[0]) if trial.analog_time_s.size else 0.0
    detection, plates, estimate = _plate_summaries(trial, t0, threshold_N=threshold_N, body_mass_kg=body_mass_kg,
                                                   config=config)
    summary = _summary(as_read, (detection, plates))   # the file's own labels, not the roles' canonical names
    summary["marker_map"] = marker_map.summary()
    summary["body_mass_estimate"] = _estimate_summary(estimate, config, file_mass_kg=trial.body_mass_kg)
    summary["plate_verdicts"] = _plate_verdicts(trial, *_verdict_body_weight(trial, body_mass_kg, estimate),
                                                config)
    return summary


def _print_marker_map(found: dict) -> None:
    roles = ", ".join(f"{role} {label}" for role, label in found["roles"].items())
    how = "detected" if found["detected"] else "as configured"
    print(f"  marker roles ({found['preset']}, {how}): {roles or 'none found'}")
    if found["missing"]:
        print(f"    not found: {', '.join(found['missing'])} (map them with markers.map, docs/other-labs.md)")


def _verdict_body_weight(trial, body_mass_kg, estimate):
    """Body weight (N) for the pipeline's contact thresholds, and where it came from; (None, why) without one."""
    from gaitstats.conventions import body_weight_N

    if body_mass_kg is not None:
        return body_weight_N(body_mass_kg), f"--body-mass-kg {body_mass_kg:g}"
    if estimate is not None and estimate.mass_kg is not None:
        return body_weight_N(estimate.mass_kg), f"the plates' estimate, {estimate.mass_kg:.1f} kg"
    if trial.body_mass_kg:
        return body_weight_N(trial.body_mass_kg), f"PROCESSING:Bodymass of the file, {trial.body_mass_kg:g} kg"
    return None, "no body mass: pass --body-mass-kg"


def _estimate_summary(estimate, config, *, file_mass_kg=None):
    """The plates' body-mass estimate, whether it is plausible, and what to do when it is not usable."""
    low, high = config["plausibility"]["mass_kg"]
    out = {"mass_kg": None, "uncertainty_kg": None, "method": "none", "detail": "no force plates",
           "plausible": False, "advice": None}
    if estimate is not None:
        out.update(mass_kg=None if estimate.mass_kg is None else round(float(estimate.mass_kg), 2),
                   uncertainty_kg=None if estimate.uncertainty_kg is None else round(float(estimate.uncertainty_kg), 2),
                   method=estimate.method, detail=estimate.detail)
    if out["mass_kg"] is None:
        out["advice"] = ("no usable estimate from the plates: weigh the subject and set mass_kg in subject.yaml "
                         "(a quiet standing of 1 s with both feet on the plates, or walking on a treadmill, would give "
                         "one)" + (f"; the file stores PROCESSING:Bodymass {file_mass_kg:g} kg, the mass its model "
                                   "outputs were normalised by." if file_mass_kg else "."))
    elif not low <= out["mass_kg"] <= high:
        out["advice"] = (f"{out['mass_kg']:g} kg is implausible (config plausibility.mass_kg: {low:g}-{high:g} kg): "
                         "weigh the subject and set mass_kg in subject.yaml.")
    else:
        out["plausible"] = True
        out["advice"] = (f"without a weighed mass, mass_kg: {out['mass_kg']:g} in subject.yaml (+- "
                         f"{out['uncertainty_kg']:g} kg); a weighed mass is better.")
    return out


def _plate_verdicts(trial, body_weight_N, body_weight_source, config):
    """Which plate gets which foot, as the pipeline decides it (:mod:`gaitstats.workflow.ingest`); None without plates."""
    import warnings
    from types import SimpleNamespace

    import pandas as pd

    from gaitstats.errors import GaitDataWarning
    from gaitstats.io.treadmill import belts_from_c3d
    from gaitstats.signals.events import belt_event_tables
    from gaitstats.signals.file_events import file_gait_events
    from gaitstats.signals.foot_placement import marker_gait_events
    from gaitstats.workflow import ingest

    if not trial.force_plates:
        return None
    out = {"body_weight_from": body_weight_source, "stances_from": None, "plates": None, "belt_sides": None,
           "strikes": [], "note": None}
    if body_weight_N is None:
        out["note"] = "no body weight to detect the plate contacts with; pass --body-mass-kg."
        return out
    report = {"warnings": []}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GaitDataWarning)   # the summary's events already name them
            file_events = file_gait_events(trial.events)
        grf = belts_from_c3d(trial, offset=config["treadmill"]["offset"])
        spec, ev = config["filter"]["grf"], config["events"]
        belt_events = belt_event_tables(grf, body_weight_N=body_weight_N, cutoff_hz=spec["cutoff_hz"],
                                        order=spec["order"], **{k: ev[k] for k in (
                                            "toe_off_fraction_of_body_weight", "heel_strike_threshold_N",
                                            "min_contact_s", "min_swing_s")})
        report["file_events"] = file_events[["side", "kind", "time_s"]].values.tolist()
        if trial.markers:
            report["marker_events"] = marker_gait_events(trial.point_time_s, trial.markers,
                                                         vertical_axis=trial.vertical_axis or 2).values.tolist()
        plates = ingest.plate_strikes(trial, belt_events, start_s=float(grf.time_s[0]), file_events=file_events,
                                      config=config, report=report)
        strikes = {b: t.loc[t["kind"] == "heel_strike", "time_s"].to_numpy() for b, t in belt_events.items()}
        # the pipeline's rule, for a subject.yaml that declares no belt_sides and a trial with this file only
        subject = SimpleNamespace(folder=trial.path.parent, device_side=None)
        trial_entry = SimpleNamespace(id=trial.path.stem, belt_sides={}, files={"c3d": trial.path})
        sides = ingest.sides_of_belts(subject, trial_entry, trial, grf, strikes, plates, config, report)
    except GaitDataError as exc:
        out["note"] = str(exc)
        return out
    roles = ingest.plate_roles(trial, grf, sides, plates, str(report.get("belt_sides_from")))
    out.update(stances_from=report.get("stances_from"), belt_sides=dict(sides),
               plates={name: role for name, role in roles.values()})
    if plates is None:
        out["note"] = " ".join(report["warnings"]) or None
        return out
    table = pd.DataFrame(plates).assign(plate=plates["plate"].map(lambda b: roles[b][0]))
    out["strikes"] = [{"plate": r.plate, "start_s": round(float(r.start_s), 4), "end_s": round(float(r.end_s), 4),
                       "side": r.side if isinstance(r.side, str) else None, "clean": bool(r.clean),
                       "reason": r.reason} for r in table.itertuples()]
    return out


def _plate_summaries(trial, t0, *, threshold_N, body_mass_kg, config):
    """(detection info, one dict per plate, mass estimate): offset, contacts and detected events of each plate."""
    from gaitstats.metrics.body_mass import body_mass_from_plates
    from gaitstats.signals.contacts import detect_contacts

    corrected, offsets = [], {}
    for plate in trial.force_plates:
        try:
            fixed = remove_plate_offset(plate)
        except GaitDataError as exc:  # a plate never stepped on that rests far from 0 N
            fixed, offsets[plate.number] = plate, {"error": str(exc)}
        else:
            o = fixed.offset
            offsets[plate.number] = {
                "method": o.method, "vertical_N": round(o.vertical_N, 2), "quiet_s": round(o.quiet_s, 3),
                "from_s": None if o.start_index is None else round(t0 + o.start_index / plate.sampling_rate_hz, 4),
                "to_s": None if o.stop_index is None else round(t0 + o.stop_index / plate.sampling_rate_hz, 4),
            }
        corrected.append(fixed)
    contacts_of = {plate.number: detect_contacts(plate.vertical_force_N, sampling_rate_hz=plate.sampling_rate_hz,
                                                 threshold_N=threshold_N) for plate in corrected}
    loaded = [p for p in corrected if p.loaded]
    estimate = None
    if loaded:   # heel strikes: each plate's contact onsets, which need no body weight
        estimate = body_mass_from_plates(trial.analog_time_s, [p.vertical_force_N for p in loaded],
                                         heel_strikes_s=[trial.analog_time_s[[c.on_index for c in contacts_of[p.number]
                                                                              if not c.starts_at_edge]]
                                                         for p in loaded])
    detection, detected = _detected_events(trial, corrected, body_mass_kg=body_mass_kg, estimate=estimate)
    plates = []
    for plate in corrected:
        rate = plate.sampling_rate_hz
        contacts = contacts_of[plate.number]
        plates.append({
            "number": plate.number,
            "type": plate.type,
            "channels": list(plate.channel_labels),
            "corners_m": np.round(plate.corners_m, 4).tolist(),
            "vertical_axis": ("+" if plate.up_sign > 0 else "-") + _AXES[plate.vertical_axis],
            "sign_flipped": plate.sign_flipped,
            "loaded": plate.loaded,
            "peak_vertical_force_N": _peak(plate.vertical_force_N),
            "offset": offsets[plate.number],
            "contacts": [{"on_s": round(t0 + c.on_index / rate, 4), "off_s": round(t0 + c.off_index / rate, 4),
                          "cut_by_start": c.starts_at_edge, "cut_by_end": c.ends_at_edge} for c in contacts],
            "detected_events": detected[plate.number],
        })
    return detection, plates, estimate


def _peak(values):
    finite = np.asarray(values)[np.isfinite(values)]
    return round(float(finite.max()), 1) if finite.size else None


def _summary(trial, plate_summaries):
    """The JSON-ready summary of a trial (see :func:`c3d_summary`)."""
    detection, plates = plate_summaries
    direction = None if trial.walking_direction is None else trial.walking_direction.tolist()
    return {
        "file": str(trial.path),
        "kind": "c3d",
        "processor": trial.processor,
        "point_rate_hz": trial.point_rate_hz,
        "analog_rate_hz": trial.analog_rate_hz,
        "n_frames": trial.n_frames,
        "first_frame": trial.first_frame,
        "start_time_s": round(float(trial.point_time_s[0]), 4) if trial.n_frames and trial.point_rate_hz > 0 else None,
        "n_points": len(trial.markers) + sum(len(v) for v in trial.model_outputs.values()),
        "n_analog_channels": len(trial.analogs),
        "declared_plate_types": list(trial.declared_plate_types),
        "manufacturer": trial.manufacturer,
        "subjects": list(trial.subjects),
        "markers": list(trial.markers),
        "model_outputs": {kind: list(values) for kind, values in trial.model_outputs.items()},
        "model_output_units": dict(trial.model_output_units),
        "body_mass_kg": trial.body_mass_kg,
        "analog_channels": [{"label": k, "unit": trial.analog_units[k]} for k in trial.analogs],
        "force_plates": plates,
        "walking_direction": {"vector": direction, "rule": trial.walking_direction_rule},
        "detected_events": detection,
        "events": _event_summaries(trial.events),
        "warnings": list(trial.warnings),
    }


def _event_summaries(events):
    """The file's events with the side and kind the pipeline reads from each, and whether it is used."""
    from gaitstats.signals.file_events import classify_file_events

    table = classify_file_events(events)
    return [{"context": r.context, "label": r.label, "time_s": round(float(r.time_s), 4), "side": r.side,
             "kind": r.kind, "convention": r.convention, "used": r.used} for r in table.itertuples()]


def _print_events(events):
    used = [e for e in events if not e["used"]]
    counts = {}
    for e in used:
        counts[(e["side"], e["kind"])] = counts.get((e["side"], e["kind"]), 0) + 1
    print(f"  events ({len(events)}; {len(used)} used as "
          + (", ".join(f"{side} {kind.replace('_', ' ')} {n}" for (side, kind), n in sorted(counts.items())) or "none")
          + "):")
    groups = {}
    for e in events:
        groups.setdefault((e["context"], e["label"]), []).append(e)
    for (context, label), group in groups.items():
        e = group[0]
        times = ", ".join(f"{g['time_s']:g}" for g in group)
        name = f"{context}:{label}" if context else label
        if e["used"]:
            print(f"    {name} ({len(group)}): left out, {e['used']}: {times} s")
        else:
            print(f"    {name} ({len(group)}) -> {e['side']} {e['kind'].replace('_', ' ')} ({e['convention']}): "
                  f"{times} s")


def _print_verdicts(verdicts, estimate):
    print("  body mass from the plates: "
          + (f"{estimate['mass_kg']:g} +- {estimate['uncertainty_kg']:g} kg ({estimate['method']}: {estimate['detail']})"
             if estimate["mass_kg"] is not None else f"none ({estimate['detail']})"))
    print(f"    {estimate['advice']}")
    if verdicts is None:
        return
    if verdicts["plates"]:
        print(f"  plates, as the pipeline assigns them (stances from {verdicts['stances_from'] or 'no markers'}; "
              f"contact thresholds from {verdicts['body_weight_from']}):")
        for name, role in verdicts["plates"].items():
            print(f"    {name}: {role}")
    for s in verdicts["strikes"]:
        print(f"    {s['plate']} {s['start_s']}-{s['end_s']} s: {s['side'] or 'no single foot'}, "
              + ("clean strike" if s["clean"] else f"not clean ({s['reason']})"))
    if verdicts["note"]:
        print(f"    note: {verdicts['note']}")


def _print_text(summary):
    print(f"{summary['file']}: C3D ({summary['processor']}), {summary['n_frames']} frames from frame "
          f"{summary['first_frame']} ({summary['start_time_s']} s), points {summary['point_rate_hz']} Hz, "
          f"analogs {summary['analog_rate_hz']} Hz")
    print(f"  markers ({len(summary['markers'])}): {', '.join(summary['markers'])}")
    _print_marker_map(summary["marker_map"])
    for kind, labels in summary["model_outputs"].items():
        if labels:
            print(f"  {kind} ({len(labels)}): {', '.join(labels)}")
    print(f"  analog channels ({len(summary['analog_channels'])}): "
          + ", ".join(f"{a['label']} [{a['unit']}]" for a in summary["analog_channels"]))
    detection = summary["detected_events"]
    for p in summary["force_plates"]:
        offset = p["offset"]
        offset_text = (f"offset {offset['vertical_N']} N ({offset['method']})" if "error" not in offset
                       else f"offset not removed ({offset['error']})")
        print(f"  plate {p['number']}: type {p['type']}, vertical {p['vertical_axis']}, peak "
              f"{p['peak_vertical_force_N']} N, {offset_text}, {len(p['contacts'])} contacts: "
              + ", ".join(f"{c['on_s']}-{c['off_s']} s" for c in p["contacts"]))
        found = p["detected_events"]
        if found is None:
            continue
        if "error" in found:
            print(f"    detected events: none ({found['error']})")
            continue
        for kind, label in (("heel_strikes_s", "heel strikes"), ("toe_offs_s", "toe-offs")):
            print(f"    detected {label} ({len(found[kind])}): " + ", ".join(f"{t} s" for t in found[kind]))
    if detection["body_weight_N"] is not None:
        print(f"  detected events: toe-off below {detection['toe_off_threshold_N']} N (10 % of "
              f"{detection['body_weight_N']} N body weight, {detection['body_weight_source']}), heel strike "
              f"at {detection['heel_strike_threshold_N']} N"
              + (f", {detection['filter']}" if detection["filter"] else ""))
    if detection["note"]:
        print(f"  note: {detection['note']}")
    print(f"  walking direction: {summary['walking_direction']['vector']} ({summary['walking_direction']['rule']})")
    _print_events(summary["events"])
    _print_verdicts(summary["plate_verdicts"], summary["body_mass_estimate"])


def _table_events(path, kind, *, body_mass_kg=None, rate_hz=None):
    """Detected gait events of a CSV raw file: controller heel strikes / toe-offs, or belt events.

    ``rate_hz`` is the file's measured rate (:func:`gaitstats.manifest.inspect_table`), so a file at a
    rate other than the reader's default (another lab's export) is described rather than refused.
    """
    import numpy as np

    from gaitstats.signals.events import STANDARD_GRAVITY_M_S2, belt_events, controller_events, estimate_body_weight_N
    from gaitstats.signals.filtering import butterworth_lowpass
    from gaitstats.workflow.checks import read_trial_file

    if kind == "controller_log":
        log = read_trial_file(kind, path, rate_hz=rate_hz)
        strikes = controller_events(log.time_s, log.heel_contact, source=str(path))
        state = log.data["state"].to_numpy()
        swing = np.flatnonzero((state[1:] == 0) & (state[:-1] != 0)) + 1
        return {"clock": "controller", "heel_strike_s": [round(float(t), 4) for t in strikes["time_s"]],
                "toe_off_s": [round(float(t), 4) for t in log.time_s[swing]],
                "rule": "heel strike: heel-sensor rising edge; toe-off: state changes to 0 (swing)"}
    if kind == "treadmill":
        grf = read_trial_file(kind, path, rate_hz=rate_hz)
        weight = (body_mass_kg * STANDARD_GRAVITY_M_S2 if body_mass_kg
                  else estimate_body_weight_N(grf.time_s, [b.vertical_N for b in grf.belts]))
        out = {"body_weight_N": round(float(weight), 1),
               "rule": "heel strike: load onset (20 N); toe-off: vertical GRF < 10 % body weight, after a 20 Hz "
                       "zero-lag low-pass"}
        for belt in grf.belts:
            fz = butterworth_lowpass(belt.vertical_N, sampling_rate_hz=grf.rate_hz_measured, cutoff_hz=20.0)
            ev = belt_events(grf.time_s, fz, body_weight_N=weight, belt=belt.name)
            out[belt.name] = {k: [round(float(t), 4) for t in ev.loc[ev["kind"] == k, "time_s"]]
                              for k in ("heel_strike", "toe_off")}
        return out
    return None


def _config(path):
    """``--config``, else config/config.yaml of the working folder, else the schema's defaults."""
    from gaitstats.config import apply_defaults, load_config

    if path is not None:
        return load_config(Path(path))
    if Path("config/config.yaml").is_file():
        return load_config(Path("config/config.yaml"))
    return apply_defaults({})


def run(args):
    """Print the summary of ``args.file``; return the exit code."""
    path = Path(args.file)
    if path.suffix.lower() == ".c3d":
        try:
            summary = c3d_summary(path, threshold_N=args.threshold_n, body_mass_kg=args.body_mass_kg,
                                  config=_config(getattr(args, "config", None)))
        except (GaitDataError, OSError):
            raise
        except Exception as exc:  # noqa: BLE001 - a real file must never end in a traceback (issue 16)
            raise GaitDataError(f"{path}: gaitstats could not summarise the file ({type(exc).__name__}: {exc}); "
                                "please report it with the file.") from exc
        if args.json:
            print(json.dumps(summary, indent=2))
        else:
            _print_text(summary)
        return 0
    result = inspect_table(path)
    result["detected_events"] = _table_events(path, result["kind"], body_mass_kg=args.body_mass_kg,
                                              rate_hz=result["rate_hz"])
    if args.json:
        print(json.dumps(result, indent=2, default=str))
    else:
        print(result)
    return 0
