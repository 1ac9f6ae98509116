"""Simulate one treadmill walking trial with AMPRO II (or a passive prosthesis).

How a trial is made
-------------------
1. **Timing.**  Stride times ``T_k`` vary around a speed-dependent mean (AR(1), 1.2 %).
   The prosthetic foot strikes at the start of each cycle ``k``; the other foot half a
   cycle later (plus a small asymmetry).  Toe-off of each foot is at a stance fraction
   that depends on speed (the template's foot off), slope and side, with small jitter.
2. **Joint angles** of the prosthetic side are the normative curves of
   ``gaitstats/data/gait_template.csv`` (Schwartz et al. 2008, interpolated in
   dimensionless speed, smoothly time-warped so the template's foot off lands on the
   trial's toe-off) plus smooth, periodic condition effects (slope, speed, scheme; see
   ``_ankle_effects_deg``) and smooth per-cycle variability.  Velocities are the exact
   derivative of the angle.
3. **Toe-off dynamics.**  The ankle's toe-off state (angle, velocity) of cycle ``k`` is
   ``limit + exp(lambda j) p_h + noise``, with ``h`` the half of the capture the cycle
   lies in (cycles ``0 .. n//2 - 1`` and ``n//2 .. n - 1``), ``j`` its index in that half
   and ``p_h`` a perturbation per half; a Gaussian bump around toe-off imposes it
   exactly, so ``d_j = |A_j - B_j|`` contracts by ``exp(lambda)`` per cycle (thesis
   section 3.3.4).  Cycles before the capture continue half A backwards (``j < 0``),
   cycles after it continue half B.
4. **Controller log** (200 Hz, its own clock): the controller detects heel strike at
   its first sample at least ``latency`` after the true heel strike; its phase grows
   linearly from 0 with the previous detected stride time as the duration (section
   3.2.2.2) and saturates at 1; K, D, theta_ref are :mod:`gaitstats.impedance.published`'s values
   at the logged phase, rounded to the logged decimals and never clipped (the published
   K and D go slightly negative in places), and the torque is the impedance law of those
   logged K, D, theta_ref at the logged angle and velocity.
   The heel sensor reads 1 from the detected heel strike until heel off.
5. **Ground reaction forces** (1000 Hz): per foot, the template's stance vertical force,
   tapered to zero at the end, scaled so that it drops below 10 % of body weight exactly
   at the trial's toe-off; the anterior-posterior force likewise.  Each belt carries one
   foot; recorded belt signals add 0.2 % cross-talk from the other belt, a constant
   unloaded offset of a few newtons per channel and white noise.

Truth times are on the capture clock (C3D / treadmill time) when the trial has a
capture, else on the controller log's clock (its ``time_s``; truth ``clock``).

All randomness comes from the ``numpy.random.Generator`` passed in.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
import io

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline

from gaitstats.impedance import published
from gaitstats.conventions import joint_power_W

__all__ = ["Subject", "TrialSpec", "SimulatedTrial", "simulate_trial", "template"]

G_M_S2 = 9.81
CONTROLLER_RATE_HZ = 200.0
ANALOG_RATE_HZ = 1000.0
POINT_RATE_HZ = 100.0
HEEL_STRIKE_LATENCY_S = 0.010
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
_HEEL_SENSOR_RELEASE_DELAY = 0.02  # the prosthesis's heel sensor releases this much after heel off, stride fraction
_PRE_CYCLES = 6  # cycles simulated before the analysed ones (lead-in of capture and log)
_POST_CYCLES = 4  # cycles simulated after the analysed ones
_STRIDE_TIME_AR1 = 0.6  # lag-1 autocorrelation of the stride-time deviations
_STRIDE_TIME_CV = 0.012  # stride-time coefficient of variation
_FIRST_FRAME_RANGE = (20, 90)  # C3D header first frame, drawn from [20, 90), frames
_CAPTURE_MARGIN_RANGE_S = (0.3, 0.6)  # capture start before the first / end after the last analysed strike, s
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
#: Belt under each foot (belt 1 = left, as in the Nexus treadmill file).
_BELT_OF_SIDE = {"left": 1, "right": 2}

# Controller-log clock (assumptions): log start before the capture and end after it, s.
_LOG_OFFSET_RANGE_S = (2.0, 6.0)  # controller-log time minus capture time, when there is a capture
_LOG_LEAD_RANGE_S = (1.5, 3.0)  # log-only trials: log starts this long before the first analysed strike
_LOG_TAIL_RANGE_S = (0.5, 1.5)  # the log ends this long after the capture (or the last analysed strike)
_TIME_EPS_S = 1e-9  # tolerance of sample-time comparisons, s
# Decimals of the logged columns (as gaitstats.simulate._LOG_FORMATS writes them).
_PHASE_DECIMALS = 6
_ANGLE_DECIMALS, _VELOCITY_DECIMALS = 6, 5
_STIFFNESS_DECIMALS, _DAMPING_DECIMALS, _REF_ANGLE_DECIMALS = 4, 5, 6

# Capture (treadmill frame: x forward, y left, z up; assumptions of the simulator).
_MM_PER_M = 1000.0
_FOOT_LATERAL_M = {"left": 0.12, "right": -0.12}  # lateral position of each foot's CoP
_BELT_CENTER_Y_M = 0.25  # belt 1 (left) centred at +0.25 m, belt 2 at -0.25 m; moments are about the centre
_UNLOADED_COP_X_MM = 250.0  # C3D CoP of an unloaded plate: its centre, lab x (= treadmill y), mm
_BELT_CROSSTALK = 0.002  # fraction of the other belt's force a belt records
_FORCE_OFFSET_MAX_N = 6.0  # constant unloaded offset per channel, uniform in +-this, N
_FORCE_NOISE_SD_N = (0.8, 0.8, 1.0)  # white noise of Fx, Fy, Fz, N
_MOMENT_OFFSET_MAX_NM = 1.0  # constant offset per moment channel, uniform in +-this, N*m
_MOMENT_NOISE_SD_NM = 0.3  # white noise of the moments, N*m
_PHASE_RESET_DROP = 0.5  # a phase drop larger than this between log samples is a heel-strike detection
_SYNC_PULSE_V, _SYNC_PULSE_S = 5.0, 0.05  # sync pulse height, V, and length, s
_SYNC_NOISE_SD_V = 0.005  # white noise of the sync channel, V

# Planar leg model of the markers (assumptions; segment lengths as fractions of body height).
_THIGH_PER_HEIGHT = 0.245
_SHANK_PER_HEIGHT = 0.246
_HEEL_BEHIND_ANKLE_M = 0.05
_TOE_AHEAD_OF_ANKLE_M = 0.15
_ANKLE_ABOVE_SOLE_M = 0.06
_KNEE_MARKER_LATERAL_M = 0.05  # knee marker lateral of the foot line
_ANKLE_MARKER_LATERAL_M = 0.035  # ankle marker lateral of the foot line
_MARKER_LIFT_MM = 60.0  # added to every marker height (the sole, 0.06 m below the ankle, on the floor)
# Passive prosthesis model outputs (microprocessor-knee trials; the truth JSON repeats them in words).
_PASSIVE_ANKLE_STIFFNESS_NM_PER_RAD_PER_KG = 5.5  # foot spring, per kg body mass and per BW of load
_PASSIVE_ANKLE_NEUTRAL_DEG = -3.0  # angle at which the foot spring is relaxed
_PASSIVE_ANKLE_MAX_LOAD_BW = 1.2  # load of the spring clipped at this vertical force
_KNEE_STANCE_LOAD_BW = 0.05  # vertical force above which the knee damps as in stance
_KNEE_STANCE_DAMPING_NMS_PER_RAD = 4.0
_KNEE_DAMPING_PER_DOWNSLOPE_DEG_NMS_PER_RAD = 0.3  # extra stance damping per degree downslope
_KNEE_SWING_DAMPING_NMS_PER_RAD = 0.4
# stance knee moment per degree of slope and body weight of load, N*m/kg: extension upslope (pushing the
# body up), flexion downslope (the yielding knee, section 4.5.1), so the 40-60 % extension moment rises
# from downslope to upslope as the thesis finds with both devices
_KNEE_MOMENT_PER_SLOPE_DEG_NM_PER_KG = 0.08
_MIN_CYCLE_FRAMES = 10  # a cycle in the truth has at least this many point frames ...
_MAX_CYCLE_START_GAP_S = 0.02  # ... and its first frame within this of the heel strike, s


@dataclass(frozen=True)
class Subject:
    """A simulated subject (the fields of ``subject.yaml``)."""

    id: str
    sex: str
    height_m: float
    mass_kg: float
    group: str
    device_side: str | None
    age_years: float | None = None
    notes: str = ""


@dataclass(frozen=True)
class TrialSpec:
    """What to simulate for one trial.

    ``scheme`` is one of ``level_set`` (section 3.2, ``set_name``), ``continuous`` /
    ``discrete`` (section 3.3), ``slope`` (chapter 4, AMPRO II) or ``passive``
    (microprocessor knee with a passive foot, C3D with model outputs only).
    """

    subject: Subject
    trial_id: str
    study: str
    conditions: dict
    scheme: str
    speed_m_s: float
    n_cycles: int
    files: tuple
    joints: tuple = ("ankle", "knee")
    set_name: str | None = None
    slope_deg: float = 0.0
    lyapunov_rate_per_cycle: float = -0.08
    sync_channel: bool = False


@dataclass
class SimulatedTrial:
    """Arrays of one simulated trial; times in the capture clock unless named ``ctrl``."""

    spec: TrialSpec
    controller_log: dict | None = None
    treadmill: dict | None = None
    c3d: dict | None = None
    truth: dict = field(default_factory=dict)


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


def _crossing(u, f, level):
    """Last downward crossing of ``level`` by ``f(u)`` (linear interpolation)."""
    above = f >= level
    i = np.nonzero(above[:-1] & ~above[1:])[0][-1]
    return u[i] + (level - f[i]) / (f[i + 1] - f[i]) * (u[i + 1] - u[i])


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


@dataclass(frozen=True)
class _ToeOffDynamics:
    """Toe-off ankle state (angle rad, velocity rad/s) per cycle: limit + exp(rate j) p_half + noise."""

    limit_angle_rad: float
    limit_velocity_rad_s: float
    perturbation_a: np.ndarray  # (2,) start of half A
    perturbation_b: np.ndarray  # (2,) start of half B
    noise_sd: np.ndarray  # (2,)
    deviation: np.ndarray  # (n_all, 2) toe-off state minus limit state


@dataclass(frozen=True)
class _Joints:
    """Joint trajectories of both legs and the prosthetic curves the controller tracks."""

    ankle: _Trajectory
    knee: _Trajectory
    hip: _Trajectory
    other: dict  # 'ankle', 'knee', 'hip' -> _Trajectory of the other leg
    ankle_curve: _Curve
    knee_curve: _Curve


def simulate_trial(spec: TrialSpec, *, rng: np.random.Generator) -> SimulatedTrial:
    """Simulate one trial.

    Parameters
    ----------
    spec : TrialSpec
        What to simulate.
    rng : numpy.random.Generator
        Source of all randomness of the trial.

    Returns
    -------
    SimulatedTrial
        Controller log, treadmill and/or C3D arrays (as ``spec.files`` asks) and the truth.

    Notes
    -----
    The stages draw from ``rng`` in this order: stride times, capture margins, toe-offs and the
    other foot's strikes, toe-off dynamics, joint noise, foot contacts, controller-log clock,
    capture noise.
    """
    subject = spec.subject
    mass, body_weight = subject.mass_kg, subject.mass_kg * G_M_S2
    leg_m = _LEG_LENGTH_PER_HEIGHT * subject.height_m
    tmpl = _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * leg_m))
    toe_off_p, toe_off_o = _toe_off_fraction(tmpl["foot_off"], spec)
    heel_off = _heel_off_fraction(spec)
    has_capture = ("c3d" in spec.files) or ("treadmill" in spec.files)
    has_log = "controller_log" in spec.files

    timing, capture = _timing_and_capture(spec, rng, toe_off_p=toe_off_p, toe_off_o=toe_off_o)
    joints, dynamics = _joint_trajectories(spec, rng, tmpl, timing, toe_off_p=toe_off_p, toe_off_o=toe_off_o)
    feet = _foot_contacts(spec, rng, tmpl, timing)
    side_p = subject.device_side or "right"
    side_o = "left" if side_p == "right" else "right"
    truth = _trial_header_truth(spec, timing, has_capture=has_capture, side_p=side_p)

    offset, log_span = _log_clock(rng, spec, timing, capture_end_s=capture.end_s, has_log=has_log,
                                  has_capture=has_capture)
    result_log = None
    if has_log:
        result_log, ankle_columns = _controller_log(spec, timing, joints, log_span=log_span, heel_off=heel_off)
        truth["controller"] = _controller_truth(
            timing, ankle_columns, mass=mass, offset=offset, log_span=log_span, has_capture=has_capture
        )
    window = (capture.start_s, capture.end_s) if has_capture else (
        log_span if log_span else (timing.heel_strike_s[0], timing.heel_strike_s[-1]))
    zero = window[0] if (has_log and not has_capture) else 0.0  # internal time of the log's time_s = 0
    truth.update(_event_truth(timing, feet, {"prosthetic": side_p, "other": side_o}, window=window, zero=zero))
    truth["lyapunov"] = _lyapunov_truth(spec, timing, dynamics)

    out = SimulatedTrial(spec=spec, controller_log=result_log, truth=truth)
    if has_capture:
        out.treadmill, out.c3d = _capture(spec, rng, capture, joints, feet, side_p=side_p, body_weight=body_weight,
                                          mass=mass, log=result_log, log_span=log_span)
        model_truth = out.c3d.pop("truth") if out.c3d is not None else None
        if model_truth is not None:
            truth["model_outputs"] = model_truth
    return out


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
class _CaptureWindow:
    """The stored capture on the capture clock: C3D frame ``f`` at ``(f - 1) / POINT_RATE_HZ`` s."""

    first_frame: int  # C3D header first frame (1 without a C3D)
    start_s: float  # capture time of the first stored frame (the treadmill CSV's time_s = 0), s
    end_s: float  # end of the stored capture, s


def _capture_margins(spec: TrialSpec, rng: np.random.Generator) -> tuple[int, float, float]:
    """Draw the C3D first frame and how long the capture runs before and after the analysed strikes.

    Returns
    -------
    first_frame : int
        C3D header first frame (1 without a C3D).
    lead_s, tail_s : float
        Capture start to the first analysed heel strike, and the last analysed heel strike to the
        capture end, s.  Trials without a capture draw them too: they place the gait on the clock.
    """
    first_frame = int(rng.integers(*_FIRST_FRAME_RANGE)) if "c3d" in spec.files else 1
    lead_s = float(rng.uniform(*_CAPTURE_MARGIN_RANGE_S))
    tail_s = float(rng.uniform(*_CAPTURE_MARGIN_RANGE_S))
    return first_frame, lead_s, tail_s


def _timing_and_capture(
    spec: TrialSpec, rng: np.random.Generator, *, toe_off_p: float, toe_off_o: float
) -> tuple[_Timing, _CaptureWindow]:
    """Draw the gait's timing and the capture window around it, in the trial's draw order.

    The stride times are drawn first, then the capture's first frame and margins, then the
    toe-offs and the other foot's strikes; the capture places the first analysed heel strike.
    """
    stride_mean_s, stride_s = _stride_times(spec, rng)
    first_frame, lead_s, tail_s = _capture_margins(spec, rng)
    start_s = (first_frame - 1) / POINT_RATE_HZ
    timing = _timing(spec, rng, stride_mean_s=stride_mean_s, stride_s=stride_s, first_strike_s=start_s + lead_s,
                     toe_off_p=toe_off_p, toe_off_o=toe_off_o)
    end_s = timing.heel_strike_s[_PRE_CYCLES + spec.n_cycles] + tail_s
    return timing, _CaptureWindow(first_frame=first_frame, start_s=start_s, end_s=end_s)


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


def _trial_header_truth(spec: TrialSpec, timing: _Timing, *, has_capture: bool, side_p: str) -> dict:
    """Return the descriptive first keys of a trial's truth (subject, trial, clock, side, stride time)."""
    return {
        "subject": spec.subject.id,
        "trial": spec.trial_id,
        "study": spec.study,
        "scheme": spec.scheme,
        "conditions": dict(spec.conditions),
        "clock": "capture" if has_capture else "controller",
        "n_cycles": spec.n_cycles,
        "prosthetic_side": side_p,
        "prosthetic_belt": _BELT_OF_SIDE[side_p] if has_capture else None,
        "stride_time_mean_s": timing.stride_mean_s,
        "toe_off_rule": "vertical GRF of the foot below 10 % body weight (noise-free force)",
    }


