"""The walking body: gait timing, the joint angles of both legs, the toe-off dynamics and the feet's loads.

Nothing here records anything: :mod:`gaitstats.simulate.prosthesis` adds what the prosthesis does,
and :mod:`~gaitstats.simulate.controller_log`, :mod:`~gaitstats.simulate.treadmill` and
:mod:`~gaitstats.simulate.vicon` what the instruments record (sampled, offset, rounded, with noise).

1. **Timing.**  Stride times ``T_k`` vary around a speed-dependent mean (AR(1), 1.2 %).
   The prosthetic foot strikes at the start of each cycle ``k``; the other foot half a
   cycle later (plus a small asymmetry).  Toe-off of each foot is at a stance fraction
   that depends on speed (the template's foot off), slope and side, with small jitter.
2. **Joint angles** of the prosthetic side are the normative curves of
   ``gaitstats/data/gait_template.csv`` (Schwartz et al. 2008, interpolated in
   dimensionless speed, smoothly time-warped so the template's foot off lands on the
   trial's toe-off) plus smooth, periodic condition effects (slope, speed, scheme; see
   ``_ankle_effects_deg``) and smooth per-cycle variability.  Velocities are the exact
   derivative of the angle.  The other (intact) leg follows the template half a cycle later.
3. **Toe-off dynamics.**  The ankle's toe-off state (angle, velocity) of cycle ``k`` is
   ``limit + exp(lambda j) p_h + noise``, with ``h`` the half of the capture the cycle
   lies in (cycles ``0 .. n//2 - 1`` and ``n//2 .. n - 1``), ``j`` its index in that half
   and ``p_h`` a perturbation per half; a Gaussian bump around toe-off imposes it
   exactly, so ``d_j = |A_j - B_j|`` contracts by ``exp(lambda)`` per cycle (thesis
   section 3.3.4).  Cycles before the capture continue half A backwards (``j < 0``),
   cycles after it continue half B.
4. **Foot loads** (noise free): per foot, the template's stance vertical force, tapered to
   zero at the end, scaled so that it drops below 10 % of body weight exactly at the
   trial's toe-off; the anterior-posterior force likewise; the centre of pressure starts
   under the heel and rolls forward on the foot.
5. **Leg geometry**: a planar leg model gives knee, ankle, heel and toe positions from the
   joint angles and the subject's height.

Times are on the capture clock, s.  All randomness comes from the ``numpy.random.Generator``
passed in.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
import io

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline

from gaitstats.simulate.spec import Subject, TrialSpec

__all__ = ["G_M_S2", "TOE_OFF_FRACTION_BW", "template"]

G_M_S2 = 9.81
TOE_OFF_FRACTION_BW = 0.10

# Gait-cycle shape (assumptions of the simulator).
_STRIDE_TIME_BASE_S = 0.95  # nominal stride time = base + this / speed + per-height term, s
_STRIDE_TIME_PER_INVERSE_SPEED_M = 0.35  # m (times 1/speed gives s)
_STRIDE_TIME_PER_HEIGHT_S_PER_M = 0.1  # s per m of height above _REFERENCE_HEIGHT_M
_REFERENCE_HEIGHT_M = 1.7
_REFERENCE_SPEED_M_S = 0.62  # speed at which the speed effects on the ankle are zero
_TOE_OFF_PER_SLOPE_DEG = 0.002  # toe-off later upslope, stride fraction / deg
_PROSTHETIC_TOE_OFF_SHIFT = -0.035  # prosthetic toe-off against the template's foot off, stride fraction
_OTHER_TOE_OFF_SHIFT = 0.01  # other foot's toe-off against the template's foot off, stride fraction
_DISCRETE_VARIABILITY_SCALE = 2.5  # cycle-to-cycle variability of the discrete scheme against the others
_NOISE_TERMS = 3  # harmonics of the smooth per-cycle noise
_TOE_OFF_BUMP_WIDTH = 0.06  # SD of the Gaussian window that imposes the toe-off state, stride fraction
# Stance force shapes (fractions of the contact time u): samples, end of the template stance used,
# smooth taper to zero before lift-off and smooth rise after heel strike.
_STANCE_SHAPE_POINTS = 2001
_STANCE_SHAPE_END = 0.99  # fraction of the template's foot off the contact ends at
_STANCE_TAPER = 0.07
_STANCE_RISE = 0.025
_LATERAL_FORCE_BW = 0.04  # peak medio-lateral force, body weights
_COP_TRAVEL_M = 0.18  # CoP moves this far forward on the foot during stance (the belt carries it back)

# Body and timing (assumptions of the simulator, not thesis results).
_LEG_LENGTH_PER_HEIGHT = 0.53  # leg (hip height) / body height, for the dimensionless speed and the markers
_HEEL_OFF_FRACTION = 0.40  # heel off of the prosthetic foot on level ground, stride fraction ...
_HEEL_OFF_PER_SLOPE_DEG = 0.004  # ... earlier by this per degree of slope, stride fraction / deg
_PRE_CYCLES = 6  # cycles simulated before the analysed ones (lead-in of capture and log)
_POST_CYCLES = 4  # cycles simulated after the analysed ones
_STRIDE_TIME_AR1 = 0.6  # lag-1 autocorrelation of the stride-time deviations
_STRIDE_TIME_CV = 0.012  # stride-time coefficient of variation
_TOE_OFF_JITTER_SD = 0.004  # cycle-to-cycle SD of a toe-off, stride fraction
_OTHER_STRIKE_FRACTION = 0.5 + 0.012  # the other foot strikes half a stride later plus 1.2 % asymmetry
_OTHER_STRIKE_JITTER_SD = 0.004  # cycle-to-cycle SD of that delay, stride fraction

# Toe-off dynamics (thesis section 3.3.4): the two halves start this far from the limit state.
_PERTURBATION_ANGLE_RANGE_RAD = (0.03, 0.05)
_PERTURBATION_VELOCITY_RANGE_RAD_S = (0.2, 0.4)
_TOE_OFF_STATE_NOISE_SD = (0.0008, 0.006)  # per-cycle noise of the toe-off state: rad, rad/s

# Smooth per-cycle variability of the joint curves (amplitude of the noise terms), deg.
_ANKLE_NOISE_DEG = 0.5
_KNEE_NOISE_DEG = 0.8
_HIP_NOISE_DEG = 0.5

# Ground reaction force: stance-force scale of the prosthetic foot per scheme (the other foot's in
# _OTHER_FOOT_FORCE_SCALE), and its cycle-to-cycle relative SD.
_PROSTHETIC_FORCE_SCALE = {"continuous": 0.97, "discrete": 0.90}
_PROSTHETIC_FORCE_SCALE_DEFAULT = 0.93
_OTHER_FOOT_FORCE_SCALE = 1.02
_FORCE_SCALE_SD = 0.02

# Feet and planar leg model (treadmill frame: x forward, y left, z up; segments as fractions of body height).
_FOOT_LATERAL_M = {"left": 0.12, "right": -0.12}  # lateral position of each foot's CoP
_THIGH_PER_HEIGHT = 0.245
_SHANK_PER_HEIGHT = 0.246
_HEEL_BEHIND_ANKLE_M = 0.05
_TOE_AHEAD_OF_ANKLE_M = 0.15
_ANKLE_ABOVE_SOLE_M = 0.06


@lru_cache(maxsize=1)
def template() -> pd.DataFrame:
    """Return the normative template curves (``gaitstats/data/gait_template.csv``)."""
    text = resources.files("gaitstats").joinpath("data/gait_template.csv").read_text("utf-8")
    return pd.read_csv(io.StringIO(text))


def _template_curves(dimensionless_speed: float) -> dict:
    """Template curves linearly interpolated between the two speed groups around ``dimensionless_speed``."""
    groups = template().groupby("speed_group", sort=False)
    speeds = np.array([group["dimensionless_speed"].iloc[0] for _, group in groups])
    order = np.argsort(speeds)
    names = [list(groups.groups)[index] for index in order]
    speeds = speeds[order]
    speed = float(np.clip(dimensionless_speed, speeds[0], speeds[-1]))
    lower = int(np.clip(np.searchsorted(speeds, speed) - 1, 0, len(speeds) - 2))
    weight = (speed - speeds[lower]) / (speeds[lower + 1] - speeds[lower])
    slow, fast = groups.get_group(names[lower]), groups.get_group(names[lower + 1])
    out = {"pct": slow["pct_gait_cycle"].to_numpy(float)}
    for col in ("ankle_angle_deg", "knee_angle_deg", "hip_angle_deg", "grf_vertical_BW", "grf_anterior_BW",
                "foot_off_pct"):
        out[col] = (1 - weight) * slow[col].to_numpy(float) + weight * fast[col].to_numpy(float)
    out["foot_off"] = float(out["foot_off_pct"][0]) / 100.0
    return out


def _trial_template_curves(spec: TrialSpec) -> dict:
    """Template curves of :func:`_template_curves` at the trial's dimensionless speed (leg 0.53 x height)."""
    leg_m = _LEG_LENGTH_PER_HEIGHT * spec.subject.height_m
    return _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * leg_m))


