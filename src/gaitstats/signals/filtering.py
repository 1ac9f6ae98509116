"""Zero-lag low-pass filtering and filling of short gaps.

Config ``filter.<signal>.cutoff_hz`` and ``order`` describe ONE pass of the Butterworth
filter; :func:`butterworth_lowpass` runs it forward and backward (no phase lag), so the
applied filter has twice that order and a gain of 0.5 (-6 dB) at ``cutoff_hz``.
"""

from __future__ import annotations

import numbers
import warnings

import numpy as np

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.signals.gaps import nan_runs

__all__ = ["FILTER_KINDS", "butterworth_lowpass", "butterworth_lowpass_with_gaps", "fill_short_gaps", "filter_kind", "sosfiltfilt_padlen"]

#: The signal kinds with a cut-off of their own (config ``filter.<kind>``).
FILTER_KINDS = ("kinematics", "kinetics", "grf", "brace_force")


def filter_kind(column: str) -> str | None:
    """Return which cut-off of config ``filter`` a signal column gets, or None for none.

    Joint angles and velocities are ``kinematics``, joint moments (and a joint power read
    from a file, e.g. a C3D model output) ``kinetics``, per-foot
    forces (``left_*_N``, ``right_*_N``) ``grf`` and strap forces ``brace_force``
    (thesis ch. 4: 20 Hz; ch. 5: 10 Hz).  Controller parameters (stiffness, damping,
    reference angle), phase, state and sensor columns are exact values: not filtered.

    Examples
    --------
    >>> [filter_kind(c) for c in ("ankle_angle_rad", "knee_moment_Nm", "ankle_ref_angle_rad", "phase")]
    ['kinematics', 'kinetics', None, None]
    """
    if column.endswith(("_angle_rad", "_velocity_rad_s")) and "ref_angle" not in column:
        return "kinematics"
    if column.endswith(("_moment_Nm", "_power_W")):
        return "kinetics"
    if column.endswith("_N") and column.startswith(("left_", "right_")):
        return "grf"
    if column.startswith("strap_"):
        return "brace_force"
    return None


def sosfiltfilt_padlen(sos: np.ndarray) -> int:
    """Return the default edge padding of :func:`scipy.signal.sosfiltfilt`, samples.

    Parameters
    ----------
    sos : ndarray, shape (n_sections, 6)
        Second-order sections.

    Returns
    -------
    int
        ``3 * (2 * n_sections + 1 - trailing zeros)``, as scipy computes it; a signal must
        be longer than this to be filtered.
    """
    sos = np.atleast_2d(sos)
    zeros = min(int((sos[:, 2] == 0).sum()), int((sos[:, 5] == 0).sum()))
    return 3 * (2 * len(sos) + 1 - zeros)


