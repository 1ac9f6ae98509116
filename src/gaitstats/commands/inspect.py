"""``gaitstats inspect FILE``: say what a raw file holds.

For a C3D file: rates, frames, first frame, markers, analog channels, force plates
(type, corners, vertical axis, peak vertical force, the contacts found after
removing each plate's unloaded offset, and the detected gait events), and the
file's own events.  Other files go to :func:`gaitstats.manifest.inspect_table`.

Detected gait events are those of the pipeline (:func:`gaitstats.signals.events.belt_events`):
the offset-corrected vertical force of each plate, low-pass filtered as in
``config/config.yaml`` (``filter.grf``: 20 Hz, order 2), toe-off below 10 % of body
weight, heel strike at the load onset (20 N, or the toe-off threshold if lower).
Body weight is ``--body-mass-kg`` × g, or else estimated by
:func:`gaitstats.signals.events.estimate_body_weight_N` (mean total vertical force of the
loaded plates), which holds only while the subject stays on the plates (treadmill);
a note says so when the total force is near 0 N for more than 10 % of the trial.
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


def _detected_events(trial, corrected, *, body_mass_kg=None):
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
    elif loaded:
        total = np.sum([p.vertical_force_N for p in loaded], axis=0)
        body_weight = estimate_body_weight_N(time, [p.vertical_force_N for p in loaded])
        info["body_weight_source"] = "estimated: mean total vertical force of the loaded plates"
        off = float(np.mean(total < _OFF_PLATES_N))
        if off > 0.10:
            info["note"] = (f"the total vertical force is below {_OFF_PLATES_N:g} N for {100 * off:.0f} % of "
                            "the trial, so the subject is not on the plates throughout and the estimated "
                            "body weight is too low; pass --body-mass-kg.")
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


def c3d_summary(path, *, threshold_N=None, body_mass_kg=None):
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

    Returns
    -------
    dict
        Keys ``file, kind, processor, point_rate_hz, analog_rate_hz, n_frames,
        first_frame, start_time_s, n_points, n_analog_channels, declared_plate_types,
        manufacturer, subjects, markers, model_outputs, model_output_units, body_mass_kg,
        analog_channels, force_plates,
        walking_direction, detected_events, events, warnings``.  The file is read as
        ezc3d 1.7.2 reads it (``read_c3d(strict=False)``): ``warnings`` lists each odd
        parameter, what was found and what was assumed.
        Each plate has ``detected_events`` (``heel_strikes_s``, ``toe_offs_s``, or
        ``error``, or None without a body weight); the top-level ``detected_events``
        says how they were found.  ``events`` are the file's own events.
    """
    trial = read_c3d(path, strict=False)
    t0 = float(trial.analog_time_s[0]) if trial.analog_time_s.size else 0.0
    return _summary(trial, _plate_summaries(trial, t0, threshold_N=threshold_N, body_mass_kg=body_mass_kg))


def _plate_summaries(trial, t0, *, threshold_N, body_mass_kg):
    """(detection info, one dict per plate): offset, contacts and detected events of each plate."""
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
    detection, detected = _detected_events(trial, corrected, body_mass_kg=body_mass_kg)
    plates = []
    for plate in corrected:
        rate = plate.sampling_rate_hz
        contacts = detect_contacts(plate.vertical_force_N, sampling_rate_hz=rate, threshold_N=threshold_N)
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
    return detection, plates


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
        "events": [{"context": c, "label": lab, "time_s": round(t, 4)} for c, lab, t in trial.events],
        "warnings": list(trial.warnings),
    }


def _print_text(summary):
    print(f"{summary['file']}: C3D ({summary['processor']}), {summary['n_frames']} frames from frame "
          f"{summary['first_frame']} ({summary['start_time_s']} s), points {summary['point_rate_hz']} Hz, "
          f"analogs {summary['analog_rate_hz']} Hz")
    print(f"  markers ({len(summary['markers'])}): {', '.join(summary['markers'])}")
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
    print(f"  events ({len(summary['events'])}): "
          + ", ".join(f"{e['context']}:{e['label']} {e['time_s']} s" for e in summary["events"]))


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


def run(args):
    """Print the summary of ``args.file``; return the exit code."""
    path = Path(args.file)
    if path.suffix.lower() == ".c3d":
        try:
            summary = c3d_summary(path, threshold_N=args.threshold_n, body_mass_kg=args.body_mass_kg)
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
