"""Orchestration: what the Snakemake jobs do, and nothing a scientist needs to read first.

:mod:`~gaitstats.workflow.steps` (one function per step: read config, call one science
function, label the result), :mod:`~gaitstats.workflow.jobs` (steps grouped into one job
per subject and one per study, and the files each job writes),
:mod:`~gaitstats.workflow.products` (deterministic table and JSON writing),
:mod:`~gaitstats.workflow.provenance` (methods text, software versions, checksums),
:mod:`~gaitstats.workflow.checks` (the checks of a trial's files and signals, and their reader),
:mod:`~gaitstats.workflow.figures` (one figure module rendered to PDF, PNG and CSV) and
:mod:`~gaitstats.workflow.joblog` (one log per job).

The science modules (``io``, ``signals``, ``metrics``, ``nonlinear``, ``stats``,
``impedance``, ``figures``) never import this package.
"""

__all__ = []