def _log_clock(
    rng: np.random.Generator, spec: TrialSpec, timing: _Timing, *, capture_end_s: float, has_log: bool,
    has_capture: bool
) -> tuple[float, tuple | None]:
    """Draw where the controller log starts and ends on the capture clock (it ends after the capture's end).

    Returns
    -------
    offset_s : float
        Controller-log time minus capture time, s (0 without both a log and a capture).
    log_span : tuple of float or None
        (start, end) of the log on the capture clock, s; None without a log.
    """
    offset = float(rng.uniform(*_LOG_OFFSET_RANGE_S)) if (has_log and has_capture) else 0.0
    if not has_log:
        return offset, None
    strikes = timing.heel_strike_s
    log_start = -offset if has_capture else strikes[_PRE_CYCLES] - float(rng.uniform(*_LOG_LEAD_RANGE_S))
    log_end = (capture_end_s if has_capture else strikes[_PRE_CYCLES + spec.n_cycles]) + float(
        rng.uniform(*_LOG_TAIL_RANGE_S))
    return offset, (log_start, log_end)


def _controller_log(
    spec: TrialSpec, timing: _Timing, joints: _Joints, *, log_span: tuple, heel_off: float
) -> tuple[dict, tuple]:
    """Sample the controller log (200 Hz): phase, state, heel sensor and the impedance law per joint.

    Parameters
    ----------
    spec : TrialSpec
        The trial (``joints``, ``scheme``).
    timing : _Timing
        From :func:`_timing`.
    joints : _Joints
        From :func:`_joint_trajectories`.
    log_span : tuple of float
        (start, end) of the log on the capture clock, s.
    heel_off : float
        Heel off of the prosthetic foot, stride fraction (the heel sensor reads 1 until shortly after).

    Returns
    -------
    log : dict of str to ndarray
        The log's columns in file order.
    ankle : tuple of ndarray
        (capture time s, angle rad, velocity rad/s, torque N*m) of the ankle, for the truth.
    """
    log_start, log_end = log_span
    n_log = int(np.floor((log_end - log_start) * CONTROLLER_RATE_HZ))
    time_ctrl = np.arange(n_log) / CONTROLLER_RATE_HZ
    time_cap = time_ctrl + log_start
    phase, heel = _controller_phase(timing, time_cap, log_start=log_start, heel_off=heel_off)
    phase = np.round(phase, _PHASE_DECIMALS)
    log = {"time_s": time_ctrl, "phase": phase}
    columns = {}
    angles = {"ankle": joints.ankle.angle_velocity_rad(time_cap), "knee": joints.knee.angle_velocity_rad(time_cap)}
    for joint in spec.joints:
        stiffness, damping, ref = _controller_parameters(spec, joint, phase, joints.ankle_curve, joints.knee_curve)
        theta = np.round(angles[joint][0], _ANGLE_DECIMALS)
        omega = np.round(angles[joint][1], _VELOCITY_DECIMALS)
        stiffness = np.round(stiffness, _STIFFNESS_DECIMALS)
        damping = np.round(damping, _DAMPING_DECIMALS)
        ref = np.round(ref, _REF_ANGLE_DECIMALS)
        torque = published.impedance_torque_Nm(theta, omega, stiffness_Nm_per_rad=stiffness,
                                               damping_Nms_per_rad=damping, ref_angle_rad=ref)
        columns[joint] = (theta, omega, torque, stiffness, damping, ref)
    log["state"] = _controller_state(spec, phase)
    log["heel_contact"] = heel
    for joint, (theta, omega, torque, stiffness, damping, ref) in columns.items():
        log[f"{joint}_angle_rad"] = theta
        log[f"{joint}_velocity_rad_s"] = omega
        log[f"{joint}_torque_Nm"] = torque
        log[f"{joint}_stiffness_Nm_per_rad"] = stiffness
        log[f"{joint}_damping_Nms_per_rad"] = damping
        log[f"{joint}_ref_angle_rad"] = ref
    return log, (time_cap, *columns["ankle"][:3])