def _periodic_spline(pct, values):
    s = np.asarray(pct) / 100.0
    y = np.asarray(values, dtype=float)
    y = y - (y[-1] - y[0]) * s  # remove the small end mismatch of the mean curve
    return CubicSpline(s, y, bc_type="periodic")


def _bump(s, center, width):
    """Periodic bump (von Mises shape) of height 1 at ``center``; width in cycle fractions."""
    return np.exp((np.cos(2 * np.pi * (s - center)) - 1.0) / (2 * np.pi * width) ** 2)


def _bump_ds(s, center, width):
    k = 1.0 / (2 * np.pi * width) ** 2
    return _bump(s, center, width) * (-k * 2 * np.pi * np.sin(2 * np.pi * (s - center)))


class _Curve:
    """theta(s) and d theta / ds of a template curve plus a sum of bumps (deg)."""

    def __init__(self, spline, warp_a, bumps):
        self.spline, self.warp_amplitude, self.bumps = spline, warp_a, list(bumps)

    def _warp(self, s):
        amplitude = self.warp_amplitude
        return s + amplitude * np.sin(2 * np.pi * s), 1.0 + 2 * np.pi * amplitude * np.cos(2 * np.pi * s)

    def value(self, s):
        warped, _ = self._warp(np.mod(s, 1.0))
        value = self.spline(np.mod(warped, 1.0))
        for center, width, amplitude in self.bumps:
            value = value + amplitude * _bump(s, center, width)
        return value

    def slope(self, s):
        warped, dwarped = self._warp(np.mod(s, 1.0))
        slope = self.spline(np.mod(warped, 1.0), 1) * dwarped
        for center, width, amplitude in self.bumps:
            slope = slope + amplitude * _bump_ds(s, center, width)
        return slope


