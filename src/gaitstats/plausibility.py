"""Plausibility of measured quantities: unit, sign and plumbing mistakes, named.

A file that parses can still hold wrong numbers: a log in degrees where radians are
declared, a treadmill export in kN, a body mass in pounds, a torque with its sign
flipped, a sensor stuck at its ADC maximum.  The functions here compare a quantity with
a plausible band ``(low, high)`` (config ``plausibility``, docs/raw-data.md) and, when it
falls outside, return one line naming the source, the column, the value found, the band
and -- when the value fits the band after a known factor -- the likely cause.

Each check returns ``None`` when the data are plausible and the message otherwise; the
caller decides whether it stops the trial (:class:`gaitstats.errors.GaitDataError`) or
warns.  The bands come from Schwartz, Rozumalski & Trost (2008), *J Biomech* 41:1639-1650
(their individual extremes widened by their span, see the config schema); they are meant
to catch factors of 2.2 and more, not unusual gait.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from gaitstats.conventions import STANDARD_GRAVITY_M_S2

__all__ = [
    "ankle_stance_sign_problem",
    "body_problems",
    "cycle_count_warning",
    "dominant_sign_problem",
    "fit_scale",
    "flat_run_problem",
    "likely_cause",
    "longest_flat_run",
    "range_problem",
    "ratio_problem",
    "value_problem",
]

_DEG = 180.0 / math.pi
_G = STANDARD_GRAVITY_M_S2
_LB = 2.20462

#: Known mistakes per unit: (factor, what): observed = true value x factor.
_FACTORS: dict[str, tuple[tuple[float, str], ...]] = {
    "rad": ((_DEG, "in degrees, not radians (x57.3)"),),
    "rad/s": ((_DEG, "in deg/s, not rad/s (x57.3)"),),
    "N*m/kg": ((1000.0, "in N*mm, not N*m (x1000)"), (1 / _LB, "body mass in pounds, not kg (/2.2)")),
    "W/kg": ((1000.0, "in mW, or moments in N*mm (x1000)"), (1 / _LB, "body mass in pounds, not kg (/2.2)")),
    "N": ((1e-3, "in kN, not N (/1000)"), (1 / _G, "in kgf, not N (/9.81)"), (1000.0, "in mN (x1000)")),
    "BW": ((1e-3, "forces in kN, not N (/1000)"), (1 / _G, "forces in kgf, not N (/9.81)"),
           (1 / _LB, "mass_kg in pounds, not kg (/2.2)"), (1000.0, "forces in mN (x1000)")),
    "kg": ((_LB, "in pounds, not kg (x2.2)"), (1000.0, "in grams, not kg (x1000)")),
    "m": ((100.0, "in cm, not m (x100)"), (1000.0, "in mm, not m (x1000)")),
    "mm": ((0.1, "in cm, not mm (/10)"), (1e-3, "in m, not mm (/1000)"), (10.0, "in tenths of a mm (x10)")),
    "kg/m^2": ((_LB, "mass_kg in pounds, not kg (x2.2)"), (1 / 1e4, "height_m in cm, not m")),
}
#: Share of the samples at each end of a signal that is not judged, %: isolated spikes such as the
#: inverse-dynamics artefacts at the ends of a capture (a unit mistake moves every sample).
SPIKE_PCT = 0.5
#: Largest values of 8- to 16-bit converters: a sensor stuck there is clipping.
_ADC_MAXIMA = (255.0, 1023.0, 2047.0, 4095.0, 16383.0, 32767.0, 65535.0)


def _inside(low: float, high: float, band: Sequence[float]) -> bool:
    return band[0] <= low and high <= band[1]


def _fmt(value: float) -> str:
    return f"{value:.4g}"


def likely_cause(low: float, high: float, band: Sequence[float], *, unit: str) -> str:
    """Name the known mistake that explains values ``low .. high`` lying outside ``band``.

    Parameters
    ----------
    low, high : float
        Smallest and largest value found, in ``unit``.
    band : (float, float)
        The plausible band, in ``unit``.
    unit : str
        One of the units of the known patterns (``rad``, ``rad/s``, ``N*m/kg``, ``W/kg``,
        ``N``, ``BW``, ``kg``, ``m``, ``mm``, ``kg/m^2``) or any other (sign and ADC only).

    Returns
    -------
    str
        ``""`` when no known pattern fits; else the cause, e.g. ``"the values are in degrees,
        not radians (x57.3)"``.

    Examples
    --------
    >>> likely_cause(-17.0, 12.6, (-1.95, 1.70), unit="rad")
    'the values are in degrees, not radians (x57.3)'
    >>> likely_cause(-1.44, 0.19, (-0.5, 3.0), unit="N*m/kg")
    'the sign is flipped (the negated values fit the band)'
    """
    if _inside(low, high, band):
        return ""
    if high in _ADC_MAXIMA and high > band[1]:
        return f"{_fmt(high)} is the maximum of an ADC (2^n - 1): the sensor clips or is stuck"
    if _inside(-high, -low, band):
        return "the sign is flipped (the negated values fit the band)"
    # a large factor shrinks any signal into a band around 0: the rescaled values must
    # still reach 5 % of the band's largest magnitude to count as a fit
    reach = 0.05 * max(abs(band[0]), abs(band[1]))
    for factor, what in _FACTORS.get(unit, ()):
        lo, hi = low / factor, high / factor
        if _inside(lo, hi, band) and max(abs(lo), abs(hi)) >= reach:
            return f"the values are {what}"
    return ""


def _message(source, what, found, band, unit, setting, cause) -> str:
    why = f"Likely cause: {cause}." if cause else "Check the unit and sign of the column (or the band if the value is real)."
    unit = f" {unit}" if unit else ""
    return (f"{source}: {what}: {found} is outside the plausible band [{_fmt(band[0])}, {_fmt(band[1])}]{unit} "
            f"(config plausibility.{setting}). {why}")


def range_problem(values, *, band: Sequence[float], column: str, unit: str, source: str, setting: str,
                  time_s=None) -> str | None:
    """Check that every finite value of a signal lies in ``band``.

    Parameters
    ----------
    values : array_like, shape (n,)
        The signal, in ``unit`` (NaN samples are ignored).
    band : (float, float)
        Plausible band, in ``unit``.
    column, unit, source, setting : str
        Column name, unit, file (or trial) and the config key of the band, for the message.
    time_s : array_like, shape (n,), optional
        Sample times, s: the message says when the worst value occurs.

    Returns
    -------
    str or None
        None when the signal is inside the band; else one line with the low or high end
        (whichever is further out), the band and :func:`likely_cause`.  The ends are the
        :data:`SPIKE_PCT` and 100 - :data:`SPIKE_PCT` percentiles, so that a few spikes
        are not judged (a unit mistake moves every sample).

    Examples
    --------
    >>> range_problem([0.1, 0.2], band=(0, 1), column="x", unit="rad", source="f", setting="s") is None
    True
    """
    x = np.asarray(values, dtype=float)
    finite = np.isfinite(x)
    if not finite.any():
        return None
    low, high = (float(v) for v in np.percentile(x[finite], [SPIKE_PCT, 100 - SPIKE_PCT], method="nearest"))
    if _inside(low, high, band):
        return None
    use_high = (high - band[1]) >= (band[0] - low)
    worst = high if use_high else low
    found = f"{'max' if use_high else 'min'} {_fmt(worst)} {unit}"
    if time_s is not None:
        index = int(np.flatnonzero(finite & (x == worst))[0])
        found += f" at t = {float(np.asarray(time_s)[index]):.3f} s"
    found += f" (values {_fmt(low)} to {_fmt(high)}, {SPIKE_PCT:g}-{100 - SPIKE_PCT:g} percentiles)"
    return _message(source, f"column {column}", found, band, unit, setting, likely_cause(low, high, band, unit=unit))


def value_problem(value: float, *, band: Sequence[float], field: str, unit: str, source: str,
                  setting: str, what: str | None = None) -> str | None:
    """Check one number (a body mass, a migration, a peak force) against its band; None when inside.

    ``what`` replaces ``"field <field>"`` in the message (e.g. for a quantity computed from a file).

    Examples
    --------
    >>> value_problem(145.5, band=(20, 140), field="mass_kg", unit="kg", source="s.yaml", setting="mass_kg")[:40]
    's.yaml: field mass_kg: 145.5 kg is outsi'
    """
    value = float(value)
    if _inside(value, value, band):
        return None
    return _message(source, what or f"field {field}", f"{_fmt(value)} {unit}", band, unit, setting,
                    likely_cause(value, value, band, unit=unit))


def ratio_problem(ratio: float, *, band: Sequence[float], what: str, source: str, setting: str,
                  causes: Sequence[tuple[float, str]] = ()) -> str | None:
    """Check a ratio of two sources that should be near 1 (a cross-check).

    Parameters
    ----------
    ratio : float
        The ratio found (dimensionless).
    band : (float, float)
        Accepted band.
    what : str
        What the ratio is, for the message.
    causes : sequence of (float, str)
        Known mistakes as (ratio they give, what): the one nearest to ``ratio`` in log
        scale, within a factor 1.25, is named; ``-1`` means a flipped sign.

    Returns
    -------
    str or None

    Examples
    --------
    >>> ratio_problem(0.102, band=(0.5, 2), what="r", source="f", setting="s",
    ...               causes=[(1 / 9.81, "kgf")]).endswith("Likely cause: kgf.")
    True
    """
    ratio = float(ratio)
    if not math.isfinite(ratio):
        return f"{source}: {what} cannot be computed (found {ratio}); expected [{_fmt(band[0])}, {_fmt(band[1])}]."
    if band[0] <= ratio <= band[1]:
        return None
    cause = ""
    best = math.log(1.25)
    for expected, name in causes:
        if expected * ratio <= 0:
            continue
        distance = abs(math.log(ratio / expected))
        if distance < best:
            best, cause = distance, name
    return _message(source, what, _fmt(ratio), band, "", setting, cause)


def longest_flat_run(values) -> tuple[int, int, float]:
    """The longest run of one repeated value in a signal.

    Parameters
    ----------
    values : array_like, shape (n,)

    Returns
    -------
    start, length, value : int, int, float
        First sample (0-based) and length of the run, and the repeated value
        (``(0, 0, nan)`` for an empty signal). NaN never forms a run.

    Examples
    --------
    >>> longest_flat_run([1.0, 2.0, 2.0, 2.0, 3.0, 3.0])
    (1, 3, 2.0)
    """
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return 0, 0, float("nan")
    same = np.concatenate([[False], x[1:] == x[:-1]])
    best_start, best_len, start = 0, 1, 0
    for i in range(1, x.size + 1):
        if i == x.size or not same[i]:
            if i - start > best_len:
                best_start, best_len = start, i - start
            start = i
    return best_start, best_len, float(x[best_start])


def flat_run_problem(values, *, sampling_rate_hz: float, max_s: float, column: str, unit: str,
                     source: str, time_s=None) -> str | None:
    """Refuse a signal that repeats one value for longer than ``max_s`` (stuck, clipped or unplugged).

    Parameters
    ----------
    values : array_like, shape (n,)
        A measured signal (angle, torque, force), in ``unit``.
    sampling_rate_hz : float
        Its sampling rate, Hz.
    max_s : float
        Longest accepted run, s (config ``plausibility.flat_run_max_s``).
    column, unit, source : str
        For the message.
    time_s : array_like, shape (n,), optional
        Sample times, s, to say where the run starts.

    Returns
    -------
    str or None

    Examples
    --------
    >>> msg = flat_run_problem([0.0] * 500 + [1.0, 2.0], sampling_rate_hz=90, max_s=5, column="strap_top_N",
    ...                        unit="N", source="b.csv")
    >>> msg.split(": ", 1)[1][:60]
    'column strap_top_N: 0 N for 500 consecutive samples (5.56 s)'
    """
    start, length, value = longest_flat_run(values)
    if length / float(sampling_rate_hz) <= max_s:
        return None
    where = f" from t = {float(np.asarray(time_s)[start]):.3f} s" if time_s is not None else f" from sample {start}"
    if value == 0:
        what = "zero: the sensor is unplugged or the channel dead"
    elif abs(value) in _ADC_MAXIMA:
        what = f"{_fmt(value)} is the maximum of an ADC (2^n - 1): the sensor clips or is stuck"
    else:
        what = "the sensor is stuck or clips at a constant"
    return (f"{source}: column {column}: {_fmt(value)} {unit} for {length} consecutive samples "
            f"({length / float(sampling_rate_hz):.2f} s){where}; expected a signal that changes "
            f"(at most {_fmt(max_s)} s of one value, config plausibility.flat_run_max_s). Likely cause: {what}.")


def fit_scale(x, y) -> tuple[float, float, float]:
    """Least-squares ``y = bias + scale x`` over the samples where both are finite.

    Returns
    -------
    scale, bias, r_squared : float
        NaN when fewer than 3 samples or ``x`` is constant.

    Examples
    --------
    >>> [round(v, 6) for v in fit_scale([0, 1, 2, 3], [1, -1, -3, -5])]
    [-2.0, 1.0, 1.0]
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3 or np.ptp(x[ok]) == 0:
        return float("nan"), float("nan"), float("nan")
    x, y = x[ok], y[ok]
    xc, yc = x - x.mean(), y - y.mean()
    scale = float(xc @ yc / (xc @ xc))
    bias = float(y.mean() - scale * x.mean())
    ss = float(yc @ yc)
    r2 = 1.0 - float(((yc - scale * xc) ** 2).sum()) / ss if ss > 0 else float("nan")
    return scale, bias, r2