def _controller_phase(
    timing: _Timing, time_cap: np.ndarray, *, log_start: float, heel_off: float
) -> tuple[np.ndarray, np.ndarray]:
    """Return the controller's phase and heel sensor at its sample times ``time_cap`` (capture clock, s).

    The controller detects each heel strike at its first sample ``HEEL_STRIKE_LATENCY_S`` after it;
    the phase grows from 0 with the previous detected stride as duration and saturates at 1
    (section 3.2.2.2); the heel sensor reads 1 from the detection until
    ``_HEEL_SENSOR_RELEASE_DELAY`` after heel off (``heel_off``, stride fraction).
    """
    strikes, stride = timing.heel_strike_s, timing.stride_s
    first_sample = np.ceil((strikes + HEEL_STRIKE_LATENCY_S - log_start) * CONTROLLER_RATE_HZ)
    detect = first_sample / CONTROLLER_RATE_HZ + log_start
    detected = np.clip(np.searchsorted(detect, time_cap + _TIME_EPS_S, side="right") - 1, 0, len(detect) - 2)
    estimate = np.where(detected > 0, detect[detected] - detect[np.maximum(detected - 1, 0)], timing.stride_mean_s)
    phase = np.clip((time_cap - detect[detected]) / estimate, 0.0, 1.0)
    phase = np.where(time_cap < detect[0], 1.0, phase)
    release = heel_off + _HEEL_SENSOR_RELEASE_DELAY
    heel_end = strikes[detected] + release * stride[np.minimum(detected, timing.n_all - 1)]
    heel = ((time_cap >= detect[detected]) & (time_cap < heel_end)).astype(int)
    return phase, heel