def _stride_time_s(speed_m_s: float, subject: Subject) -> float:
    """Nominal stride time, s, of ``subject`` walking at ``speed_m_s`` (m/s)."""
    return (_STRIDE_TIME_BASE_S + _STRIDE_TIME_PER_INVERSE_SPEED_M / speed_m_s
            + _STRIDE_TIME_PER_HEIGHT_S_PER_M * (subject.height_m - _REFERENCE_HEIGHT_M))


def _toe_off_fraction(tmpl_foot_off: float, spec: TrialSpec) -> tuple[float, float]:
    """Nominal toe-off of the prosthetic and the other foot, as gait-cycle fractions."""
    base = tmpl_foot_off + _TOE_OFF_PER_SLOPE_DEG * spec.slope_deg
    return base + _PROSTHETIC_TOE_OFF_SHIFT, base + _OTHER_TOE_OFF_SHIFT


def _heel_off_fraction(spec: TrialSpec) -> float:
    """Heel off of the prosthetic foot, stride fraction (earlier upslope)."""
    return _HEEL_OFF_FRACTION - _HEEL_OFF_PER_SLOPE_DEG * spec.slope_deg


def _ankle_effects_deg(spec: TrialSpec, s_to: float) -> list:
    """Condition effects on the prosthetic ankle angle: (center, width, amplitude deg)."""
    psi, dv = spec.slope_deg, spec.speed_m_s - _REFERENCE_SPEED_M_S
    fx = [
        (0.0, 0.10, 0.45 * psi),              # ankle at heel strike follows the slope (2.2.1 iii, 4.5)
        (0.45, 0.10, 0.2 * psi + 8.0 * dv),  # more mid/terminal-stance dorsiflexion upslope and faster
        (s_to + 0.05, 0.05, -0.35 * psi - 12.0 * dv),  # more toe-off plantarflexion upslope / faster
    ]
    if spec.scheme == "level_set":
        fx += {
            "A": [(0.06, 0.03, 2.5), (0.52, 0.04, -2.0), (s_to + 0.05, 0.05, -4.0), (0.85, 0.08, 2.0)],
            "B": [(s_to + 0.05, 0.05, -1.5)],
            "C": [(0.06, 0.03, -3.0), (0.45, 0.08, -3.0), (0.85, 0.08, 3.0)],
            # D (section 3.2.4): a plantarflexed reference in swing, so no dorsiflexion there, and a
            # delayed push-off (the ankle stays dorsiflexed until just before toe-off)
            "D": [(0.06, 0.03, -3.0), (0.45, 0.08, -3.5), (s_to + 0.06, 0.05, 6.0), (0.83, 0.10, -9.0),
                  (s_to - 0.03, 0.03, 4.0)],
        }[spec.set_name]
    elif spec.scheme == "continuous":
        # section 3.3.4: the ankle dorsiflexes earlier and further (peak about 33 % instead of 48 %),
        # so the stiff continuous law meets a smaller deflection at push-off: lesser push-off torque and
        # power than discrete; less plantarflexion at toe-off
        fx += [(0.33, 0.06, 7.5), (0.50, 0.05, -6.0), (s_to + 0.05, 0.05, 4.0)]
    elif spec.scheme == "discrete":
        fx += [(0.45, 0.08, -1.0), (s_to + 0.05, 0.05, -1.0)]
    elif spec.scheme == "passive":
        fx += [(0.45, 0.10, -3.0), (s_to + 0.05, 0.05, 7.0)]
    return fx