def dominant_sign_problem(values, *, column: str, unit: str, source: str, positive: str, negative: str,
                          reference: str, min_peak: float = 0.0) -> str | None:
    """Refuse a signal whose largest excursion has the wrong sign (a flipped sign convention).

    In walking the ankle's plantarflexor moment is the large one (Schwartz 2008: peak
    +1.19 +- 0.25 N*m/kg against a dorsiflexor moment above -0.33): a signal whose negative
    extreme exceeds its positive one has its sign flipped.

    ``min_peak`` (same unit): below this largest magnitude the signal has no loaded stance
    to judge (a foot that never stepped on a plate), and None is returned.  The extremes are
    the :data:`SPIKE_PCT` percentiles, as in :func:`range_problem`.

    Returns
    -------
    str or None
        None when the high end is at least as large as minus the low end.

    Examples
    --------
    >>> dominant_sign_problem([-1.44, 0.19], column="ankle_moment_Nm", unit="N*m/kg", source="f",
    ...                       positive="plantarflexor", negative="dorsiflexor", reference="r") is None
    False
    """
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return None
    low, high = (float(v) for v in np.percentile(x, [SPIKE_PCT, 100 - SPIKE_PCT], method="nearest"))
    if high >= -low or max(high, -low) < min_peak:
        return None
    return (f"{source}: column {column}: the largest {negative} value ({_fmt(low)} {unit}) exceeds the "
            f"largest {positive} value ({_fmt(high)} {unit}); expected the {positive} extreme to dominate "
            f"({reference}). Likely cause: the sign is flipped (the sign conventions are in docs/raw-data.md).")