def _controller_truth(
    timing: _Timing, ankle: tuple, *, mass: float, offset: float, log_span: tuple, has_capture: bool
) -> dict:
    """Return the truth of the controller log: clock offset and per-cycle peaks from the generating law.

    Parameters
    ----------
    timing : _Timing
        From :func:`_timing`.
    ankle : tuple of ndarray
        (capture time s, angle rad, velocity rad/s, torque N*m) of :func:`_controller_log`.
    mass : float
        Body mass, kg.
    offset : float
        Controller-log time minus capture time, s.
    log_span : tuple of float
        (start, end) of the log on the capture clock, s.
    has_capture : bool
        Whether the trial has a capture (else offset and log start are null).

    Returns
    -------
    dict
    """
    time_cap, theta, omega, torque = ankle
    strikes, stride, toe_off = timing.heel_strike_s, timing.stride_s, timing.toe_off_fraction
    power_W_per_kg = joint_power_W(torque, omega) / mass
    per_cycle = []
    for i in timing.analysed:
        in_cycle = (time_cap >= strikes[i]) & (time_cap < strikes[i + 1])
        in_stance = in_cycle & (time_cap < strikes[i] + toe_off[i] * stride[i])
        per_cycle.append({
            "cycle": int(timing.cycle[i]),
            "peak_ankle_power_W_per_kg": float(power_W_per_kg[in_cycle].max()) if in_cycle.any() else None,
            "peak_dorsiflexion_deg": float(np.rad2deg(theta[in_stance].max())) if in_stance.any() else None,
        })
    return {
        "time_offset_s": offset if has_capture else None,
        "time_offset_definition": "controller-log time minus capture (C3D / treadmill) time",
        "log_start_capture_s": log_span[0] if has_capture else None,
        "heel_strike_latency_s": HEEL_STRIKE_LATENCY_S,
        "heel_contact": "1 from the detected heel strike until heel off",
        "per_cycle_from": "controller-log samples (200 Hz), power = torque x (-velocity) / mass",
        "cycles": per_cycle,
    }