def _knee_effects_deg(spec: TrialSpec) -> list:
    psi = spec.slope_deg
    fx = [(0.15, 0.06, 0.8 * abs(psi))]      # more initial-stance knee flexion on slopes (2.2.1 iv)
    if spec.scheme == "discrete":
        fx.append((0.15, 0.06, 4.0))          # section 3.3.4 (iv): continuous has less
    if spec.scheme == "passive":
        # yielding knee, heavily flexed downslope: flexion grows gradually from heel strike to ~70 % (4.5.1)
        fx += [(0.35, 0.14, 9.0 + 2.0 * max(-psi, 0.0) + 0.4 * abs(psi)),
               (0.50, 0.09, 4.5 + 1.5 * max(-psi, 0.0) + 0.5 * abs(psi))]
    return fx


def _variability_scale(spec: TrialSpec) -> float:
    """Factor on the prosthetic joints' cycle-to-cycle variability (section 3.3.4: larger SD with discrete)."""
    return _DISCRETE_VARIABILITY_SCALE if spec.scheme == "discrete" else 1.0


def _cycle_noise(rng, n_terms=_NOISE_TERMS):
    """Coefficients (2, n_terms) of one cycle's smooth noise: cosine terms, then sine terms."""
    return rng.normal(0.0, 1.0, size=(2, n_terms))


def _noise_value(coef, s, amp_deg):
    j = np.arange(1, coef.shape[1] + 1)[:, None]
    ss = np.asarray(s)[None, :]
    sin2 = np.sin(np.pi * ss) ** 2
    v = coef[0][:, None] * (1 - np.cos(2 * np.pi * j * ss)) / 2 + coef[1][:, None] * np.sin(2 * np.pi * j * ss) * sin2
    return amp_deg * v.sum(axis=0)


def _noise_slope(coef, s, amp_deg):
    j = np.arange(1, coef.shape[1] + 1)[:, None]
    ss = np.asarray(s)[None, :]
    sin2 = np.sin(np.pi * ss) ** 2
    dsin2 = 2 * np.pi * np.sin(np.pi * ss) * np.cos(np.pi * ss)
    d = coef[0][:, None] * np.pi * j * np.sin(2 * np.pi * j * ss) + coef[1][:, None] * (
        2 * np.pi * j * np.cos(2 * np.pi * j * ss) * sin2 + np.sin(2 * np.pi * j * ss) * dsin2
    )
    return amp_deg * d.sum(axis=0)


class _Trajectory:
    """Angle of one joint over many cycles: per-cycle curve + noise + toe-off bump."""

    def __init__(self, curve, heel_strikes, toe_off_s, noise, noise_amp_deg, bump_a=None, bump_b=None,
                 bump_width=_TOE_OFF_BUMP_WIDTH):
        self.curve, self.heel_strikes = curve, heel_strikes
        self.toe_off, self.noise, self.noise_amp_deg = toe_off_s, noise, noise_amp_deg
        self.bump_angle = np.zeros(len(heel_strikes) - 1) if bump_a is None else bump_a
        self.bump_velocity = np.zeros(len(heel_strikes) - 1) if bump_b is None else bump_b
        self.width = bump_width

    def locate(self, t):
        """Return cycle index, cycle fraction and stride time (s) of capture times ``t`` (s)."""
        strikes = self.heel_strikes
        cycle = np.clip(np.searchsorted(strikes, t, side="right") - 1, 0, len(strikes) - 2)
        stride = strikes[cycle + 1] - strikes[cycle]
        return cycle, (t - strikes[cycle]) / stride, stride

    def _window(self, s, cycle):
        z = (s - self.toe_off[cycle]) / self.width
        return np.exp(-0.5 * z**2), -z / self.width * np.exp(-0.5 * z**2)

    def angle_velocity_rad(self, t):
        """Return angle (rad) and angular velocity (rad/s) at capture times ``t``."""
        t = np.asarray(t, dtype=float)
        cycle, s, stride = self.locate(t)
        window, dwindow = self._window(s, cycle)
        value = self.curve.value(s)
        slope = self.curve.slope(s)
        noise_value = np.empty_like(s)
        noise_slope = np.empty_like(s)
        for index in np.unique(cycle):
            in_cycle = cycle == index
            noise_value[in_cycle] = _noise_value(self.noise[index], s[in_cycle], self.noise_amp_deg)
            noise_slope[in_cycle] = _noise_slope(self.noise[index], s[in_cycle], self.noise_amp_deg)
        value_deg = value + noise_value * (1 - window)
        slope_deg = slope + noise_slope * (1 - window) - noise_value * dwindow
        bump_angle, bump_velocity = self.bump_angle[cycle], self.bump_velocity[cycle]
        from_toe_off = s - self.toe_off[cycle]
        angle = np.deg2rad(value_deg) + bump_angle * window + bump_velocity * from_toe_off * stride * window
        dangle_ds = (np.deg2rad(slope_deg) + bump_angle * dwindow
                     + bump_velocity * stride * (window + from_toe_off * dwindow))
        return angle, dangle_ds / stride


