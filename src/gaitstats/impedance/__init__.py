"""Impedance control of the prosthesis: the published controller and fits of it to data.

:mod:`~gaitstats.impedance.published` evaluates the dissertation's coefficient tables
(K(t), D(t), theta_ref(t) of chapters 3 and 4).
Submodules are imported explicitly; importing this package loads none of them.
"""

__all__ = []