def butterworth_lowpass(x, *, sampling_rate_hz: float, cutoff_hz: float, order: int = 2,
                        name: str = "signal"):
    """Low-pass filter with a zero-lag (forward-backward) Butterworth filter.

    Parameters
    ----------
    x : array_like, shape (n,) or (n, k)
        Uniformly sampled signal(s), any unit; filtered along axis 0.
    sampling_rate_hz : float
        Sampling rate, Hz.
    cutoff_hz : float
        -3 dB frequency of ONE pass, Hz (config ``filter.<signal>.cutoff_hz``); must lie
        strictly between 0 and the Nyquist frequency.
    order : int, optional
        Order of one pass (config ``filter.<signal>.order``).
    name : str, optional
        What is filtered (file, trial, column), used in error messages.

    Returns
    -------
    ndarray, same shape as ``x``
        The filtered signal, same unit.

    Raises
    ------
    GaitDataError
        ``cutoff_hz`` not in (0, Nyquist); a signal with no more samples than the edge
        padding of ``sosfiltfilt`` (9 samples for order 2, see :func:`sosfiltfilt_padlen`); NaN or infinite values (fill gaps first
        with :func:`fill_short_gaps`).
    TypeError
        ``order`` is not a positive integer.

    Notes
    -----
    ``scipy.signal.butter(order, cutoff_hz, fs=sampling_rate_hz, output="sos")`` is applied
    with ``scipy.signal.sosfiltfilt`` (odd-extension padding at both ends).  The forward
    and the backward pass each attenuate by ``1/sqrt(2)`` at ``cutoff_hz``, so the result
    has gain 0.5 (-6 dB) there, zero phase, and the roll-off of a filter of order
    ``2 * order``.  To get -3 dB at a frequency ``f`` after the double pass, a 2nd-order
    filter needs ``cutoff_hz = f / 0.802`` (Winter 2009, *Biomechanics and Motor Control of
    Human Movement*, 4th ed., ch. 3).

    Examples
    --------
    >>> t = np.arange(0.0, 2.0, 1e-3)
    >>> y = butterworth_lowpass(np.sin(2 * np.pi * 2 * t), sampling_rate_hz=1000.0,
    ...                         cutoff_hz=20.0)
    >>> bool(np.allclose(y[200:-200], np.sin(2 * np.pi * 2 * t)[200:-200], atol=1e-3))
    True
    """
    if isinstance(order, bool) or not isinstance(order, numbers.Integral) or order < 1:
        raise TypeError(f"order must be a positive integer; got {order!r}")
    nyquist = 0.5 * float(sampling_rate_hz)
    if not 0.0 < float(cutoff_hz) < nyquist:
        raise GaitDataError(
            f"{name}: cut-off {cutoff_hz} Hz is not between 0 and the Nyquist frequency "
            f"{nyquist:g} Hz (sampling rate {sampling_rate_hz:g} Hz). Lower "
            "filter.<signal>.cutoff_hz in config/config.yaml."
        )
    x = np.asarray(x, dtype=float)
    from scipy import signal   # here, not at import: study jobs use filter_kind only (~0.3 s)

    sos = signal.butter(order, cutoff_hz, fs=sampling_rate_hz, output="sos")
    padlen = sosfiltfilt_padlen(sos)
    if x.shape[0] <= padlen:
        raise GaitDataError(
            f"{name}: {x.shape[0]} samples are too short for a zero-lag order-{order} filter; "
            f"more than {padlen} are needed (edge padding)."
        )
    if not np.isfinite(x).all():
        bad = np.flatnonzero(~np.isfinite(x).reshape(x.shape[0], -1).all(axis=1))
        raise GaitDataError(
            f"{name}: {bad.size} sample(s) are NaN or infinite (first at sample {bad[0]}). "
            "The filter needs a complete signal; fill short gaps with "
            "gaitstats.signals.filtering.fill_short_gaps first."
        )
    return signal.sosfiltfilt(sos, x, axis=0)


def fill_short_gaps(x, *, sampling_rate_hz: float, max_gap_s: float, method: str = "linear",
                    name: str = "signal"):
    """Interpolate runs of NaN no longer than ``max_gap_s``.

    Parameters
    ----------
    x : array_like, shape (n,) or (n, k)
        Uniformly sampled signal(s) with NaN marking missing samples; columns are filled
        independently.
    sampling_rate_hz : float
        Sampling rate, Hz.
    max_gap_s : float
        Longest run of missing samples that is filled, s (a run of m samples lasts
        ``m / sampling_rate_hz``).
    method : {"linear", "cubic"}, optional
        Linear interpolation between the samples either side, or a cubic spline through
        all valid samples of the column.
    name : str, optional
        What is filled (file, trial, column), used in messages.

    Returns
    -------
    ndarray, same shape as ``x``
        A copy with the short gaps filled.

    Raises
    ------
    GaitDataError
        A gap longer than ``max_gap_s``, or a gap at the start or end of the signal (it
        cannot be interpolated); the message names the sample range.

    Warns
    -----
    GaitDataWarning
        Naming each filled gap (sample range and duration).
    """
    if method not in ("linear", "cubic"):
        raise ValueError(f"method must be 'linear' or 'cubic'; got {method!r}")
    x = np.array(x, dtype=float)
    columns = x.reshape(x.shape[0], -1)
    max_samples = float(max_gap_s) * float(sampling_rate_hz)
    filled = []
    for j in range(columns.shape[1]):
        column = columns[:, j]
        runs = nan_runs(column)
        if not runs:
            continue
        where = f"{name} column {j}" if columns.shape[1] > 1 else name
        for first, length in runs:
            last = first + length - 1
            if first == 0 or last == column.size - 1:
                raise GaitDataError(
                    f"{where}: samples {first}-{last} are missing at the "
                    f"{'start' if first == 0 else 'end'} of the signal; they cannot be "
                    "interpolated. Trim the trial to the recorded part."
                )
            if length > max_samples + 1e-9:
                raise GaitDataError(
                    f"{where}: gap of samples {first}-{last} ({length / sampling_rate_hz:.4g} s) "
                    f"is longer than max_gap_s = {max_gap_s:g} s; it is not filled. Exclude "
                    "that part of the trial or re-process the recording."
                )
        valid = np.flatnonzero(~np.isnan(column))
        gaps = np.flatnonzero(np.isnan(column))
        if method == "linear":
            column[gaps] = np.interp(gaps, valid, column[valid])
        else:
            from scipy.interpolate import CubicSpline

            column[gaps] = CubicSpline(valid, column[valid])(gaps)
        filled.extend(f"{where} samples {a}-{a + m - 1} ({m / sampling_rate_hz:.4g} s)"
                      for a, m in runs)
    if filled:
        warnings.warn(f"filled {len(filled)} gap(s) by {method} interpolation: "
                      + "; ".join(filled), GaitDataWarning, stacklevel=2)
    return columns.reshape(x.shape)