def _stance_windows(phase, state):
    """Stance fraction of each sample (phase / the phase of toe-off), or None when it cannot be told.

    Toe-off is the controller's entry into swing (state 0, docs/raw-data.md §3.3), its phase the
    median over the strides; the phase is the controller's gait phase, 0 at heel strike.
    """
    phase = np.asarray(phase, dtype=float)
    state = np.asarray(state)
    swing_starts = np.flatnonzero((state[1:] == 0) & (state[:-1] != 0)) + 1
    if swing_starts.size < 2:
        return None
    toe_off = float(np.median(phase[swing_starts]))
    if not 0.2 < toe_off < 0.95:
        return None
    return np.where(state != 0, phase / toe_off, np.nan)


def ankle_stance_sign_problem(time_s, phase, state, angle_rad, velocity_rad_s, moment_Nm, *, mass_kg: float,
                              min_rise_rad: float, min_push_off_W_per_kg: float, source: str,
                              moment_column: str = "ankle_torque_Nm") -> str | None:
    """Refuse an ankle angle whose sign is flipped, judged from the gait phase alone (no second angle needed).

    In walking, dorsiflexion grows through mid-stance (the tibia rolls over the foot) and the
    ankle plantarflexes under its plantarflexor moment at push-off, generating power
    (Perry & Burnfield 2010, ch. 4; Winter 1991).  With the controller's phase and state:

    * rise: mean angle at 60-80 % of stance minus that at 10-25 % of stance (the loading response
      is over): positive, 13 to 16 deg in Schwartz et al. 2008 at every speed group;
    * push-off power: mean of ``-moment x velocity`` per kg (:func:`gaitstats.conventions.joint_power_W`)
      over the last 25 % of stance: positive (generation).

    An angle logged with its sign flipped, and its velocity with it (an encoder mounted the other
    way), turns both negative; only when both are wrong, each by more than its floor, is the
    trial refused, so neither an unusual angle curve nor a small push-off alone raises an alarm.
    (An angle flipped without its velocity is caught by the velocity / d(angle)/dt check; a flipped
    torque by :func:`dominant_sign_problem`.)

    Parameters
    ----------
    time_s, phase, state, angle_rad, velocity_rad_s, moment_Nm : array_like, shape (n,)
        Controller clock (s), gait phase (0-1), finite-state-machine state (0 = swing), ankle angle
        (rad, dorsiflexion +), its velocity (rad/s) and the internal ankle moment (N*m, plantarflexor +).
    mass_kg : float
        Body mass, kg.
    min_rise_rad, min_push_off_W_per_kg : float
        Floors of the two pieces of evidence (config ``plausibility.ankle_stance``).
    source, moment_column : str
        For the message.

    Returns
    -------
    str or None
        None when the sign is right or cannot be judged (fewer than two toe-offs, no phase).
    """
    stance = _stance_windows(phase, state)
    if stance is None:
        return None
    angle = np.asarray(angle_rad, dtype=float)
    power = -np.asarray(moment_Nm, dtype=float) * np.asarray(velocity_rad_s, dtype=float) / float(mass_kg)
    early, late, push = ((stance >= 0.10) & (stance <= 0.25), (stance >= 0.60) & (stance <= 0.80),
                         (stance >= 0.75) & (stance <= 1.0))
    if not (early.any() and late.any() and push.any()):
        return None
    rise = float(np.nanmean(angle[late]) - np.nanmean(angle[early]))
    push_off = float(np.nanmean(power[push]))
    if not (rise < -min_rise_rad and push_off < -min_push_off_W_per_kg):
        return None
    return (f"{source}: columns ankle_angle_rad and ankle_velocity_rad_s: through mid-stance (10-25 % to 60-80 % of "
            f"stance, by the controller's phase) the angle changes by {np.degrees(rise):+.1f} deg, and in push-off "
            f"(the last 25 % of stance) the ankle power (-{moment_column} x ankle_velocity_rad_s / mass_kg) averages "
            f"{push_off:+.2f} W/kg; expected dorsiflexion (+) to grow through mid-stance and push-off to generate power "
            "(plantarflexion under the plantarflexor moment). Likely cause: the sign of ankle_angle_rad and "
            "ankle_velocity_rad_s is flipped (the encoder is mounted the other way); negate both, e.g. controller_log."
            "scale: {ankle_angle_rad: -1, ankle_velocity_rad_s: -1, ankle_ref_angle_rad: -1}.")