def _event_truth(timing: _Timing, feet: dict, sides: dict, *, window: tuple, zero: float) -> dict:
    """Return the truth's ``window_s``, ``events`` per side and ``analysed_cycles``.

    Parameters
    ----------
    timing : _Timing
        From :func:`_timing`.
    feet : dict
        From :func:`_foot_contacts`.
    sides : dict
        ``{'prosthetic': side, 'other': side}``.
    window : tuple of float
        (start, end) of the stored capture or log on the capture clock, s; events outside are left out.
    zero : float
        Capture time written as 0 (the log's first sample for controller-only trials), s.

    Returns
    -------
    dict
    """
    low, high = window
    half = timing.n_cycles // 2  # first cycle of half B
    events = {}
    for foot in ("prosthetic", "other"):
        contacts = [(float(strike), float(off)) for strike, off, _, _ in feet[foot]]
        events[sides[foot]] = {
            "heel_strike_s": [strike - zero for strike, _ in contacts if low <= strike <= high],
            "toe_off_s": [off - zero for _, off in contacts if low <= off <= high],
        }
    strikes = timing.heel_strike_s
    analysed = [
        {"cycle": int(timing.cycle[i]), "heel_strike_s": float(strikes[i] - zero),
         "toe_off_s": float(feet["prosthetic"][i][1] - zero),
         "next_heel_strike_s": float(strikes[i + 1] - zero), "half": "A" if timing.cycle[i] < half else "B"}
        for i in timing.analysed
    ]
    return {"window_s": [low - zero, high - zero], "events": events, "analysed_cycles": analysed}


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


def _controller_parameters(spec, joint, phase, ankle_curve, knee_curve):
    def swing_knee(p):
        return np.deg2rad(knee_curve.value(np.atleast_1d(np.asarray(p, dtype=float))))

    def swing_ankle(p):
        return np.deg2rad(ankle_curve.value(np.atleast_1d(np.asarray(p, dtype=float))))

    traj = swing_knee if joint == "knee" else swing_ankle
    scalar = {"swing_trajectory": lambda p: traj(p)[0] if np.ndim(p) == 0 else traj(p)}
    if spec.scheme == "level_set":
        return published.level_set_parameters(spec.set_name, phase, tuned=True)
    if spec.scheme == "continuous":
        return published.continuous_parameters(joint, phase, **scalar)
    if spec.scheme == "discrete":
        return published.discrete_parameters(joint, phase, mass_kg=spec.subject.mass_kg, **scalar)
    if spec.scheme == "slope":
        extra = scalar if joint == "knee" else {}
        return published.slope_parameters(joint, phase, slope_deg=spec.slope_deg, mass_kg=spec.subject.mass_kg,
                                           **extra)
    raise ValueError(f"scheme {spec.scheme!r} has no controller log")


def _controller_state(spec, phase):
    if spec.scheme == "level_set":
        return published.level_set_state(spec.set_name, phase)
    if spec.scheme == "slope":
        return published.slope_state(phase, slope_deg=spec.slope_deg)
    return published.level_set_state("A", phase)   # continuous / discrete: set-A state bounds (3.3.3)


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


@dataclass(frozen=True)
class _BeltRecording:
    """One belt's force plate: recorded (offset, cross-talk, noise) and true load, treadmill frame."""

    force_N: np.ndarray  # (n, 3) recorded force
    moment_Nm: np.ndarray  # (n, 3) recorded moment about the belt centre
    true_force_N: np.ndarray  # (n, 3) noise-free force of the foot on this belt
    cop_m: np.ndarray  # (n, 2) noise-free centre of pressure