def butterworth_lowpass_with_gaps(x, *, sampling_rate_hz: float, cutoff_hz: float, order: int = 2,
                                  max_gap_s: float, name: str = "signal") -> tuple[np.ndarray, list[str]]:
    """Zero-lag low-pass filter a signal with missing samples (NaN), as Nexus model outputs have.

    Gaps up to ``max_gap_s`` are filled by linear interpolation and filtered through.  A
    longer gap, and a missing stretch at either end, is bridged linearly (nearest value at
    an end) only so the filter can run, and is NaN again in the result: it stays
    missing, and the cycles it touches lose that signal.

    Parameters
    ----------
    x : array_like, shape (n,)
        Uniformly sampled signal, NaN where missing.
    sampling_rate_hz, cutoff_hz, order
        As :func:`butterworth_lowpass`.
    max_gap_s : float
        Longest gap filled, s (config ``filter.max_gap_s``).
    name : str
        File and column for the notes.

    Returns
    -------
    filtered : ndarray, shape (n,)
        NaN on the gaps left missing.
    notes : list of str
        One line per gap: filled, or left missing.

    Examples
    --------
    >>> x = np.sin(np.linspace(0, 6, 200)); x[50:52] = np.nan; x[120:160] = np.nan
    >>> y, notes = butterworth_lowpass_with_gaps(x, sampling_rate_hz=100, cutoff_hz=10, max_gap_s=0.05)
    >>> bool(np.isfinite(y[50:52]).all()), bool(np.isnan(y[120:160]).all()), len(notes)
    (True, True, 2)
    """
    x = np.asarray(x, dtype=float).copy()
    runs = nan_runs(x)
    if not runs:
        return butterworth_lowpass(x, sampling_rate_hz=sampling_rate_hz, cutoff_hz=cutoff_hz, order=order,
                                   name=name), []
    valid = np.flatnonzero(np.isfinite(x))
    if valid.size < 2:
        raise GaitDataError(f"{name}: fewer than 2 samples with a value; expected a recorded signal.")
    missing = np.zeros(x.size, dtype=bool)
    notes = []
    for first, length in runs:
        seconds = length / sampling_rate_hz
        edge = first == 0 or first + length == x.size
        if edge or seconds > max_gap_s + 1e-12:
            missing[first:first + length] = True
            where = (" at the start of the signal" if first == 0 else " at the end of the signal") if edge \
                else f", longer than filter.max_gap_s {max_gap_s:g} s"
            notes.append(f"{name}: samples {first}-{first + length - 1} ({seconds:.3g} s) missing{where}; left "
                         "missing (the cycles it touches lose this signal)")
        else:
            notes.append(f"{name}: samples {first}-{first + length - 1} ({seconds:.3g} s) missing; filled by linear "
                         "interpolation")
    gaps = np.flatnonzero(np.isnan(x))
    x[gaps] = np.interp(gaps, valid, x[valid])
    y = butterworth_lowpass(x, sampling_rate_hz=sampling_rate_hz, cutoff_hz=cutoff_hz, order=order, name=name)
    y[missing] = np.nan
    return y, notes