@dataclass(frozen=True)
class _Timing:
    """Stride timing of every simulated cycle: ``_PRE_CYCLES`` lead-in, the analysed ones, ``_POST_CYCLES``.

    Times are on the capture clock, s; fractions are of the prosthetic stride.
    """

    n_cycles: int  # analysed cycles
    stride_mean_s: float
    stride_s: np.ndarray  # (n_all,) stride time of each cycle
    heel_strike_s: np.ndarray  # (n_all + 1,) prosthetic heel strikes, the last one ends the last cycle
    cycle: np.ndarray  # (n_all,) cycle numbers; 0 .. n_cycles - 1 are analysed
    toe_off_fraction: np.ndarray  # (n_all,) prosthetic toe-off, stride fraction
    other_heel_strike_s: np.ndarray  # (n_all,) heel strikes of the other foot
    other_toe_off_fraction: np.ndarray  # (n_all,) toe-off of the other foot, fraction of the prosthetic stride

    @property
    def n_all(self) -> int:
        """Number of simulated cycles."""
        return len(self.stride_s)

    @property
    def analysed(self) -> range:
        """Indices of the analysed cycles in the per-cycle arrays."""
        return range(_PRE_CYCLES, _PRE_CYCLES + self.n_cycles)


def _stride_times(spec: TrialSpec, rng: np.random.Generator) -> tuple[float, np.ndarray]:
    """Draw the stride time of every simulated cycle: AR(1) deviations around the nominal stride time.

    Parameters
    ----------
    spec : TrialSpec
        The trial (speed, subject height, ``n_cycles``).
    rng : numpy.random.Generator
        The trial's random stream.

    Returns
    -------
    stride_mean_s : float
        Nominal stride time, s.
    stride_s : ndarray, shape (n_all,)
        Stride time of each of the ``_PRE_CYCLES + n_cycles + _POST_CYCLES`` cycles, s.
    """
    stride_mean_s = _stride_time_s(spec.speed_m_s, spec.subject)
    n_all = _PRE_CYCLES + spec.n_cycles + _POST_CYCLES
    deviation = np.zeros(n_all)
    innovation = rng.normal(0.0, 1.0, n_all)
    for i in range(n_all):
        previous = _STRIDE_TIME_AR1 * deviation[i - 1] if i else 0.0
        deviation[i] = previous + np.sqrt(1 - _STRIDE_TIME_AR1**2) * innovation[i]
    return stride_mean_s, stride_mean_s * (1.0 + _STRIDE_TIME_CV * deviation)


def _timing(
    spec: TrialSpec, rng: np.random.Generator, *, stride_mean_s: float, stride_s: np.ndarray, first_strike_s: float,
    toe_off_p: float, toe_off_o: float
) -> _Timing:
    """Place the strides on the capture clock and draw both feet's toe-offs and the other foot's strikes.

    Parameters
    ----------
    spec : TrialSpec
        The trial.
    rng : numpy.random.Generator
        The trial's random stream.
    stride_mean_s : float
        Nominal stride time, s.
    stride_s : ndarray, shape (n_all,)
        Stride times of :func:`_stride_times`, s.
    first_strike_s : float
        Capture time of the first analysed prosthetic heel strike, s.
    toe_off_p, toe_off_o : float
        Nominal toe-off of the prosthetic and the other foot, stride fraction.

    Returns
    -------
    _Timing
    """
    n_all = len(stride_s)
    heel_strike = np.concatenate([[0.0], np.cumsum(stride_s)])
    heel_strike = heel_strike - heel_strike[_PRE_CYCLES] + first_strike_s
    toe_off = toe_off_p + rng.normal(0.0, _TOE_OFF_JITTER_SD, n_all)
    other_delay = _OTHER_STRIKE_FRACTION + rng.normal(0.0, _OTHER_STRIKE_JITTER_SD, n_all)
    other_strike = heel_strike[:-1] + other_delay * stride_s
    other_toe_off = toe_off_o + rng.normal(0.0, _TOE_OFF_JITTER_SD, n_all)
    return _Timing(
        n_cycles=spec.n_cycles, stride_mean_s=stride_mean_s, stride_s=stride_s, heel_strike_s=heel_strike,
        cycle=np.arange(n_all) - _PRE_CYCLES, toe_off_fraction=toe_off, other_heel_strike_s=other_strike,
        other_toe_off_fraction=other_toe_off,
    )


@dataclass(frozen=True)
class _ToeOffDynamics:
    """Toe-off ankle state (angle rad, velocity rad/s) per cycle: limit + exp(rate j) p_half + noise."""

    limit_angle_rad: float
    limit_velocity_rad_s: float
    perturbation_a: np.ndarray  # (2,) start of half A
    perturbation_b: np.ndarray  # (2,) start of half B
    noise_sd: np.ndarray  # (2,)
    deviation: np.ndarray  # (n_all, 2) toe-off state minus limit state