def _capture(spec, rng, capture, joints, feet, *, side_p, body_weight, mass, log, log_span):
    """Simulate the capture: belt forces (treadmill CSV and/or C3D plates), markers, events, model outputs.

    Parameters
    ----------
    spec : TrialSpec
        The trial (``files`` says which of treadmill and C3D to make).
    rng : numpy.random.Generator
        The trial's random stream (belt offsets and noise, then the sync channel's noise).
    capture : _CaptureWindow
        From :func:`_timing_and_capture`.
    joints : _Joints
        From :func:`_joint_trajectories`.
    feet : dict
        From :func:`_foot_contacts`.
    side_p : {'left', 'right'}
        Prosthetic side.
    body_weight : float
        N.
    mass : float
        kg.
    log : dict or None
        The controller log (its phase resets drive the sync pulses).
    log_span : tuple of float or None
        (start, end) of the log on the capture clock, s.

    Returns
    -------
    treadmill : dict or None
        Columns of the treadmill CSV.
    c3d : dict or None
        Keyword arguments of :func:`gaitstats.simulate.c3d_writer.write_c3d` plus ``truth``.
    """
    data_start = capture.start_s
    n_frames = int(np.floor((capture.end_s - data_start) * POINT_RATE_HZ))
    ratio = int(ANALOG_RATE_HZ / POINT_RATE_HZ)
    time_analog = data_start + np.arange(n_frames * ratio) / ANALOG_RATE_HZ
    time_point = data_start + np.arange(n_frames) / POINT_RATE_HZ
    stance_shape = _capture_stance_shape(spec)
    markers = _markers(spec, time_point, joints, side_p)
    heel_ahead_m = {side: (time_point, -markers[f"{side[0].upper()}HEE"][:, 1] / _MM_PER_M)
                    for side in ("left", "right")}   # the lab walks towards -y
    belts = _belt_recordings(spec, rng, feet, time_analog, side_p=side_p, body_weight=body_weight,
                             stance_shape=stance_shape, heel_ahead_m=heel_ahead_m)
    treadmill = _treadmill_table(belts, time_analog - data_start) if "treadmill" in spec.files else None
    c3d = None
    if "c3d" in spec.files:
        extra = {}
        if spec.sync_channel and log is not None:
            pulses = _sync_pulses(log, time_analog, log_start=log_span[0])
            extra["Voltage.Sync"] = (_sync_channel(rng, pulses), "V")
        model, model_truth = None, None
        if spec.scheme == "passive":
            u, vert, _ = stance_shape
            prosthesis = _passive_prosthesis(spec, time_point, joints.ankle, joints.knee, feet["prosthetic"],
                                             mass=mass, u=u, vert=vert)
            model, model_truth = _model_outputs(time_point, prosthesis, feet["prosthetic"], side_p=side_p, mass=mass)
            model_truth.update(_PASSIVE_MODEL_TRUTH)
        c3d = {
            "first_frame": capture.first_frame, "n_frames": n_frames,
            "markers_mm": markers,
            "model_outputs": model, "plate_channels": [_plate_channels(belts[belt], belt) for belt in (1, 2)],
            "extra_analogs": extra, "events": _c3d_events(feet, side_p, data_start=data_start, n_frames=n_frames),
            "body_mass_kg": mass if model is not None else None, "truth": model_truth,
        }
    return treadmill, c3d


def _capture_stance_shape(spec: TrialSpec) -> tuple:
    """Stance force shapes of the capture (:func:`_stance_force_shape` of the trial's template curves).

    The dimensionless speed is computed as ``speed / sqrt(g * 0.53 * height)`` here and as
    ``speed / sqrt(g * (0.53 * height))`` in :func:`simulate_trial`; both are kept as they are because the
    two roundings can differ in the last bit, and the written files depend on them.
    """
    curves = _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * _LEG_LENGTH_PER_HEIGHT * spec.subject.height_m))
    pct = template()["pct_gait_cycle"].unique().astype(float)
    return _stance_force_shape(curves["grf_vertical_BW"], curves["grf_anterior_BW"], pct, curves["foot_off"])


def _belt_recordings(spec, rng, feet, time_analog, *, side_p, body_weight, stance_shape, heel_ahead_m) -> dict:
    """Load each belt with its foot and record it with cross-talk, a constant offset and white noise.

    Parameters
    ----------
    spec : TrialSpec
        The trial (walking speed moves the CoP back along the belt).
    rng : numpy.random.Generator
        The trial's random stream; per belt: force offset, force noise, moment offset, moment noise.
    feet : dict
        From :func:`_foot_contacts`.
    time_analog : ndarray, shape (n,)
        Analog sample times, s.
    side_p : {'left', 'right'}
        Prosthetic side.
    body_weight : float
        N.
    stance_shape : tuple of ndarray
        (u, vertical BW, anterior BW) of :func:`_stance_force_shape`.
    heel_ahead_m : dict of str to (ndarray, ndarray)
        Per side, point times and the heel marker's position along the belt, m: the CoP
        starts under the heel at each heel strike.

    Returns
    -------
    dict of int to _BeltRecording
        Belt 1 and 2.
    """
    u, vert, ant = stance_shape
    side_o = "left" if side_p == "right" else "right"
    true_load = {}
    for foot, side in (("prosthetic", side_p), ("other", side_o)):
        force, cop = _foot_forces(feet[foot], time_analog, body_weight, u, vert, ant, spec.speed_m_s,
                                  _FOOT_LATERAL_M[side], heel_ahead_m[side])
        true_load[_BELT_OF_SIDE[side]] = (force, cop)
    n_analog = len(time_analog)
    recorded = {}
    for belt in (1, 2):
        force, cop = true_load[belt]
        other_force = true_load[3 - belt][0]
        belt_center_y = _BELT_CENTER_Y_M if belt == 1 else -_BELT_CENTER_Y_M
        lever = np.column_stack([cop[:, 0], cop[:, 1] - belt_center_y, np.zeros(n_analog)])
        moment = np.cross(lever, force)
        force_rec = (force + _BELT_CROSSTALK * other_force
                     + rng.uniform(-_FORCE_OFFSET_MAX_N, _FORCE_OFFSET_MAX_N, 3)
                     + rng.normal(0.0, list(_FORCE_NOISE_SD_N), (n_analog, 3)))
        moment_rec = (moment + rng.uniform(-_MOMENT_OFFSET_MAX_NM, _MOMENT_OFFSET_MAX_NM, 3)
                      + rng.normal(0.0, _MOMENT_NOISE_SD_NM, (n_analog, 3)))
        recorded[belt] = _BeltRecording(force_N=force_rec, moment_Nm=moment_rec, true_force_N=force, cop_m=cop)
    return recorded