def body_problems(mass_kg: float, height_m: float, *, mass_band, height_band, bmi_band, source: str) -> list[str]:
    """Body mass, height and body-mass index against their bands (a mass in pounds, a height in cm).

    Returns
    -------
    list of str
        One line per implausible field (empty when all fit).

    Examples
    --------
    >>> body_problems(66.0, 1.64, mass_band=(20, 250), height_band=(1, 2.3), bmi_band=(16, 40), source="s")
    []
    >>> "pounds" in body_problems(145.5, 1.64, mass_band=(20, 250), height_band=(1, 2.3), bmi_band=(16, 40),
    ...                           source="s")[0]
    True
    """
    out = [p for p in (
        value_problem(mass_kg, band=mass_band, field="mass_kg", unit="kg", source=source, setting="mass_kg"),
        value_problem(height_m, band=height_band, field="height_m", unit="m", source=source, setting="height_m"),
    ) if p]
    if out:
        return out
    bmi = mass_kg / height_m**2
    problem = value_problem(bmi, band=bmi_band, field="mass_kg / height_m^2 (BMI)", unit="kg/m^2", source=source,
                            setting="bmi_kg_per_m2")
    return [problem] if problem else []


def cycle_count_warning(found: int, expected: int | None, *, tolerance: int, source: str) -> str | None:
    """Compare the cycles found with the count the operator wrote down (``n_cycles_expected``).

    Examples
    --------
    >>> cycle_count_warning(30, 30, tolerance=2, source="t") is None
    True
    >>> cycle_count_warning(15, 30, tolerance=2, source="t")
    't: 15 gait cycles found, but measurements.n_cycles_expected is 30 (accepted: 28 to 32, config plausibility.n_cycles_tolerance); check the events and the manifest.'
    """
    if expected is None or abs(int(found) - int(expected)) <= tolerance:
        return None
    return (f"{source}: {found} gait cycles found, but measurements.n_cycles_expected is {expected} (accepted: "
            f"{int(expected) - tolerance} to {int(expected) + tolerance}, config plausibility.n_cycles_tolerance); "
            "check the events and the manifest.")