def _toe_off_dynamics(
    spec: TrialSpec, rng: np.random.Generator, ankle_curve: _Curve, timing: _Timing, *, toe_off_p: float
) -> _ToeOffDynamics:
    """Draw the two halves' perturbations and the per-cycle toe-off state deviations (section 3.3.4).

    Parameters
    ----------
    spec : TrialSpec
        The trial (``lyapunov_rate_per_cycle``, ``n_cycles``).
    rng : numpy.random.Generator
        The trial's random stream.
    ankle_curve : _Curve
        Nominal prosthetic ankle curve (its value and slope at ``toe_off_p`` are the limit state).
    timing : _Timing
        From :func:`_timing`.
    toe_off_p : float
        Nominal prosthetic toe-off, stride fraction.

    Returns
    -------
    _ToeOffDynamics
    """
    limit_angle = float(np.deg2rad(ankle_curve.value(np.array([toe_off_p]))[0]))
    limit_velocity = float(np.deg2rad(ankle_curve.slope(np.array([toe_off_p]))[0]) / timing.stride_mean_s)
    rate = spec.lyapunov_rate_per_cycle
    half = spec.n_cycles // 2
    # the two halves start on opposite sides of the limit cycle, far from it against the noise
    sign = rng.choice([-1.0, 1.0], size=2)
    perturbation_a = np.array([sign[0] * rng.uniform(*_PERTURBATION_ANGLE_RANGE_RAD),
                               sign[1] * rng.uniform(*_PERTURBATION_VELOCITY_RANGE_RAD_S)])
    perturbation_b = np.array([-sign[0] * rng.uniform(*_PERTURBATION_ANGLE_RANGE_RAD),
                               -sign[1] * rng.uniform(*_PERTURBATION_VELOCITY_RANGE_RAD_S)])
    noise_sd = np.array(_TOE_OFF_STATE_NOISE_SD)
    deviation = np.zeros((timing.n_all, 2))
    for i, cycle in enumerate(timing.cycle):
        index, start = (cycle, perturbation_a) if cycle < half else (cycle - half, perturbation_b)
        deviation[i] = np.exp(rate * index) * start + rng.normal(0.0, 1.0, 2) * noise_sd
    return _ToeOffDynamics(limit_angle_rad=limit_angle, limit_velocity_rad_s=limit_velocity,
                           perturbation_a=perturbation_a, perturbation_b=perturbation_b, noise_sd=noise_sd,
                           deviation=deviation)


@dataclass(frozen=True)
class _Joints:
    """Joint trajectories of both legs and the prosthetic curves the controller tracks."""

    ankle: _Trajectory
    knee: _Trajectory
    hip: _Trajectory
    other: dict  # 'ankle', 'knee', 'hip' -> _Trajectory of the other leg
    ankle_curve: _Curve
    knee_curve: _Curve


def _joint_trajectories(
    spec: TrialSpec, rng: np.random.Generator, tmpl: dict, timing: _Timing, *, toe_off_p: float, toe_off_o: float
) -> tuple[_Joints, _ToeOffDynamics]:
    """Build both legs' joint trajectories: template curves, condition effects, noise, toe-off bump.

    Parameters
    ----------
    spec : TrialSpec
        The trial.
    rng : numpy.random.Generator
        The trial's random stream (toe-off dynamics, then the per-cycle noise of each joint).
    tmpl : dict
        Template curves of :func:`_template_curves`.
    timing : _Timing
        From :func:`_timing`.
    toe_off_p, toe_off_o : float
        Nominal toe-off of the prosthetic and the other foot, stride fraction.

    Returns
    -------
    _Joints, _ToeOffDynamics
    """
    pct = tmpl["pct"]
    warp_p = (tmpl["foot_off"] - toe_off_p) / np.sin(2 * np.pi * toe_off_p)
    ankle_curve = _Curve(_periodic_spline(pct, tmpl["ankle_angle_deg"]), warp_p, _ankle_effects_deg(spec, toe_off_p))
    knee_curve = _Curve(_periodic_spline(pct, tmpl["knee_angle_deg"]), warp_p, _knee_effects_deg(spec))
    hip_curve = _Curve(_periodic_spline(pct, tmpl["hip_angle_deg"]), warp_p, [])
    dynamics = _toe_off_dynamics(spec, rng, ankle_curve, timing, toe_off_p=toe_off_p)
    strikes, toe_off, n_all = timing.heel_strike_s, timing.toe_off_fraction, timing.n_all
    base_angle = np.deg2rad(ankle_curve.value(toe_off))
    base_velocity = np.deg2rad(ankle_curve.slope(toe_off)) / timing.stride_s
    bump_angle = dynamics.limit_angle_rad + dynamics.deviation[:, 0] - base_angle
    bump_velocity = dynamics.limit_velocity_rad_s + dynamics.deviation[:, 1] - base_velocity
    scale = _variability_scale(spec)
    ankle = _Trajectory(ankle_curve, strikes, toe_off, [_cycle_noise(rng) for _ in range(n_all)],
                        _ANKLE_NOISE_DEG * scale, bump_angle, bump_velocity)
    knee = _Trajectory(knee_curve, strikes, toe_off, [_cycle_noise(rng) for _ in range(n_all)], _KNEE_NOISE_DEG * scale)
    hip = _Trajectory(hip_curve, strikes, toe_off, [_cycle_noise(rng) for _ in range(n_all)], _HIP_NOISE_DEG)
    # other (intact) leg: the template, half a cycle later, no condition effects
    warp_o = (tmpl["foot_off"] - toe_off_o) / np.sin(2 * np.pi * toe_off_o)
    other_strikes = np.append(timing.other_heel_strike_s, timing.other_heel_strike_s[-1] + timing.stride_s[-1])
    other = {}
    for joint, amplitude_deg in (("ankle", _ANKLE_NOISE_DEG), ("knee", _KNEE_NOISE_DEG), ("hip", _HIP_NOISE_DEG)):
        curve = _Curve(_periodic_spline(pct, tmpl[f"{joint}_angle_deg"]), warp_o, [])
        other[joint] = _Trajectory(curve, other_strikes, timing.other_toe_off_fraction,
                                   [_cycle_noise(rng) for _ in range(n_all)], amplitude_deg)
    joints = _Joints(ankle=ankle, knee=knee, hip=hip, other=other, ankle_curve=ankle_curve, knee_curve=knee_curve)
    return joints, dynamics