def _treadmill_table(belts: dict, time_s: np.ndarray) -> dict:
    """Columns of the treadmill CSV: ``time_s`` then per belt Fx, Fy, Fz (N) and Mx, My, Mz (N*m)."""
    treadmill = {"time_s": time_s}
    for belt in (1, 2):
        recording = belts[belt]
        for axis_index, axis in enumerate("xyz"):
            treadmill[f"belt{belt}_F{axis}_N"] = recording.force_N[:, axis_index]
        for axis_index, axis in enumerate("xyz"):
            treadmill[f"belt{belt}_M{axis}_Nm"] = recording.moment_Nm[:, axis_index]
    return treadmill


def _plate_channels(recording: _BeltRecording, belt: int) -> np.ndarray:
    """The six C3D analog channels of one belt (:func:`~gaitstats.simulate.c3d_writer.plate_analog_channels`).

    The lab frame of the C3D walks towards -y with left = +x and z up; while the belt is unloaded the CoP
    is put at the belt's centre.
    """
    from gaitstats.simulate.c3d_writer import plate_analog_channels

    n_analog = len(recording.force_N)
    cop = recording.cop_m
    recorded = recording.force_N
    force_lab = np.column_stack([recorded[:, 1], -recorded[:, 0], recorded[:, 2]])
    cop_lab = np.column_stack([cop[:, 1] * _MM_PER_M, -cop[:, 0] * _MM_PER_M, np.zeros(n_analog)])
    cop_lab[recording.true_force_N[:, 2] <= 0, 0] = _UNLOADED_COP_X_MM if belt == 1 else -_UNLOADED_COP_X_MM
    return plate_analog_channels(force_lab, cop_lab, np.zeros(n_analog), plate_index=belt - 1)


def _sync_pulses(log: dict, time_analog: np.ndarray, *, log_start: float) -> np.ndarray:
    """The controller's sync output, V per analog sample: a pulse at each phase reset of its log.

    Parameters
    ----------
    log : dict
        The controller log (``time_s``, ``phase``).
    time_analog : ndarray, shape (n,)
        Analog sample times on the capture clock, s.
    log_start : float
        Capture time of the log's first sample, s.

    Returns
    -------
    ndarray, shape (n,)
    """
    resets = np.nonzero(np.diff(log["phase"]) < -_PHASE_RESET_DROP)[0] + 1
    detect_cap = log["time_s"][resets] + log_start
    sync = np.zeros(len(time_analog))
    for detection in detect_cap:
        pulse = (time_analog >= detection - _TIME_EPS_S) & (time_analog < detection + _SYNC_PULSE_S - _TIME_EPS_S)
        sync[pulse] = _SYNC_PULSE_V
    return sync


def _sync_channel(rng: np.random.Generator, pulses_V: np.ndarray) -> np.ndarray:
    """The sync analog channel as the capture records it: the pulses plus white noise, V."""
    return pulses_V + rng.normal(0.0, _SYNC_NOISE_SD_V, len(pulses_V))


def _c3d_events(feet: dict, side_p: str, *, data_start: float, n_frames: int) -> list:
    """Nexus-style (context, label, time s) events inside the stored frames, rounded to a point frame."""
    side_o = "left" if side_p == "right" else "right"
    data_end = data_start + n_frames / POINT_RATE_HZ
    events = []
    for foot, side in (("prosthetic", side_p), ("other", side_o)):
        context = side.capitalize()
        for strike, off, _, _ in feet[foot]:
            for label, time in (("Foot Strike", strike), ("Foot Off", off)):
                if data_start <= time < data_end:
                    events.append((context, label, round(time * POINT_RATE_HZ) / POINT_RATE_HZ))
    return events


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


def _markers(spec, t, joints, side_p):
    """Heel, toe, ankle and knee markers (mm) of both legs, placed on :func:`_leg_points`.

    Parameters
    ----------
    spec : TrialSpec
        The trial (the subject's height scales the segments).
    t : ndarray, shape (n,)
        Point-frame times on the capture clock, s.
    joints : _Joints
        Both legs' joint trajectories.
    side_p : {'left', 'right'}
        Prosthetic side.

    Returns
    -------
    dict of str to ndarray, shape (n, 3)
        ``LKNE``, ``LANK``, ... in the C3D lab frame, mm, sorted by label.
    """
    out = {}
    side_o = "left" if side_p == "right" else "right"
    other = joints.other
    for side, leg in ((side_p, (joints.ankle, joints.knee, joints.hip)),
                      (side_o, (other["ankle"], other["knee"], other["hip"]))):
        points = _leg_points(spec, t, *leg)
        x_lat = _FOOT_LATERAL_M[side]
        prefix = "L" if side == "left" else "R"
        for name, pos, dx in (("KNE", points["knee"], _KNEE_MARKER_LATERAL_M),
                              ("ANK", points["ankle"], _ANKLE_MARKER_LATERAL_M),
                              ("HEE", points["heel"], 0.0), ("TOE", points["toe"], 0.0)):
            lab = np.column_stack([np.full(len(t), (x_lat + np.sign(x_lat) * dx) * _MM_PER_M),
                                   -pos[:, 0] * _MM_PER_M, pos[:, 1] * _MM_PER_M + _MARKER_LIFT_MM])
            out[f"{prefix}{name}"] = np.round(lab, 3)
    return dict(sorted(out.items()))


