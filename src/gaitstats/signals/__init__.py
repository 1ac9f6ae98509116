"""Signal processing of read, SI-unit trials: the steps between a reader and a metric.

:mod:`~gaitstats.signals.filtering` (zero-lag Butterworth), :mod:`~gaitstats.signals.gaps`
(runs of missing samples), :mod:`~gaitstats.signals.alignment` (controller clock to capture
clock), :mod:`~gaitstats.signals.contacts` (foot contacts from belt or plate loads),
:mod:`~gaitstats.signals.events` (heel strike and toe-off rules),
:mod:`~gaitstats.signals.file_events` (the events stored in a capture file),
:mod:`~gaitstats.signals.cycles` (cycles normalised to 0-100 %) and
:mod:`~gaitstats.signals.kinematics` (joint angles from markers).
Submodules are imported explicitly; importing this package loads none of them.
"""

__all__ = []