def _lyapunov_truth(spec: TrialSpec, timing: _Timing, dynamics: _ToeOffDynamics) -> dict:
    """Return the truth of the toe-off dynamics: rate, halves, limit state and every toe-off state."""
    n_cycles, half = spec.n_cycles, spec.n_cycles // 2
    rate = spec.lyapunov_rate_per_cycle
    limit_angle, limit_velocity, deviation = dynamics.limit_angle_rad, dynamics.limit_velocity_rad_s, dynamics.deviation
    return {
        "rate_per_cycle": rate,
        "state": ["ankle_angle_rad", "ankle_velocity_rad_s"],
        "at": "prosthetic toe-off (10 % BW crossing)",
        "halves": {"A": [0, half - 1], "B": [half, n_cycles - 1]},
        "limit_state": [limit_angle, limit_velocity],
        "perturbation_A": dynamics.perturbation_a.tolist(),
        "perturbation_B": dynamics.perturbation_b.tolist(),
        "noise_sd": dynamics.noise_sd.tolist(),
        "toe_off_states": [[float(limit_angle + deviation[i, 0]), float(limit_velocity + deviation[i, 1])]
                           for i in timing.analysed],
        "model": "state_k = limit + exp(rate * j) * p_half + noise, j = index of the cycle within its half",
        "rate_per_second": rate / timing.stride_mean_s,
    }


def _stance_force_shape(grf_BW, anterior_BW, pct, foot_off):
    """Return u grid, vertical (BW) and anterior (BW) stance shapes, zero at both ends."""
    u = np.linspace(0.0, 1.0, _STANCE_SHAPE_POINTS)
    s = u * foot_off * _STANCE_SHAPE_END
    vert = np.interp(s * 100.0, pct, grf_BW)
    ant = np.interp(s * 100.0, pct, anterior_BW)
    taper = np.clip((1.0 - u) / _STANCE_TAPER, 0.0, 1.0)
    taper = 3 * taper**2 - 2 * taper**3
    rise = np.clip(u / _STANCE_RISE, 0.0, 1.0)
    rise = 3 * rise**2 - 2 * rise**3
    return u, vert * taper * rise, ant * taper * rise


def _capture_stance_shape(spec: TrialSpec) -> tuple:
    """Stance force shapes of the capture (:func:`_stance_force_shape` of the trial's template curves).

    The dimensionless speed is computed as ``speed / sqrt(g * 0.53 * height)`` here and as
    ``speed / sqrt(g * (0.53 * height))`` in :func:`_trial_template_curves`; both are kept as they are because the
    two roundings can differ in the last bit, and the written files depend on them.
    """
    curves = _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * _LEG_LENGTH_PER_HEIGHT * spec.subject.height_m))
    pct = template()["pct_gait_cycle"].unique().astype(float)
    return _stance_force_shape(curves["grf_vertical_BW"], curves["grf_anterior_BW"], pct, curves["foot_off"])


def _crossing(u, f, level):
    """Last downward crossing of ``level`` by ``f(u)`` (linear interpolation)."""
    above = f >= level
    i = np.nonzero(above[:-1] & ~above[1:])[0][-1]
    return u[i] + (level - f[i]) / (f[i + 1] - f[i]) * (u[i + 1] - u[i])