def _passive_prosthesis(spec, t, ankle, knee, contacts, *, mass, u, vert):
    """Sagittal angles, velocities and moments of the passive prosthesis (microprocessor knee, foot spring).

    Parameters
    ----------
    spec : TrialSpec
        The trial (downslope walking stiffens the knee damping).
    t : ndarray, shape (n,)
        Times on the capture clock, s.
    ankle, knee : _Trajectory
        Prosthetic ankle and knee.
    contacts : list of tuple
        The prosthetic foot's contacts of :func:`_foot_contacts`.
    mass : float
        Body mass, kg.
    u, vert : ndarray
        Stance shape of :func:`_stance_force_shape` (contact fraction, vertical force BW).

    Returns
    -------
    dict of str to tuple of ndarray, shape (n,)
        ``'ankle'``, ``'knee'``: (angle rad, angular velocity rad/s, moment N*m).
    """
    ankle_angle, ankle_velocity = ankle.angle_velocity_rad(t)
    knee_angle, knee_velocity = knee.angle_velocity_rad(t)
    load = np.zeros(len(t))
    for strike, _, contact, scale in contacts:
        in_contact = (t >= strike) & (t < strike + contact)
        load[in_contact] = scale * np.interp((t[in_contact] - strike) / contact, u, vert)
    # passive foot: a spring about -3 deg, loaded in proportion to the vertical force
    ankle_moment = (_PASSIVE_ANKLE_STIFFNESS_NM_PER_RAD_PER_KG * mass
                    * (ankle_angle - np.deg2rad(_PASSIVE_ANKLE_NEUTRAL_DEG))
                    * np.clip(load, 0.0, _PASSIVE_ANKLE_MAX_LOAD_BW))
    # hydraulic microprocessor knee: damping resists flexion velocity, stiffer in stance
    knee_damping = np.where(
        load > _KNEE_STANCE_LOAD_BW,
        _KNEE_STANCE_DAMPING_NMS_PER_RAD + _KNEE_DAMPING_PER_DOWNSLOPE_DEG_NMS_PER_RAD * max(-spec.slope_deg, 0.0),
        _KNEE_SWING_DAMPING_NMS_PER_RAD,
    )
    knee_moment = (knee_damping * knee_velocity
                   + _KNEE_MOMENT_PER_SLOPE_DEG_NM_PER_KG * spec.slope_deg * mass * np.clip(load, 0.0, None))
    return {"ankle": (ankle_angle, ankle_velocity, ankle_moment), "knee": (knee_angle, knee_velocity, knee_moment)}


#: The passive prosthesis's moment models in words (the truth's ``model_outputs`` repeats them).
_PASSIVE_MODEL_TRUTH = {
    "ankle_moment_model": "5.5 N*m/rad/kg x (theta + 3 deg) x vertical GRF / BW",
    "knee_moment_model": "damping 4 N*m*s/rad in stance (+0.3 per deg downslope), 0.4 in swing, "
                         "plus 0.08 N*m/kg per deg slope x vertical GRF / BW",
}


def _model_outputs(t, joints, contacts, *, side_p, mass):
    """Plug-in Gait style angles, moments and powers of the prosthetic ankle and knee (sagittal).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Point-frame times on the capture clock, s.
    joints : dict of str to tuple of ndarray
        ``'ankle'``, ``'knee'``: (angle rad, angular velocity rad/s, moment N*m) at ``t``.
    contacts : list of tuple
        The prosthetic foot's contacts of :func:`_foot_contacts` (the truth's cycles).
    side_p : {'left', 'right'}
        Prosthetic side (label prefix).
    mass : float
        Body mass, kg.

    Returns
    -------
    model : dict
        ``{'ANGLES' | 'MOMENTS' | 'POWERS': {label: ndarray (n, 3)}}``, deg, N*mm/kg, W/kg
        (the Vicon convention: per kg of body mass, total power in the third component).
    truth : dict
        Per complete cycle the heel strike (s), peak ankle power (W/kg) and peak dorsiflexion (deg).
    """
    ankle_angle, ankle_velocity, ankle_moment = joints["ankle"]
    knee_angle, knee_velocity, knee_moment = joints["knee"]
    ankle_power = joint_power_W(ankle_moment, ankle_velocity)
    knee_power = joint_power_W(knee_moment, knee_velocity)
    prefix = "R" if side_p == "right" else "L"
    zeros = np.zeros(len(t))

    def vec(x, total=False):
        return np.round(np.column_stack([x, zeros, x if total else zeros]), 4)

    # as Plug-in Gait / Nexus write them: moments in N*mm per kg and powers in W per kg
    # (while POINT:MOMENT_UNITS / POWER_UNITS say Nmm / W), total power in the third component
    model = {
        "ANGLES": {f"{prefix}AnkleAngles": vec(np.rad2deg(ankle_angle)),
                   f"{prefix}KneeAngles": vec(np.rad2deg(knee_angle))},
        "MOMENTS": {f"{prefix}AnkleMoment": vec(ankle_moment * _MM_PER_M / mass),
                    f"{prefix}KneeMoment": vec(knee_moment * _MM_PER_M / mass)},
        "POWERS": {f"{prefix}AnklePower": vec(ankle_power / mass, True),
                   f"{prefix}KneePower": vec(knee_power / mass, True)},
    }
    cycles = []
    for strike, off, _contact, _ in contacts:
        later = [event[0] for event in contacts if event[0] > strike]
        if not later:
            continue
        in_cycle = (t >= strike) & (t < later[0])
        in_stance = in_cycle & (t < off)
        if in_cycle.sum() < _MIN_CYCLE_FRAMES or t[in_cycle][0] - strike > _MAX_CYCLE_START_GAP_S or later[0] > t[-1]:
            continue
        cycles.append({"heel_strike_s": float(strike),
                       "peak_ankle_power_W_per_kg": float(ankle_power[in_cycle].max() / mass),
                       "peak_dorsiflexion_deg": float(np.rad2deg(ankle_angle[in_stance].max()))})
    return model, {"per_cycle_from": "C3D model outputs (100 Hz)", "cycles": cycles}
