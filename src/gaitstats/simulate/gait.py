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
    t = template()
    groups = t.groupby("speed_group", sort=False)
    speeds = np.array([g["dimensionless_speed"].iloc[0] for _, g in groups])
    order = np.argsort(speeds)
    names = [list(groups.groups)[i] for i in order]
    speeds = speeds[order]
    x = float(np.clip(dimensionless_speed, speeds[0], speeds[-1]))
    i = int(np.clip(np.searchsorted(speeds, x) - 1, 0, len(speeds) - 2))
    w = (x - speeds[i]) / (speeds[i + 1] - speeds[i])
    a, b = groups.get_group(names[i]), groups.get_group(names[i + 1])
    out = {"pct": a["pct_gait_cycle"].to_numpy(float)}
    for col in ("ankle_angle_deg", "knee_angle_deg", "hip_angle_deg", "grf_vertical_BW", "grf_anterior_BW",
                "foot_off_pct"):
        out[col] = (1 - w) * a[col].to_numpy(float) + w * b[col].to_numpy(float)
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
        self.spline, self.a, self.bumps = spline, warp_a, list(bumps)

    def _warp(self, s):
        return s + self.a * np.sin(2 * np.pi * s), 1.0 + 2 * np.pi * self.a * np.cos(2 * np.pi * s)

    def value(self, s):
        w, _ = self._warp(np.mod(s, 1.0))
        v = self.spline(np.mod(w, 1.0))
        for c, width, amp in self.bumps:
            v = v + amp * _bump(s, c, width)
        return v

    def slope(self, s):
        w, dw = self._warp(np.mod(s, 1.0))
        d = self.spline(np.mod(w, 1.0), 1) * dw
        for c, width, amp in self.bumps:
            d = d + amp * _bump_ds(s, c, width)
        return d


def _stride_time_s(speed_m_s: float, subject: Subject) -> float:
    return 0.95 + 0.35 / speed_m_s + 0.1 * (subject.height_m - 1.7)


def _toe_off_fraction(tmpl_foot_off: float, spec: TrialSpec) -> tuple[float, float]:
    """Nominal toe-off of the prosthetic and the other foot, as gait-cycle fractions."""
    base = tmpl_foot_off + 0.002 * spec.slope_deg
    return base - 0.035, base + 0.01


def _ankle_effects_deg(spec: TrialSpec, s_to: float) -> list:
    """Condition effects on the prosthetic ankle angle: (center, width, amplitude deg)."""
    psi, dv = spec.slope_deg, spec.speed_m_s - 0.62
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
            "D": [(0.06, 0.03, -3.0), (0.45, 0.08, -3.5), (s_to + 0.06, 0.05, 6.0), (0.85, 0.08, -5.0)],
        }[spec.set_name]
    elif spec.scheme == "continuous":
        fx += [(0.45, 0.08, 2.0), (0.30, 0.08, 1.0), (s_to + 0.05, 0.05, 3.0)]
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
        fx += [(0.35, 0.14, 9.0 + 2.0 * max(-psi, 0.0))]  # yielding knee, heavily flexed downslope
    return fx


def _variability_scale(spec: TrialSpec) -> float:
    return 2.5 if spec.scheme == "discrete" else 1.0   # section 3.3.4: larger SD with discrete


def _cycle_noise(rng, n_terms=3):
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
                 bump_width=0.06):
        self.curve, self.hs = curve, heel_strikes
        self.to, self.noise, self.amp = toe_off_s, noise, noise_amp_deg
        self.a = np.zeros(len(heel_strikes) - 1) if bump_a is None else bump_a
        self.b = np.zeros(len(heel_strikes) - 1) if bump_b is None else bump_b
        self.width = bump_width

    def locate(self, t):
        k = np.clip(np.searchsorted(self.hs, t, side="right") - 1, 0, len(self.hs) - 2)
        T = self.hs[k + 1] - self.hs[k]
        return k, (t - self.hs[k]) / T, T

    def _window(self, s, k):
        z = (s - self.to[k]) / self.width
        return np.exp(-0.5 * z**2), -z / self.width * np.exp(-0.5 * z**2)

    def angle_velocity_rad(self, t):
        """Return angle (rad) and angular velocity (rad/s) at capture times ``t``."""
        t = np.asarray(t, dtype=float)
        k, s, T = self.locate(t)
        w, dw = self._window(s, k)
        val = self.curve.value(s)
        der = self.curve.slope(s)
        nv = np.empty_like(s)
        nd = np.empty_like(s)
        for kk in np.unique(k):
            m = k == kk
            nv[m] = _noise_value(self.noise[kk], s[m], self.amp)
            nd[m] = _noise_slope(self.noise[kk], s[m], self.amp)
        val_deg = val + nv * (1 - w)
        der_deg = der + nd * (1 - w) - nv * dw
        angle = np.deg2rad(val_deg) + self.a[k] * w + self.b[k] * (s - self.to[k]) * T * w
        dangle_ds = np.deg2rad(der_deg) + self.a[k] * dw + self.b[k] * T * (w + (s - self.to[k]) * dw)
        return angle, dangle_ds / T


