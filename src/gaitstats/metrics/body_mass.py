"""Body mass from the force plates, for a recording whose subject was not weighed.

Two ways, in order of preference (:func:`body_mass_from_plates`):

``quiet standing``
    While the subject stands still with both feet on the plates, the total vertical force
    is body weight (no vertical acceleration of the centre of mass).  A quiet standing
    period is at least ``min_quiet_s`` of 0.1-s windows whose mean total force stays within
    ``quiet_band_fraction`` of its median.  Mass = mean force over the period / g;
    uncertainty = standard deviation of the window means (postural sway) / g.
``whole gait cycles``
    Over a whole gait cycle of steady walking the vertical velocity of the centre of mass
    is the same at its start and end, so the vertical impulse of the ground reaction force
    balances that of the weight (impulse-momentum): the mean total vertical force over the
    cycle equals body weight.  This holds only for cycles during which
    the subject never leaves the plates (a treadmill, or plates covering every step): a
    cycle counts when the total force stays above ``off_plates_N`` from one heel strike to
    the next of the same foot.  Mass = mean of the per-cycle mean forces / g; uncertainty =
    standard error of that mean (SD of the per-cycle estimates / sqrt(n)) / g.

Neither holds for overground walking over a few plates (the feet leave them): the
estimate is then None, and the subject must be weighed (``mass_kg`` in subject.yaml).

Both assume the plates' own calibration: a plate error of x % gives x % in the mass.  The
uncertainty is therefore never below :data:`MIN_UNCERTAINTY_FRACTION` of the mass, the
difference found on a real recording: on ``treadmill_events.c3d`` (Vicon, dual-belt
treadmill) the whole-cycle estimate is 55.85 kg, 0.9 % above the 55.33 kg its Nexus session
stores (PROCESSING:Bodymass), while its statistical uncertainty is 0.03 kg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitstats.conventions import STANDARD_GRAVITY_M_S2

__all__ = ["MIN_UNCERTAINTY_FRACTION", "BodyMassEstimate", "body_mass_from_plates"]

#: Smallest uncertainty of an estimate, as a fraction of the mass (module notes).
MIN_UNCERTAINTY_FRACTION = 0.01
#: Window over which the total force is averaged when looking for quiet standing, s.
_WINDOW_S = 0.1


@dataclass(frozen=True)
class BodyMassEstimate:
    """A body mass estimated from the force plates.

    Attributes
    ----------
    mass_kg : float or None
        Estimated body mass, kg; None when the recording allows no estimate.
    uncertainty_kg : float or None
        Its uncertainty, kg: the sway (quiet standing) or the standard error of the per-cycle
        estimates (gait cycles), and at least :data:`MIN_UNCERTAINTY_FRACTION` of the mass.
    method : str
        ``"quiet standing"``, ``"whole gait cycles"`` or ``"none"``.
    detail : str
        What was used (the period, the number of cycles) or why no estimate was made.
    """

    mass_kg: float | None
    uncertainty_kg: float | None
    method: str
    detail: str


def _quiet_period(means: np.ndarray, *, n_min: int, band: float, min_total_N: float) -> tuple[int, int] | None:
    """The longest run of window means (start, stop) within ``band`` x its median, at least ``n_min`` long."""
    best = None
    n = means.size
    start = 0
    while start + n_min <= n:
        if not (np.isfinite(means[start]) and means[start] >= min_total_N):
            start += 1
            continue
        stop = start + 1
        while stop < n:
            run = means[start:stop + 1]
            level = np.median(run)
            if not (np.isfinite(means[stop]) and np.all(np.abs(run - level) <= band * level)):
                break
            stop += 1
        if stop - start >= n_min and (best is None or stop - start > best[1] - best[0]):
            best = (start, stop)
        start = stop if stop - start >= n_min else start + 1
    return best


def _uncertainty(weight_N: float, statistical_N: float) -> float:
    return max(statistical_N, MIN_UNCERTAINTY_FRACTION * weight_N) / STANDARD_GRAVITY_M_S2


def body_mass_from_plates(time_s, vertical_forces_N, *, heel_strikes_s=(), min_quiet_s: float = 1.0,
                          quiet_band_fraction: float = 0.02, min_total_N: float = 100.0,
                          off_plates_N: float = 20.0) -> BodyMassEstimate:
    """Estimate body mass from the plates: quiet standing, else whole gait cycles on the plates.

    Parameters
    ----------
    time_s : array_like, shape (n,)
        Sample times, s (constant rate).
    vertical_forces_N : sequence of array_like, each shape (n,)
        Vertical force of every plate / belt, offset removed, positive up, N.
    heel_strikes_s : sequence of array_like, optional
        Heel strikes of each foot (or of each belt), s, on the same clock: consecutive
        strikes of one sequence bound a gait cycle.
    min_quiet_s : float, optional
        Shortest quiet standing period, s.
    quiet_band_fraction : float, optional
        The 0.1-s means of a quiet period stay within this fraction of their median.
    min_total_N : float, optional
        A quiet period carries at least this total force, N (someone stands on the plates).
    off_plates_N : float, optional
        Total force below which the subject is off the plates, N.

    Returns
    -------
    BodyMassEstimate

    Examples
    --------
    >>> t = np.arange(0.0, 3.0, 0.001)
    >>> est = body_mass_from_plates(t, [np.full(t.size, 400.0), np.full(t.size, 300.0)])
    >>> est.method, round(est.mass_kg, 2)
    ('quiet standing', 71.38)
    """
    time = np.asarray(time_s, dtype=float)
    forces = [np.asarray(f, dtype=float) for f in vertical_forces_N]
    if not forces or time.size < 2:
        return BodyMassEstimate(None, None, "none", "no force plates")
    total = np.sum(forces, axis=0)
    rate = (time.size - 1) / (time[-1] - time[0])
    width = max(int(round(_WINDOW_S * rate)), 1)
    n_windows = total.size // width
    means = total[: n_windows * width].reshape(n_windows, width).mean(axis=1) if n_windows else np.array([])
    quiet = _quiet_period(means, n_min=max(int(np.ceil(min_quiet_s / _WINDOW_S)), 1), band=quiet_band_fraction,
                          min_total_N=min_total_N)
    if quiet is not None:
        a, b = quiet
        level = float(np.mean(total[a * width:b * width]))
        return BodyMassEstimate(level / STANDARD_GRAVITY_M_S2, _uncertainty(level, float(np.std(means[a:b]))),
                                "quiet standing",
                                f"mean total vertical force {level:.1f} N / g over {time[a * width]:.2f}-"
                                f"{time[min(b * width, time.size - 1)]:.2f} s, where it stays within "
                                f"{100 * quiet_band_fraction:g} %")
    per_cycle = []
    for strikes in heel_strikes_s:
        strikes = np.sort(np.asarray(strikes, dtype=float))
        for start, end in zip(strikes[:-1], strikes[1:]):
            inside = (time >= start) & (time < end)
            if inside.sum() > 1 and np.all(total[inside] > off_plates_N):
                per_cycle.append(float(np.mean(total[inside])))
    if len(per_cycle) >= 2:
        weight = float(np.mean(per_cycle))
        error = float(np.std(per_cycle, ddof=1) / np.sqrt(len(per_cycle)))
        return BodyMassEstimate(weight / STANDARD_GRAVITY_M_S2, _uncertainty(weight, error), "whole gait cycles",
                                f"mean total vertical force {weight:.1f} N / g over {len(per_cycle)} whole gait "
                                f"cycles on the plates (SD {np.std(per_cycle, ddof=1):.1f} N between cycles)")
    off = float(np.mean(total < off_plates_N))
    return BodyMassEstimate(None, None, "none",
                            f"no quiet standing of {min_quiet_s:g} s on the plates and fewer than 2 whole gait "
                            f"cycles on them (the total vertical force is below {off_plates_N:g} N for "
                            f"{100 * off:.0f} % of the recording: the feet leave the plates)")
