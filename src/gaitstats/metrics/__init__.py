"""Outcome metrics computed from read, SI-unit signals.

One module per family of metrics, each a set of pure functions on arrays and
tables: :mod:`gaitstats.metrics.brace` for the knee-brace study (peak strap
forces, normalised forces and normalised migration, thesis §5.4.2).
Submodules are imported explicitly (``from gaitstats.metrics.brace import
brace_metrics_table``); importing this package loads none of them.
"""

__all__ = []