def _foot_contacts(spec: TrialSpec, rng: np.random.Generator, tmpl: dict, timing: _Timing) -> dict:
    """Draw each foot's force scale per cycle and find its contact time from the 10 % BW toe-off rule.

    Parameters
    ----------
    spec : TrialSpec
        The trial (``scheme`` sets the prosthetic force scale).
    rng : numpy.random.Generator
        The trial's random stream.
    tmpl : dict
        Template curves of :func:`_template_curves`.
    timing : _Timing
        From :func:`_timing`.

    Returns
    -------
    dict
        ``'prosthetic'`` and ``'other'``: per cycle (heel strike s, toe-off s, contact duration s, force scale).
    """
    u, vert, _ = _stance_force_shape(tmpl["grf_vertical_BW"], tmpl["grf_anterior_BW"], tmpl["pct"], tmpl["foot_off"])
    scale_p = _PROSTHETIC_FORCE_SCALE.get(spec.scheme, _PROSTHETIC_FORCE_SCALE_DEFAULT)
    stride = timing.stride_s
    feet = {}
    for name, strikes, stance_fraction, scale in (
        ("prosthetic", timing.heel_strike_s[:-1], timing.toe_off_fraction, scale_p),
        ("other", timing.other_heel_strike_s, timing.other_toe_off_fraction, _OTHER_FOOT_FORCE_SCALE),
    ):
        events = []
        for i in range(timing.n_all):
            amplitude = scale * (1.0 + rng.normal(0.0, _FORCE_SCALE_SD))
            toe_off_u = _crossing(u, amplitude * vert, TOE_OFF_FRACTION_BW)
            contact = stance_fraction[i] * stride[i] / toe_off_u
            events.append((strikes[i], strikes[i] + stance_fraction[i] * stride[i], contact, amplitude))
        feet[name] = events
    return feet


def _foot_forces(events, t, bw, u, vert, ant, speed, lateral_m, heel_ahead_m):
    """Force (n, 3) in the treadmill frame and CoP (n, 2) of one foot, noise free.

    The CoP starts under the heel marker at heel strike, is carried back with the belt and
    rolls ``_COP_TRAVEL_M`` forward on the foot during stance (as on real Nexus files, where it
    stays within a few cm of the heel-toe marker line).
    """
    marker_time, heel_x = heel_ahead_m
    force = np.zeros((len(t), 3))
    cop = np.zeros((len(t), 2))
    for strike, _, contact, scale in events:
        in_contact = (t >= strike) & (t < strike + contact)
        if not in_contact.any():
            continue
        stance = (t[in_contact] - strike) / contact
        force[in_contact, 2] = scale * np.interp(stance, u, vert) * bw
        force[in_contact, 0] = scale * np.interp(stance, u, ant) * bw
        force[in_contact, 1] = -np.sign(lateral_m) * _LATERAL_FORCE_BW * bw * np.sin(np.pi * stance)
        start = float(np.interp(strike, marker_time, heel_x))
        cop[in_contact, 0] = start - speed * (t[in_contact] - strike) + _COP_TRAVEL_M * stance
        cop[in_contact, 1] = lateral_m
    return force, cop


def _leg_points(spec, t, ankle, knee, hip):
    """Knee, ankle, heel and toe of one leg in the sagittal plane, from a planar leg model.

    Parameters
    ----------
    spec : TrialSpec
        The trial (the subject's height scales the segments).
    t : ndarray, shape (n,)
        Times on the capture clock, s.
    ankle, knee, hip : _Trajectory
        The leg's joints.

    Returns
    -------
    dict of str to ndarray, shape (n, 2)
        ``'knee'``, ``'ankle'``, ``'heel'``, ``'toe'``: position forward of the hip and above the
        floor, m (the sole, ``_ANKLE_ABOVE_SOLE_M`` below the ankle, at height 0 with the leg straight).
    """
    height = spec.subject.height_m
    thigh, shank = _THIGH_PER_HEIGHT * height, _SHANK_PER_HEIGHT * height
    hip_z = _LEG_LENGTH_PER_HEIGHT * height
    ankle_angle = ankle.angle_velocity_rad(t)[0]
    knee_angle = knee.angle_velocity_rad(t)[0]
    hip_angle = hip.angle_velocity_rad(t)[0]
    thigh_angle = hip_angle                       # forward rotation from vertical
    shank_angle = hip_angle - knee_angle
    knee_pos = np.column_stack([thigh * np.sin(thigh_angle), hip_z - thigh * np.cos(thigh_angle)])
    ankle_pos = knee_pos + np.column_stack([shank * np.sin(shank_angle), -shank * np.cos(shank_angle)])
    foot_angle = shank_angle - ankle_angle        # foot orientation: 0 = flat when shank vertical
    heel_pos = ankle_pos + np.column_stack([-_HEEL_BEHIND_ANKLE_M * np.cos(foot_angle),
                                            -_ANKLE_ABOVE_SOLE_M + _HEEL_BEHIND_ANKLE_M * np.sin(foot_angle)])
    toe_pos = ankle_pos + np.column_stack([_TOE_AHEAD_OF_ANKLE_M * np.cos(foot_angle),
                                           -_ANKLE_ABOVE_SOLE_M - _TOE_AHEAD_OF_ANKLE_M * np.sin(foot_angle)])
    return {"knee": knee_pos, "ankle": ankle_pos, "heel": heel_pos, "toe": toe_pos}
