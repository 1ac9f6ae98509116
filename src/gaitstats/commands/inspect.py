"""``gaitstats inspect FILE``: say what a raw file holds.

For a C3D file: rates, frames, first frame, markers, analog channels, force plates
(type, corners, vertical axis, peak vertical force and the contacts found after
removing each plate's unloaded offset) and the file's own events.  Other files
go to :func:`gaitstats.layout.inspect_table` when that exists.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from gaitstats.errors import GaitDataError

__all__ = ["HELP", "NAME", "add_arguments", "c3d_summary", "run"]

NAME = "inspect"
HELP = "Show what a raw file holds (C3D: rates, markers, analogs, force plates, contacts, events)."

_AXES = "xyz"


def add_arguments(parser):
    """Add the ``inspect`` arguments to ``parser``."""
    parser.add_argument("file", type=Path, help="the file to inspect (.c3d, or a table the layout knows)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")
    parser.add_argument("--threshold-n", type=float, default=None,
                        help="contact threshold, N (default: gaitstats.contacts default)")


def c3d_summary(path, *, threshold_N=None):
    """Return a JSON-ready summary of a C3D file.

    Parameters
    ----------
    path : str or Path
        The C3D file.
    threshold_N : float, optional
        Contact threshold, N; default that of :func:`gaitstats.contacts.detect_contacts`.

    Returns
    -------
    dict
        Keys ``file, kind, processor, point_rate_hz, analog_rate_hz, n_frames,
        first_frame, start_time_s, manufacturer, subjects, markers, model_outputs,
        analog_channels, force_plates, walking_direction, events``.
    """
    from gaitstats.contacts import detect_contacts
    from gaitstats.io.c3d import read_c3d, remove_plate_offset

    trial = read_c3d(path)
    t0 = float(trial.analog_time_s[0]) if trial.n_frames else 0.0
    plates = []
    for plate in trial.force_plates:
        corrected = remove_plate_offset(plate)
        rate = plate.sampling_rate_hz
        contacts = detect_contacts(corrected.vertical_force_N, sampling_rate_hz=rate, threshold_N=threshold_N)
        plates.append({
            "number": plate.number,
            "type": plate.type,
            "channels": list(plate.channel_labels),
            "corners_m": np.round(plate.corners_m, 4).tolist(),
            "vertical_axis": ("+" if plate.up_sign > 0 else "-") + _AXES[plate.vertical_axis],
            "sign_flipped": plate.sign_flipped,
            "peak_vertical_force_N": round(float(np.nanmax(corrected.vertical_force_N)), 1),
            "offset": {"method": corrected.offset.method,
                       "vertical_N": round(corrected.offset.vertical_N, 2),
                       "from_s": round(t0 + corrected.offset.start_index / rate, 4),
                       "to_s": round(t0 + corrected.offset.stop_index / rate, 4)},
            "contacts": [{"on_s": round(t0 + c.on_index / rate, 4), "off_s": round(t0 + c.off_index / rate, 4),
                          "cut_by_start": c.starts_at_edge, "cut_by_end": c.ends_at_edge} for c in contacts],
        })
    direction = None if trial.walking_direction is None else trial.walking_direction.tolist()
    return {
        "file": str(trial.path),
        "kind": "c3d",
        "processor": trial.processor,
        "point_rate_hz": trial.point_rate_hz,
        "analog_rate_hz": trial.analog_rate_hz,
        "n_frames": trial.n_frames,
        "first_frame": trial.first_frame,
        "start_time_s": round(float(trial.point_time_s[0]), 4) if trial.n_frames else None,
        "manufacturer": trial.manufacturer,
        "subjects": list(trial.subjects),
        "markers": list(trial.markers),
        "model_outputs": {kind: list(values) for kind, values in trial.model_outputs.items()},
        "analog_channels": [{"label": k, "unit": trial.analog_units[k]} for k in trial.analogs],
        "force_plates": plates,
        "walking_direction": {"vector": direction, "rule": trial.walking_direction_rule},
        "events": [{"context": c, "label": lab, "time_s": round(t, 4)} for c, lab, t in trial.events],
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
    for p in summary["force_plates"]:
        print(f"  plate {p['number']}: type {p['type']}, vertical {p['vertical_axis']}, peak "
              f"{p['peak_vertical_force_N']} N, offset {p['offset']['vertical_N']} N ({p['offset']['method']}), "
              f"{len(p['contacts'])} contacts: "
              + ", ".join(f"{c['on_s']}-{c['off_s']} s" for c in p["contacts"]))
    print(f"  walking direction: {summary['walking_direction']['vector']} ({summary['walking_direction']['rule']})")
    print(f"  events ({len(summary['events'])}): "
          + ", ".join(f"{e['context']}:{e['label']} {e['time_s']} s" for e in summary["events"]))


def run(args):
    """Print the summary of ``args.file``; return the exit code."""
    path = Path(args.file)
    if path.suffix.lower() == ".c3d":
        summary = c3d_summary(path, threshold_N=args.threshold_n)
        if args.json:
            print(json.dumps(summary, indent=2))
        else:
            _print_text(summary)
        return 0
    try:
        from gaitstats.layout import inspect_table
    except ImportError:
        inspect_table = None
    if inspect_table is None:
        raise GaitDataError(f"{path}: unknown file kind (expected a .c3d file or a table that "
                            "gaitstats.layout recognises).")
    result = inspect_table(path)
    if args.json:
        print(json.dumps(result, indent=2, default=str))
    else:
        print(result)
    return 0
