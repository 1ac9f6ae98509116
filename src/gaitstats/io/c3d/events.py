"""Events of a C3D file: the EVENT group and the header's event block, on the capture clock.

Every event is kept as the file has it, ``(context, label, time_s)``; header-block events
(the 18 four-character labels and times of the C3D header, as ezc3d 1.7.2 exposes them in
``c3d["header"]["events"]``) get the context ``"Header"``.  Which of them are heel strikes
and toe-offs, of which side, is decided once, in
:func:`gaitstats.signals.file_events.classify_file_events` (header events count only when the
EVENT group holds none).
"""

from __future__ import annotations

import numpy as np

from gaitstats.io.c3d._params import _param, _strings

__all__ = []


def _events(params, layout):
    events = []
    used = int((_param(params, "EVENT", "USED") or [0])[0])
    if used:
        times = np.asarray(_param(params, "EVENT", "TIMES"), dtype=float).reshape(2, -1, order="A")
        contexts = _strings(params, "EVENT", "CONTEXTS") + [""] * used
        labels = _strings(params, "EVENT", "LABELS") + [""] * used
        for i in range(min(used, times.shape[1])):
            events.append((contexts[i], labels[i], float(times[0, i] * 60.0 + times[1, i])))
    events += [("Header", label, time) for label, time in layout.header_events]
    return tuple(sorted(events, key=lambda e: e[2]))