def _stance_force_shape(grf_BW, anterior_BW, pct, foot_off):
    """Return u grid, vertical (BW) and anterior (BW) stance shapes, zero at both ends."""
    u = np.linspace(0.0, 1.0, 2001)
    s = u * foot_off * 0.99
    vert = np.interp(s * 100.0, pct, grf_BW)
    ant = np.interp(s * 100.0, pct, anterior_BW)
    taper = np.clip((1.0 - u) / 0.07, 0.0, 1.0)
    taper = 3 * taper**2 - 2 * taper**3
    rise = np.clip(u / 0.025, 0.0, 1.0)
    rise = 3 * rise**2 - 2 * rise**3
    return u, vert * taper * rise, ant * taper * rise


def _crossing(u, f, level):
    """Last downward crossing of ``level`` by ``f(u)`` (linear interpolation)."""
    above = f >= level
    i = np.nonzero(above[:-1] & ~above[1:])[0][-1]
    return u[i] + (level - f[i]) / (f[i + 1] - f[i]) * (u[i + 1] - u[i])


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
    """
    subj = spec.subject
    mass, bw = subj.mass_kg, subj.mass_kg * G_M_S2
    leg_m = 0.53 * subj.height_m
    tmpl = _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * leg_m))
    pct = tmpl["pct"]
    s_to_p, s_to_i = _toe_off_fraction(tmpl["foot_off"], spec)
    s_ho = 0.40 - 0.004 * spec.slope_deg + 0.02

    has_capture = ("c3d" in spec.files) or ("treadmill" in spec.files)
    has_log = "controller_log" in spec.files
    n = spec.n_cycles
    T0 = _stride_time_s(spec.speed_m_s, subj)

    # ---- timing: cycles -m .. n + m - 1 around the analysed cycles 0 .. n-1
    pre = 6
    post = 4
    n_all = pre + n + post
    e = np.zeros(n_all)
    z = rng.normal(0.0, 1.0, n_all)
    for i in range(n_all):
        e[i] = (0.6 * e[i - 1] if i else 0.0) + np.sqrt(1 - 0.36) * z[i]
    T = T0 * (1.0 + 0.012 * e)
    first_frame = int(rng.integers(20, 90)) if "c3d" in spec.files else 1
    data_start = (first_frame - 1) / POINT_RATE_HZ
    hs0 = data_start + float(rng.uniform(0.3, 0.6))
    hs = np.concatenate([[0.0], np.cumsum(T)])
    hs = hs - hs[pre] + hs0                       # heel strikes of the prosthetic foot, capture clock
    cyc = np.arange(n_all) - pre                  # cycle numbers; 0 .. n-1 analysed
    data_end = hs[pre + n] + float(rng.uniform(0.3, 0.6))
    to_p = s_to_p + rng.normal(0.0, 0.004, n_all)
    asym = 0.5 + 0.012
    hs_other = hs[:-1] + (asym + rng.normal(0.0, 0.004, n_all)) * T
    stance_other = s_to_i + rng.normal(0.0, 0.004, n_all)

    # ---- prosthetic ankle: nominal curve, toe-off state targets
    warp_a = (tmpl["foot_off"] - s_to_p) / np.sin(2 * np.pi * s_to_p)
    ankle_curve = _Curve(_periodic_spline(pct, tmpl["ankle_angle_deg"]), warp_a, _ankle_effects_deg(spec, s_to_p))
    knee_curve = _Curve(_periodic_spline(pct, tmpl["knee_angle_deg"]), warp_a, _knee_effects_deg(spec))
    hip_curve = _Curve(_periodic_spline(pct, tmpl["hip_angle_deg"]), warp_a, [])
    limit_angle = float(np.deg2rad(ankle_curve.value(np.array([s_to_p]))[0]))
    limit_vel = float(np.deg2rad(ankle_curve.slope(np.array([s_to_p]))[0]) / T0)
    lam = spec.lyapunov_rate_per_cycle
    half = n // 2
    # the two halves start on opposite sides of the limit cycle, far from it against the noise
    sign = rng.choice([-1.0, 1.0], size=2)
    p_a = np.array([sign[0] * rng.uniform(0.03, 0.05), sign[1] * rng.uniform(0.2, 0.4)])
    p_b = np.array([-sign[0] * rng.uniform(0.03, 0.05), -sign[1] * rng.uniform(0.2, 0.4)])
    noise_sd = np.array([0.0008, 0.006])
    dev = np.zeros((n_all, 2))
    for i, k in enumerate(cyc):
        j, p = (k, p_a) if k < half else (k - half, p_b)
        dev[i] = np.exp(lam * j) * p + rng.normal(0.0, 1.0, 2) * noise_sd
    base_a = np.deg2rad(ankle_curve.value(to_p))
    base_v = np.deg2rad(ankle_curve.slope(to_p)) / T
    bump_a = limit_angle + dev[:, 0] - base_a
    bump_b = limit_vel + dev[:, 1] - base_v
    var = _variability_scale(spec)
    ankle = _Trajectory(ankle_curve, hs, to_p, [_cycle_noise(rng) for _ in range(n_all)], 0.5 * var, bump_a, bump_b)
    knee = _Trajectory(knee_curve, hs, to_p, [_cycle_noise(rng) for _ in range(n_all)], 0.8 * var)
    hip = _Trajectory(hip_curve, hs, to_p, [_cycle_noise(rng) for _ in range(n_all)], 0.5)
    # other (intact) leg: the template, half a cycle later, no condition effects
    other_curve = _Curve(_periodic_spline(pct, tmpl["ankle_angle_deg"]), (tmpl["foot_off"] - s_to_i) / np.sin(2 * np.pi * s_to_i), [])
    other_knee_curve = _Curve(_periodic_spline(pct, tmpl["knee_angle_deg"]), (tmpl["foot_off"] - s_to_i) / np.sin(2 * np.pi * s_to_i), [])
    other_hip_curve = _Curve(_periodic_spline(pct, tmpl["hip_angle_deg"]), (tmpl["foot_off"] - s_to_i) / np.sin(2 * np.pi * s_to_i), [])
    hs_o_ext = np.append(hs_other, hs_other[-1] + T[-1])
    other = {
        "ankle": _Trajectory(other_curve, hs_o_ext, stance_other, [_cycle_noise(rng) for _ in range(n_all)], 0.5),
        "knee": _Trajectory(other_knee_curve, hs_o_ext, stance_other, [_cycle_noise(rng) for _ in range(n_all)], 0.8),
        "hip": _Trajectory(other_hip_curve, hs_o_ext, stance_other, [_cycle_noise(rng) for _ in range(n_all)], 0.5),
    }

    # ---- ground reaction forces per foot (noise free), analog clock
    u, vert, ant = _stance_force_shape(tmpl["grf_vertical_BW"], tmpl["grf_anterior_BW"], pct, tmpl["foot_off"])
    amp_p = {"continuous": 0.97, "discrete": 0.90}.get(spec.scheme, 0.93)
    feet = {}
    for name, strikes, stance_frac, amp in (("prosthetic", hs[:-1], to_p, amp_p), ("other", hs_other, stance_other, 1.02)):
        events = []
        for i in range(n_all):
            a = amp * (1.0 + rng.normal(0.0, 0.02))
            ustar = _crossing(u, a * vert, TOE_OFF_FRACTION_BW)
            contact = stance_frac[i] * T[i] / ustar
            events.append((strikes[i], strikes[i] + stance_frac[i] * T[i], contact, a))
        feet[name] = events

    side_p = subj.device_side or "right"
    side_o = "left" if side_p == "right" else "right"
    belt_of = {"left": 1, "right": 2}                   # belt 1 = left, as in the Nexus treadmill file
    truth = {
        "subject": subj.id,
        "trial": spec.trial_id,
        "study": spec.study,
        "scheme": spec.scheme,
        "conditions": dict(spec.conditions),
        "clock": "capture" if has_capture else "controller",
        "n_cycles": n,
        "prosthetic_side": side_p,
        "prosthetic_belt": belt_of[side_p] if has_capture else None,
        "stride_time_mean_s": T0,
        "toe_off_rule": "vertical GRF of the foot below 10 % body weight (noise-free force)",
    }

    # ---- controller log
    offset = float(rng.uniform(2.0, 6.0)) if (has_log and has_capture) else 0.0
    log_span = None
    if has_log:
        log_start = -offset if has_capture else hs[pre] - float(rng.uniform(1.5, 3.0))
        log_end = (data_end if has_capture else hs[pre + n]) + float(rng.uniform(0.5, 1.5))
        n_log = int(np.floor((log_end - log_start) * CONTROLLER_RATE_HZ))
        t_ctrl = np.arange(n_log) / CONTROLLER_RATE_HZ
        t_cap = t_ctrl + log_start
        if not has_capture:
            offset = 0.0
        log_span = (log_start, log_end)
        detect = np.ceil((hs + HEEL_STRIKE_LATENCY_S - log_start) * CONTROLLER_RATE_HZ) / CONTROLLER_RATE_HZ + log_start
        kd = np.clip(np.searchsorted(detect, t_cap + 1e-9, side="right") - 1, 0, len(detect) - 2)
        est = np.where(kd > 0, detect[kd] - detect[np.maximum(kd - 1, 0)], T0)
        phase = np.clip((t_cap - detect[kd]) / est, 0.0, 1.0)
        phase = np.where(t_cap < detect[0], 1.0, phase)
        phase = np.round(phase, 6)
        k_phys, s_phys, T_phys = ankle.locate(t_cap)
        heel = ((t_cap >= detect[kd]) & (t_cap < hs[kd] + s_ho * T[np.minimum(kd, n_all - 1)])).astype(int)
        log = {"time_s": t_ctrl, "phase": phase}
        columns = {}
        ang = {"ankle": ankle.angle_velocity_rad(t_cap), "knee": knee.angle_velocity_rad(t_cap)}
        for joint in spec.joints:
            K, D, ref = _controller_parameters(spec, joint, phase, ankle_curve, knee_curve)
            theta, omega = np.round(ang[joint][0], 6), np.round(ang[joint][1], 5)
            K, D, ref = np.round(K, 4), np.round(D, 5), np.round(ref, 6)
            tau = published.impedance_torque_Nm(theta, omega, stiffness_Nm_per_rad=K, damping_Nms_per_rad=D,
                                                 ref_angle_rad=ref)
            columns[joint] = (theta, omega, tau, K, D, ref)
        log["state"] = _controller_state(spec, phase)
        log["heel_contact"] = heel
        for joint, (theta, omega, tau, K, D, ref) in columns.items():
            log[f"{joint}_angle_rad"] = theta
            log[f"{joint}_velocity_rad_s"] = omega
            log[f"{joint}_torque_Nm"] = tau
            log[f"{joint}_stiffness_Nm_per_rad"] = K
            log[f"{joint}_damping_Nms_per_rad"] = D
            log[f"{joint}_ref_angle_rad"] = ref
        result_log = log
        # per-cycle truth from the generating law
        theta, omega, tau = columns["ankle"][:3]
        power_W_per_kg = joint_power_W(tau, omega) / mass
        per_cycle = []
        for i in range(pre, pre + n):
            m = (t_cap >= hs[i]) & (t_cap < hs[i + 1])
            st = m & (t_cap < hs[i] + to_p[i] * T[i])
            per_cycle.append({
                "cycle": int(cyc[i]),
                "peak_ankle_power_W_per_kg": float(power_W_per_kg[m].max()) if m.any() else None,
                "peak_dorsiflexion_deg": float(np.rad2deg(theta[st].max())) if st.any() else None,
            })
        truth["controller"] = {
            "time_offset_s": offset if has_capture else None,
            "time_offset_definition": "controller-log time minus capture (C3D / treadmill) time",
            "log_start_capture_s": log_start if has_capture else None,
            "heel_strike_latency_s": HEEL_STRIKE_LATENCY_S,
            "heel_contact": "1 from the detected heel strike until heel off",
            "per_cycle_from": "controller-log samples (200 Hz), power = torque x (-velocity) / mass",
            "cycles": per_cycle,
        }
    else:
        result_log = None

    # ---- events: capture clock, or the log's clock (time_s) for controller-only trials
    def _foot_events(foot):
        return [(float(a), float(b)) for a, b, _, _ in feet[foot]]

    lo, hi = (data_start, data_end) if has_capture else (log_span if log_span else (hs[0], hs[-1]))
    zero = lo if (has_log and not has_capture) else 0.0   # internal time of the log's time_s = 0
    truth["window_s"] = [lo - zero, hi - zero]
    ev = {}
    for foot, side in (("prosthetic", side_p), ("other", side_o)):
        strikes = [a - zero for a, _ in _foot_events(foot) if lo <= a <= hi]
        offs = [b - zero for _, b in _foot_events(foot) if lo <= b <= hi]
        ev[side] = {"heel_strike_s": strikes, "toe_off_s": offs}
    truth["events"] = ev
    truth["analysed_cycles"] = [
        {"cycle": int(cyc[i]), "heel_strike_s": float(hs[i] - zero),
         "toe_off_s": float(feet["prosthetic"][i][1] - zero),
         "next_heel_strike_s": float(hs[i + 1] - zero), "half": "A" if cyc[i] < half else "B"}
        for i in range(pre, pre + n)
    ]
    truth["lyapunov"] = {
        "rate_per_cycle": lam,
        "state": ["ankle_angle_rad", "ankle_velocity_rad_s"],
        "at": "prosthetic toe-off (10 % BW crossing)",
        "halves": {"A": [0, half - 1], "B": [half, n - 1]},
        "limit_state": [limit_angle, limit_vel],
        "perturbation_A": p_a.tolist(),
        "perturbation_B": p_b.tolist(),
        "noise_sd": noise_sd.tolist(),
        "toe_off_states": [[float(limit_angle + dev[i, 0]), float(limit_vel + dev[i, 1])] for i in range(pre, pre + n)],
        "model": "state_k = limit + exp(rate * j) * p_half + noise, j = index of the cycle within its half",
        "rate_per_second": lam / T0,
    }

    out = SimulatedTrial(spec=spec, controller_log=result_log, truth=truth)
    if has_capture:
        out.treadmill, out.c3d = _capture(spec, rng, feet, side_p, belt_of, data_start, data_end, first_frame,
                                          ankle, knee, hip, other, bw, mass, result_log, offset, log_span, T0)
        model_truth = out.c3d.pop("truth") if out.c3d is not None else None
        if model_truth is not None:
            truth["model_outputs"] = model_truth
    return out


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


def _foot_forces(events, t, bw, u, vert, ant, speed, lateral_m):
    """Force (n, 3) in the treadmill frame and CoP (n, 2) of one foot, noise free."""
    F = np.zeros((len(t), 3))
    cop = np.zeros((len(t), 2))
    for hs, _, contact, amp in events:
        m = (t >= hs) & (t < hs + contact)
        if not m.any():
            continue
        uu = (t[m] - hs) / contact
        F[m, 2] = amp * np.interp(uu, u, vert) * bw
        F[m, 0] = amp * np.interp(uu, u, ant) * bw
        F[m, 1] = -np.sign(lateral_m) * 0.04 * bw * np.sin(np.pi * uu)
        cop[m, 0] = 0.20 - speed * (t[m] - hs) + 0.18 * uu
        cop[m, 1] = lateral_m
    return F, cop


def _capture(spec, rng, feet, side_p, belt_of, data_start, data_end, first_frame, ankle, knee, hip, other, bw,
             mass, log, offset, log_span, T0):
    subj = spec.subject
    n_frames = int(np.floor((data_end - data_start) * POINT_RATE_HZ))
    ratio = int(ANALOG_RATE_HZ / POINT_RATE_HZ)
    t_an = data_start + np.arange(n_frames * ratio) / ANALOG_RATE_HZ
    t_pt = data_start + np.arange(n_frames) / POINT_RATE_HZ
    u, vert, ant = _stance_force_shape(
        _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * 0.53 * subj.height_m))["grf_vertical_BW"],
        _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * 0.53 * subj.height_m))["grf_anterior_BW"],
        template()["pct_gait_cycle"].unique().astype(float),
        _template_curves(spec.speed_m_s / np.sqrt(G_M_S2 * 0.53 * subj.height_m))["foot_off"],
    )
    side_o = "left" if side_p == "right" else "right"
    lateral = {"left": 0.12, "right": -0.12}
    belt = {}
    for foot, side in (("prosthetic", side_p), ("other", side_o)):
        F, cop = _foot_forces(feet[foot], t_an, bw, u, vert, ant, spec.speed_m_s, lateral[side])
        belt[belt_of[side]] = (F, cop)
    n_an = len(t_an)
    recorded = {}
    for b in (1, 2):
        F, cop = belt[b]
        Fo = belt[3 - b][0]
        y_center = 0.25 if b == 1 else -0.25
        r = np.column_stack([cop[:, 0], cop[:, 1] - y_center, np.zeros(n_an)])
        M = np.cross(r, F)
        Frec = F + 0.002 * Fo + rng.uniform(-6.0, 6.0, 3) + rng.normal(0.0, [0.8, 0.8, 1.0], (n_an, 3))
        Mrec = M + rng.uniform(-1.0, 1.0, 3) + rng.normal(0.0, 0.3, (n_an, 3))
        recorded[b] = (Frec, Mrec, F, cop)
    treadmill = None
    if "treadmill" in spec.files:
        treadmill = {"time_s": t_an - data_start}
        for b in (1, 2):
            Frec, Mrec = recorded[b][:2]
            for j, ax in enumerate("xyz"):
                treadmill[f"belt{b}_F{ax}_N"] = Frec[:, j]
            for j, ax in enumerate("xyz"):
                treadmill[f"belt{b}_M{ax}_Nm"] = Mrec[:, j]
    c3d = None
    if "c3d" in spec.files:
        from gaitstats.simulate.c3d_writer import plate_analog_channels

        channels = []
        for b in (1, 2):
            F, cop = recorded[b][2], recorded[b][3]
            # lab frame of the C3D: walking towards -y, left = +x, z up
            F_lab_rec = np.column_stack([recorded[b][0][:, 1], -recorded[b][0][:, 0], recorded[b][0][:, 2]])
            cop_lab = np.column_stack([cop[:, 1] * 1000.0, -cop[:, 0] * 1000.0, np.zeros(n_an)])
            cop_lab[F[:, 2] <= 0, 0] = 250.0 if b == 1 else -250.0
            ch = plate_analog_channels(F_lab_rec, cop_lab, np.zeros(n_an), plate_index=b - 1)
            channels.append(ch)
        extra = {}
        if spec.sync_channel and log is not None:
            detect_cap = log["time_s"][np.nonzero(np.diff(log["phase"]) < -0.5)[0] + 1] + log_span[0]
            sync = np.zeros(n_an)
            for d in detect_cap:
                sync[(t_an >= d - 1e-9) & (t_an < d + 0.05 - 1e-9)] = 5.0
            sync = sync + rng.normal(0.0, 0.005, n_an)
            extra["Voltage.Sync"] = (sync, "V")
        markers = _markers(spec, t_pt, ankle, knee, hip, other, side_p)
        events = []
        for foot, side in (("prosthetic", side_p), ("other", side_o)):
            ctx = side.capitalize()
            for hs_t, to_t, _, _ in feet[foot]:
                for label, tt in (("Foot Strike", hs_t), ("Foot Off", to_t)):
                    if data_start <= tt < data_start + n_frames / POINT_RATE_HZ:
                        events.append((ctx, label, round(tt * POINT_RATE_HZ) / POINT_RATE_HZ))
        model = None
        model_truth = None
        if spec.scheme == "passive":
            model, model_truth = _passive_model_outputs(spec, t_pt, ankle, knee, feet["prosthetic"], side_p, mass, bw,
                                                        u, vert)
        c3d = {
            "first_frame": first_frame, "n_frames": n_frames, "markers_mm": markers, "model_outputs": model,
            "plate_channels": channels, "extra_analogs": extra, "events": events, "truth": model_truth,
        }
    return treadmill, c3d


def _markers(spec, t, ankle, knee, hip, other, side_p):
    """Heel, toe, ankle and knee markers (mm) of both legs from a planar leg model."""
    H = spec.subject.height_m
    thigh, shank = 0.245 * H, 0.246 * H
    hip_z = 0.53 * H
    out = {}
    side_o = "left" if side_p == "right" else "right"
    for side, joints in ((side_p, (ankle, knee, hip)), (side_o, (other["ankle"], other["knee"], other["hip"]))):
        a = joints[0].angle_velocity_rad(t)[0]
        k = joints[1].angle_velocity_rad(t)[0]
        h = joints[2].angle_velocity_rad(t)[0]
        thigh_ang = h                       # forward rotation from vertical
        shank_ang = h - k
        knee_p = np.column_stack([thigh * np.sin(thigh_ang), hip_z - thigh * np.cos(thigh_ang)])
        ank_p = knee_p + np.column_stack([shank * np.sin(shank_ang), -shank * np.cos(shank_ang)])
        foot_ang = shank_ang - a            # foot orientation: 0 = flat when shank vertical
        heel_p = ank_p + np.column_stack([-0.05 * np.cos(foot_ang), -0.06 + 0.05 * np.sin(foot_ang)])
        toe_p = ank_p + np.column_stack([0.15 * np.cos(foot_ang), -0.06 - 0.15 * np.sin(foot_ang)])
        x_lat = 0.12 if side == "left" else -0.12
        prefix = "L" if side == "left" else "R"
        for name, p, dx in (("KNE", knee_p, 0.05), ("ANK", ank_p, 0.035), ("HEE", heel_p, 0.0), ("TOE", toe_p, 0.0)):
            lab = np.column_stack([np.full(len(t), (x_lat + np.sign(x_lat) * dx) * 1000.0), -p[:, 0] * 1000.0,
                                   p[:, 1] * 1000.0 + 60.0])
            out[f"{prefix}{name}"] = np.round(lab, 3)
    return dict(sorted(out.items()))


def _passive_model_outputs(spec, t, ankle, knee, events, side_p, mass, bw, u, vert):
    """Plug-in Gait style angles, moments and powers of the passive prosthesis (sagittal)."""
    a, da = ankle.angle_velocity_rad(t)
    k, dk = knee.angle_velocity_rad(t)
    load = np.zeros(len(t))
    for hs, _, contact, amp in events:
        m = (t >= hs) & (t < hs + contact)
        load[m] = amp * np.interp((t[m] - hs) / contact, u, vert)
    # passive foot: a spring about -3 deg, loaded in proportion to the vertical force
    ankle_m = 5.5 * mass * (a - np.deg2rad(-3.0)) * np.clip(load, 0.0, 1.2)
    # hydraulic microprocessor knee: damping resists flexion velocity, stiffer in stance
    d_k = np.where(load > 0.05, 4.0 + 0.3 * max(-spec.slope_deg, 0.0), 0.4)
    knee_m = d_k * dk
    ankle_p = joint_power_W(ankle_m, da)
    knee_p = joint_power_W(knee_m, dk)
    pre = "R" if side_p == "right" else "L"
    z = np.zeros(len(t))

    def vec(x, total=False):
        return np.round(np.column_stack([x, z, x if total else z]), 4)

    model = {
        "ANGLES": {f"{pre}AnkleAngles": vec(np.rad2deg(a)), f"{pre}KneeAngles": vec(np.rad2deg(k))},
        "MOMENTS": {f"{pre}AnkleMoment": vec(ankle_m * 1000.0), f"{pre}KneeMoment": vec(knee_m * 1000.0)},
        "POWERS": {f"{pre}AnklePower": vec(ankle_p, True), f"{pre}KneePower": vec(knee_p, True)},
    }
    cycles = []
    for hs, to, _contact, _ in events:
        nxt = [e[0] for e in events if e[0] > hs]
        if not nxt:
            continue
        m = (t >= hs) & (t < nxt[0])
        st = m & (t < to)
        if m.sum() < 10 or t[m][0] - hs > 0.02 or nxt[0] > t[-1]:
            continue
        cycles.append({"heel_strike_s": float(hs),
                       "peak_ankle_power_W_per_kg": float(ankle_p[m].max() / mass),
                       "peak_dorsiflexion_deg": float(np.rad2deg(a[st].max()))})
    return model, {"per_cycle_from": "C3D model outputs (100 Hz)", "cycles": cycles,
                   "ankle_moment_model": "5.5 N*m/rad/kg x (theta + 3 deg) x vertical GRF / BW",
                   "knee_moment_model": "damping 4 N*m*s/rad in stance (+0.3 per deg downslope), 0.4 in swing"}
