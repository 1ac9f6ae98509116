"""Simulated knee-brace study in the raw-data format (docs/raw-data.md), with its ground truth.

The study of thesis chapter 5: each participant wore four knee braces, a
Control compression sleeve and the same sleeve with a single-axis (SA), a
predefined-centrode polycentric (PPC) or a self-aligning polycentric (PSC)
mechanism (§5.4.1).  After the fit, the top and bottom strap forces ``f0`` were
recorded; the constrained braces were fitted within 1 N of each other and the
Control brace, fitted to comfort, read lower (§5.4.1).  A trial was 20 leg
raises, 7 min of treadmill walking at 1.23 m/s and another 20 leg raises, with
the strap forces logged at 90 Hz; the brace migration was measured after the
trial (§5.4.2).  The group result (§5.5, figure 5.8) is that PSC migrated least
and PPC loaded the straps most.

:func:`write_brace_study` writes one folder per participant with
``subject.yaml`` and ``brace/<trial>.csv.gz``, and a JSON file per trial with the
values the analysis should recover.  **The walking bout is shortened** to
``walking_s`` (default 60 s instead of the thesis' 7 min) to keep the files
small; the truth files record both durations.

What is simulated, and which numbers are assumptions (not thesis results):

* participants 1-10 are those of table A.4 (``gaitstats/data/brace_participants.csv``);
  participants 11 and up are drawn from the ranges of that table;
* strap force = fit force + leg-raise and stride loading + slight linear drift +
  white sensor noise whose SD grows with the load, quantised to 0.01 N;
* a leg raise is a raised-cosine load of 2.4-3.2 s; a stride has a small
  loading-response and a larger swing-flexion bump; stride time is
  ``0.75 * height_m / 1.23 m/s`` (an assumed stride length of 0.75 body heights)
  with 2 % stride-to-stride variation; walking loads are 45-65 % of the largest
  leg-raise load, so the trial's peak falls in a leg raise;
* the brace effects of the ten participants of the thesis are built so that the
  study's statistics are those section 5.5 reports (:data:`_DESIGN`,
  :func:`_designed_study`): brace levels in the direction of figure 5.8 (assumed
  magnitudes), difference scores whose paired t-tests have the published LSD p-values
  and whose RM-ANOVA has the published p; participants 11 and up are drawn around the
  assumed group means (:data:`_FORCE_NORM_MEAN`, :data:`_MIGRATION_NORM_MEAN`).

Randomness comes from :class:`numpy.random.SeedSequence` children of ``seed``
keyed by participant and trial (``spawn_key``), so a participant's data do not
depend on how many participants are written, and regeneration is byte-identical
(gzip with ``mtime=0`` and no file name, fixed number formats, YAML and JSON
written in a fixed key order).
"""

from __future__ import annotations

import csv
import gzip
import io
import json
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from gaitstats.metrics.brace import peak_strap_force

__all__ = ["BRACES", "RATE_HZ", "WALKING_SPEED_M_S", "load_participants", "study_participants", "write_brace_study"]

#: Braces in the order the thesis tested them (Control first, §5.4.2).
BRACES = ("Control", "SA", "PPC", "PSC")
#: Logger rate, Hz (thesis §5.4.1).
RATE_HZ = 90.0
#: Treadmill speed, m/s (thesis §5.4.2).
WALKING_SPEED_M_S = 1.23
#: Leg raises before and after walking (thesis §5.4.2).
N_LEG_RAISES = 20
#: Walking time of the thesis protocol, s (7 min, §5.4.2).
THESIS_WALKING_S = 420.0
#: Low-pass used for the filtered truth, as in the analysis (thesis §5.4.2, config filter.brace_force).
_FILTER = {"cutoff_hz": 10.0, "order": 2}

# Assumed group means of the normalised peak force F* = (f* - f0) / f0 per brace, (top, bottom).
# Direction as in figure 5.8 (PPC highest at both straps; PSC below PPC); magnitudes are not from the thesis.
_FORCE_NORM_MEAN = {"Control": (0.45, 0.55), "SA": (0.85, 0.95), "PPC": (1.35, 1.55), "PSC": (0.95, 1.00)}
_FORCE_NORM_SD = 0.20  # within-participant spread of F* around the brace mean
_FORCE_SUBJECT_SD = 0.15  # log-SD of a participant factor scaling all of that participant's F*
# Assumed group means of M_i = (m_i - m_Control) / m_Control (figure 5.8: PSC least, SA below PPC).
_MIGRATION_NORM_MEAN = {"SA": 0.90, "PPC": 1.20, "PSC": 0.25}
_MIGRATION_NORM_SD = 0.40
_MIGRATION_SUBJECT_SD = 0.15
_CONTROL_MIGRATION_MM = (4.0, 9.0)  # uniform range; below the 1 cm refit threshold of §5.4.2
_CONTROL_PEAK_FRACTION_RANGE = (0.60, 0.95)  # Control's peak force / the lowest constrained brace's

# The thesis's ten participants (table A.4) are not drawn around the means above: their values are built
# so that the study's statistics come out as section 5.5 reports them (see _designed_study).  Per metric:
# the brace levels above; the published paired LSD p-values (section 5.5; paired t-tests, df = 9); the
# published one-way RM-ANOVA p (statsmodels, uncorrected). A pair the thesis calls "not significant"
# without a value gets the p listed here as an assumption, or, when the others fix it, what the ANOVA
# leaves (solved). Pairs: A = SA - PPC, B = PPC - PSC, C = SA - PSC.
_DESIGN = {
    "migration": {"levels": {"SA": 0.90, "PPC": 1.20, "PSC": 0.25}, "p_pairs": {"C": 0.022, "B": 0.007},
                  "p_anova": 0.0043, "solved": "A"},                       # A: "not significant"
    "top": {"levels": {"SA": 0.85, "PPC": 1.35, "PSC": 0.95}, "p_pairs": {"A": 0.004, "C": 0.30},
            "p_anova": 0.007, "solved": "B"},                              # C 0.30: an assumption (n.s.)
    "bottom": {"levels": {"SA": 0.95, "PPC": 1.55, "PSC": 1.00}, "p_pairs": {"A": 0.016, "B": 0.005},
               "p_anova": 0.0029, "solved": "C"},                          # C: "not significant"
}
#: Between-participant SD of a metric's PSC level (sets the spread of the bars; an assumption).
_DESIGN_SUBJECT_SD = 0.25
#: Participants whose values are designed (the study of the thesis); later ones are drawn.
_N_DESIGNED = 10

# Sensor model (assumptions): noise SD = base + per_N * force; drift over the trial ~ N(0, sd).
_NOISE_BASE_N = 0.15
_NOISE_PER_N = 0.01
_DRIFT_SD_N = 0.4

_QUIET_START_S, _QUIET_GAP_S, _QUIET_END_S = 5.0, 4.0, 3.0  # rest before, between and after the parts
_ROW_FORMAT = "%.4f,%.2f,%.2f\n"  # time to 0.1 ms, forces to 0.01 N
_QUANTIZATION_N = 0.01  # force resolution of _ROW_FORMAT
_CSV_HEADER = "time_s,strap_top_N,strap_bottom_N\n"

# Fit forces (assumptions): constrained braces share a base fit force per strap, drawn uniformly (N);
# Control, fitted to comfort, reads this factor of it (§5.4.1: lower, >= 10.5 N).
_FIT_TOP_RANGE_N = (18.0, 38.0)
_FIT_BOTTOM_RANGE_N = (15.0, 32.0)
_CONTROL_FIT_FACTOR_RANGE = (0.7, 0.9)
_FIT_SPREAD_N = 0.5  # constrained braces within +-0.5 N of the base: within 1 N of each other (§5.4.1)
_FORCE_NORM_MIN = 0.15  # smallest normalised peak force F* drawn
_MIGRATION_NORM_MIN = -0.8  # smallest normalised migration M drawn (no brace below 20 % of Control)

# Leg raises (assumptions): period of one raise drawn per trial, each raise varies around it.
_LEG_RAISE_PERIOD_RANGE_S = (2.4, 3.2)
_LEG_RAISE_PERIOD_CV = 0.05  # relative SD of one raise's duration
_LEG_RAISE_PAUSE_RANGE_S = (0.6, 1.0)  # rest between raises, uniform
_LEG_RAISE_SHORTFALL_RANGE = (0.03, 0.12)  # a raise reaches 1 - this fraction of the largest load

# Walking (assumptions): stride length 0.75 body heights, 2 % stride-time variation.
_STRIDE_LENGTH_PER_HEIGHT = 0.75
_STRIDE_TIME_CV = 0.02
_WALK_RAMP_S = 2.0  # raised-cosine ramp of the walking load at the start and end of the bout
_WALK_LOAD_FRACTION_RANGE = (0.45, 0.65)  # walking load as a fraction of the largest leg-raise load
_STRIDE_GAIN_SD = 0.05  # stride-to-stride relative SD of the walking load ...
_STRIDE_GAIN_RANGE = (0.85, 1.15)  # ... clipped to this range
# Stride loading shape (stride fractions): loading response of half height, then swing flexion.
_LOADING_RESPONSE_PHASE, _LOADING_RESPONSE_WIDTH, _LOADING_RESPONSE_HEIGHT = 0.12, 0.05, 0.5
_SWING_FLEXION_WIDTH = 0.07
# Stride phase of the swing-flexion peak per strap (the bottom strap peaks slightly later).
_SWING_PEAK_PHASE = {"top": 0.72, "bottom": 0.75}

# SeedSequence spawn-key streams under (participant number, stream, ...).
_STREAM_PARTICIPANT, _STREAM_EFFECTS, _STREAM_TRIAL, _STREAM_DESIGN = 0, 1, 2, 3


# --------------------------------------------------------------------------- participants


def load_participants() -> list[dict]:
    """Return the ten participants of thesis table A.4 (from ``gaitstats/data/brace_participants.csv``).

    Returns
    -------
    list of dict
        Keys ``participant`` (1-10), ``subject`` (BR01-BR10), ``sex``, ``age_years``,
        ``height_m``, ``mass_kg``, ``bmi_kg_per_m2``, ``knee_width_m``.
    """
    text = resources.files("gaitstats").joinpath("data", "brace_participants.csv").read_text(encoding="utf-8")
    rows = csv.DictReader(line for line in text.splitlines() if line and not line.startswith("#"))
    out = []
    for row in rows:
        out.append(
            {
                "participant": int(row["participant"]),
                "subject": row["subject"],
                "sex": row["sex"],
                "age_years": int(row["age_years"]),
                "height_m": float(row["height_m"]),
                "mass_kg": float(row["mass_kg"]),
                "bmi_kg_per_m2": float(row["bmi_kg_per_m2"]),
                "knee_width_m": float(row["knee_width_m"]),
            }
        )
    return out


def _extra_participant(number: int, *, seed: int, table: list[dict]) -> dict:
    """Draw participant ``number`` (> 10) uniformly from the ranges of table A.4."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(number, _STREAM_PARTICIPANT)))

    def span(key):
        values = [p[key] for p in table]
        return min(values), max(values)

    height_m = round(float(rng.uniform(*span("height_m"))), 3)
    mass_kg = round(float(rng.uniform(*span("mass_kg"))), 1)
    lo, hi = span("age_years")
    n_male = sum(p["sex"] == "M" for p in table)
    return {
        "participant": number,
        "subject": f"BR{number:02d}",
        "sex": "M" if rng.uniform() < n_male / len(table) else "F",
        "age_years": int(rng.integers(lo, hi + 1)),
        "height_m": height_m,
        "mass_kg": mass_kg,
        "bmi_kg_per_m2": round(mass_kg / height_m**2, 1),
        "knee_width_m": round(float(rng.uniform(*span("knee_width_m"))), 3),
    }


def study_participants(n_participants: int, *, seed: int) -> list[dict]:
    """Return the participants of a simulated study of ``n_participants``.

    Parameters
    ----------
    n_participants : int
        Number of participants, >= 1.
    seed : int
        Entropy of the random draws (used only for participants beyond the ten of table A.4).

    Returns
    -------
    list of dict
        The first ``min(n_participants, 10)`` are table A.4 (:func:`load_participants`);
        participant ``k > 10`` (subject ``BRk``) has sex, age, height, mass and knee
        width drawn uniformly within the ranges of that table (male with the table's
        7/10 probability), from a random stream that depends only on ``seed`` and ``k``.
    """
    for name, value in (("seed", seed), ("n_participants", n_participants)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise TypeError(f"{name} must be an integer, not {type(value).__name__}")
    if n_participants < 1:
        raise ValueError(f"n_participants must be at least 1; got {n_participants}")
    table = load_participants()
    return [
        table[k - 1] if k <= len(table) else _extra_participant(k, seed=int(seed), table=table)
        for k in range(1, int(n_participants) + 1)
    ]


# --------------------------------------------------------------------------- brace effects


def _pair_sds(design: dict, n: int) -> dict:
    """SDs of the three difference scores that give the design's paired t-tests and RM-ANOVA F.

    With k = 3 conditions the RM-ANOVA's F is ``n * sum(mean_d**2) / sum(sd_d**2)`` over the
    three pairwise differences d (the interaction SS is a third of their summed SS), and each
    paired t is ``mean_d * sqrt(n) / sd_d``: the given p-values fix two SDs, the ANOVA the third.
    """
    from scipy import stats

    levels = design["levels"]
    means = {"A": levels["SA"] - levels["PPC"], "B": levels["PPC"] - levels["PSC"], "C": levels["SA"] - levels["PSC"]}
    sds = {pair: abs(means[pair]) * math.sqrt(n) / float(stats.t.ppf(1 - p / 2, n - 1))
           for pair, p in design["p_pairs"].items()}
    f_target = float(stats.f.ppf(1 - design["p_anova"], 2, 2 * (n - 1)))
    rest = n * sum(m * m for m in means.values()) / f_target - sum(v * v for v in sds.values())
    if rest <= 0:  # pragma: no cover - a design error, not data
        raise ValueError(f"brace design {design}: the ANOVA p cannot be reached with these pair p-values")
    sds[design["solved"]] = math.sqrt(rest)
    return means, sds


def _designed_study(seed: int) -> dict:
    """{participant number: {brace: {"top", "bottom", "migration"}}} for the first ten participants.

    Each metric's difference scores have exactly the means and SDs of :func:`_pair_sds`
    (random directions from ``seed``, orthogonalised), on top of a participant level, so the
    paired LSD tests and the RM-ANOVA of the simulated values have the published p-values;
    what the analysis then measures differs from them only by the signal model's noise.
    """
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0, _STREAM_DESIGN)))
    n = _N_DESIGNED
    out = {number: {brace: {} for brace in BRACES[1:]} for number in range(1, n + 1)}
    for metric, design in _DESIGN.items():
        means, sds = _pair_sds(design, n)
        raw = rng.normal(size=(3, n))
        basis = np.linalg.qr(np.column_stack([np.ones(n), raw.T]))[0][:, 1:]  # orthonormal, zero mean
        basis *= math.sqrt(n - 1) * np.sign(np.diag(basis.T @ raw.T))          # sample SD 1, seeded sign
        rho = (sds["C"] ** 2 - sds["A"] ** 2 - sds["B"] ** 2) / (2 * sds["A"] * sds["B"])
        d_a = means["A"] + sds["A"] * basis[:, 0]
        d_b = means["B"] + sds["B"] * (rho * basis[:, 0] + math.sqrt(1 - rho * rho) * basis[:, 1])
        psc = design["levels"]["PSC"] + _DESIGN_SUBJECT_SD * basis[:, 2]
        for i, number in enumerate(range(1, n + 1)):
            values = {"PSC": psc[i], "PPC": psc[i] + d_b[i], "SA": psc[i] + d_b[i] + d_a[i]}
            for brace, value in values.items():
                out[number][brace][metric] = float(value)
    return out


def _brace_effects(number: int, *, seed: int) -> dict:
    """Draw one participant's fit forces, normalised peak forces and migrations per brace."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(number, _STREAM_EFFECTS)))
    # Fit forces of the constrained braces, N; Control, fitted to comfort, reads lower (§5.4.1): >= 10.5 N.
    base_top, base_bottom = float(rng.uniform(*_FIT_TOP_RANGE_N)), float(rng.uniform(*_FIT_BOTTOM_RANGE_N))
    control_factor = float(rng.uniform(*_CONTROL_FIT_FACTOR_RANGE))
    force_factor = float(np.exp(rng.normal(0.0, _FORCE_SUBJECT_SD)))
    migration_shift = float(rng.normal(0.0, _MIGRATION_SUBJECT_SD))
    m_control = round(float(rng.uniform(*_CONTROL_MIGRATION_MM)), 1)
    design = _designed_study(seed)[number] if number <= _N_DESIGNED else None
    out = {}
    for brace in BRACES:
        if brace == "Control":
            f0 = (base_top * control_factor, base_bottom * control_factor)
        else:  # constrained braces fitted within +-1 N of each other (§5.4.1): +-0.5 N about a common value
            f0 = (base_top + rng.uniform(-_FIT_SPREAD_N, _FIT_SPREAD_N),
                  base_bottom + rng.uniform(-_FIT_SPREAD_N, _FIT_SPREAD_N))
        norm = tuple(
            max(_FORCE_NORM_MIN, force_factor * mean + float(rng.normal(0.0, _FORCE_NORM_SD)))
            for mean in _FORCE_NORM_MEAN[brace]
        )
        designed = design.get(brace) if design else None
        if designed:
            norm = (max(_FORCE_NORM_MIN, designed["top"]), max(_FORCE_NORM_MIN, designed["bottom"]))
        if brace == "Control":
            migration_mm = m_control
        else:
            migration_norm = max(
                _MIGRATION_NORM_MIN,
                _MIGRATION_NORM_MEAN[brace] + migration_shift + float(rng.normal(0.0, _MIGRATION_NORM_SD)),
            )
            if designed:
                migration_norm = max(_MIGRATION_NORM_MIN, designed["migration"])
            migration_mm = round(m_control * (1.0 + migration_norm), 1)
        out[brace] = {
            "f0_top_N": round(float(f0[0]), 1),
            "f0_bottom_N": round(float(f0[1]), 1),
            "force_top_norm_target": float(norm[0]),
            "force_bottom_norm_target": float(norm[1]),
            "migration_mm": float(migration_mm),
        }
    _keep_control_lowest(out, rng)
    return out


def _keep_control_lowest(effects: dict, rng) -> None:
    """Control, fitted to comfort without a mechanism, reads the lowest peak force of the four braces
    at both straps (section 5.4.1): its peak is drawn as a fraction of the lowest constrained brace's."""
    control = effects["Control"]
    for strap in ("top", "bottom"):
        lowest = min(e[f"f0_{strap}_N"] * (1.0 + e[f"force_{strap}_norm_target"])
                     for brace, e in effects.items() if brace != "Control")
        peak = float(rng.uniform(*_CONTROL_PEAK_FRACTION_RANGE)) * lowest
        control[f"force_{strap}_norm_target"] = max(_FORCE_NORM_MIN, peak / control[f"f0_{strap}_N"] - 1.0)


# --------------------------------------------------------------------------- signals


def _raised_cosine(tau: np.ndarray) -> np.ndarray:
    """0 -> 1 -> 0 over tau in [0, 1], zero outside."""
    inside = (tau >= 0.0) & (tau <= 1.0)
    return np.where(inside, 0.5 * (1.0 - np.cos(2.0 * np.pi * np.clip(tau, 0.0, 1.0))), 0.0)


def _stride_shape(phase: np.ndarray, *, peak_phase: float) -> np.ndarray:
    """Stride loading, max 1: a loading-response bump and a larger swing-flexion bump."""

    def bump(center, width):
        distance = (phase - center + 0.5) % 1.0 - 0.5  # periodic distance
        return np.exp(-0.5 * (distance / width) ** 2)

    loading_response = _LOADING_RESPONSE_HEIGHT * bump(_LOADING_RESPONSE_PHASE, _LOADING_RESPONSE_WIDTH)
    return loading_response + bump(peak_phase, _SWING_FLEXION_WIDTH)


@dataclass(frozen=True)
class _Timeline:
    """When things happen in one brace trial: samples, leg raises, strides (all s on the logger clock)."""

    time_s: np.ndarray
    raise_starts_s: list
    raise_durations_s: list
    stride_times_s: np.ndarray
    walk_envelope: np.ndarray  # 0 -> 1 -> 0 walking-load envelope per sample
    walk_start_s: float
    walk_end_s: float
    raise_period_s: float
    stride_s: float
    phases_s: dict


def _leg_raise_block(rng: np.random.Generator, *, start_s: float, period_s: float) -> tuple[list, list, float]:
    """Draw :data:`N_LEG_RAISES` leg raises from ``start_s``.

    Returns
    -------
    starts_s, durations_s : list of float
        Start and duration of each raise, s.
    end_s : float
        End of the block (after the pause that follows the last raise), s.
    """
    starts, durations = [], []
    t = start_s
    for _ in range(N_LEG_RAISES):
        duration = period_s * float(1.0 + rng.normal(0.0, _LEG_RAISE_PERIOD_CV))
        starts.append(t)
        durations.append(duration)
        t += duration + float(rng.uniform(*_LEG_RAISE_PAUSE_RANGE_S))
    return starts, durations, t


def _timeline(participant: dict, *, rng: np.random.Generator, walking_s: float) -> _Timeline:
    """Draw the timeline of one trial: leg raises, ``walking_s`` of walking, leg raises.

    Parameters
    ----------
    participant : dict
        A participant of :func:`study_participants` (``height_m`` sets the stride time).
    rng : numpy.random.Generator
        The trial's random stream (leg-raise period and durations, stride times).
    walking_s : float
        Duration of the walking bout, s.

    Returns
    -------
    _Timeline
    """
    raise_period_s = float(rng.uniform(*_LEG_RAISE_PERIOD_RANGE_S))
    before_starts, before_durations, before_end = _leg_raise_block(rng, start_s=_QUIET_START_S, period_s=raise_period_s)
    walk_start = before_end + _QUIET_GAP_S
    walk_end = walk_start + walking_s
    after_start = walk_end + _QUIET_GAP_S
    after_starts, after_durations, after_end = _leg_raise_block(rng, start_s=after_start, period_s=raise_period_s)
    duration_s = after_end + _QUIET_END_S
    n_samples = int(math.floor(duration_s * RATE_HZ)) + 1
    time_s = np.arange(n_samples) / RATE_HZ

    stride_s = _STRIDE_LENGTH_PER_HEIGHT * participant["height_m"] / WALKING_SPEED_M_S
    stride_times = [walk_start]
    while stride_times[-1] < walk_end:
        stride_times.append(stride_times[-1] + stride_s * float(1.0 + rng.normal(0.0, _STRIDE_TIME_CV)))
    ramp = np.clip(np.minimum(time_s - walk_start, walk_end - time_s) / _WALK_RAMP_S, 0.0, 1.0)
    return _Timeline(
        time_s=time_s,
        raise_starts_s=before_starts + after_starts,
        raise_durations_s=before_durations + after_durations,
        stride_times_s=np.asarray(stride_times),
        walk_envelope=0.5 * (1.0 - np.cos(np.pi * ramp)),
        walk_start_s=walk_start,
        walk_end_s=walk_end,
        raise_period_s=raise_period_s,
        stride_s=stride_s,
        phases_s={
            "leg_raises_before": [_QUIET_START_S, before_end],
            "walking": [walk_start, walk_end],
            "leg_raises_after": [after_start, after_end],
        },
    )


def _leg_raise_load(rng: np.random.Generator, timeline: _Timeline, *, amplitude_N: float) -> np.ndarray:
    """Strap load of the leg raises, N per sample; one raise (drawn) reaches ``amplitude_N``."""
    time_s = timeline.time_s
    n_samples = len(time_s)
    n_raises = len(timeline.raise_starts_s)
    fractions = 1.0 - rng.uniform(*_LEG_RAISE_SHORTFALL_RANGE, size=n_raises)
    fractions[int(rng.integers(n_raises))] = 1.0  # one raise reaches the full load
    load = np.zeros(n_samples)
    for start, duration, fraction in zip(timeline.raise_starts_s, timeline.raise_durations_s, fractions):
        window = slice(int(start * RATE_HZ), min(n_samples, int((start + duration) * RATE_HZ) + 2))
        load[window] += amplitude_N * fraction * _raised_cosine((time_s[window] - start) / duration)
    return load


def _walking_load(
    rng: np.random.Generator, timeline: _Timeline, *, amplitude_N: float, peak_phase: float
) -> tuple[np.ndarray, float]:
    """Strap load of the strides, N per sample, and the drawn walking-load fraction of ``amplitude_N``."""
    time_s, stride_times = timeline.time_s, timeline.stride_times_s
    walk_fraction = float(rng.uniform(*_WALK_LOAD_FRACTION_RANGE))
    stride = np.clip(np.searchsorted(stride_times, time_s, side="right") - 1, 0, len(stride_times) - 2)
    phase = (time_s - stride_times[stride]) / (stride_times[stride + 1] - stride_times[stride])
    stride_gain = np.clip(1.0 + rng.normal(0.0, _STRIDE_GAIN_SD, size=len(stride_times)), *_STRIDE_GAIN_RANGE)[stride]
    walking = (time_s >= timeline.walk_start_s) & (time_s <= timeline.walk_end_s)
    envelope = np.where(walking, amplitude_N * walk_fraction * stride_gain * timeline.walk_envelope, 0.0)
    return envelope * _stride_shape(phase, peak_phase=peak_phase), walk_fraction


def _strap_force(
    rng: np.random.Generator, timeline: _Timeline, *, f0_N: float, norm_target: float, peak_phase: float
) -> dict:
    """Noiseless and noisy force of one strap, N per sample, with its drawn drift and walking fraction.

    Parameters
    ----------
    rng : numpy.random.Generator
        The trial's random stream.
    timeline : _Timeline
        From :func:`_timeline`.
    f0_N : float
        Fit force of the strap, N.
    norm_target : float
        Normalised peak force F* = (peak - f0) / f0 the largest leg raise reaches (before noise and drift).
    peak_phase : float
        Stride phase of the swing-flexion load, stride fraction.

    Returns
    -------
    dict
        ``clean`` and ``noisy`` (ndarray, N), ``drift_N`` (linear drift over the trial, N) and
        ``walk_fraction``.
    """
    time_s = timeline.time_s
    amplitude = norm_target * f0_N  # the largest leg-raise load, N
    load = _leg_raise_load(rng, timeline, amplitude_N=amplitude)
    stride_load, walk_fraction = _walking_load(rng, timeline, amplitude_N=amplitude, peak_phase=peak_phase)
    load += stride_load
    drift_N = float(rng.normal(0.0, _DRIFT_SD_N))
    clean = f0_N + load + drift_N * time_s / time_s[-1]
    noise = rng.normal(0.0, 1.0, size=len(time_s)) * (_NOISE_BASE_N + _NOISE_PER_N * clean)
    noisy = np.maximum(clean + noise, 0.0)
    return {"clean": clean, "noisy": noisy, "drift_N": drift_N, "walk_fraction": walk_fraction}


def _trial_signals(participant: dict, effects: dict, *, rng: np.random.Generator, walking_s: float) -> dict:
    """Return the noiseless and noisy strap forces of one trial, and its timeline.

    Parameters
    ----------
    participant : dict
        A participant of :func:`study_participants`.
    effects : dict
        One brace of :func:`_brace_effects`: ``f0_*_N`` and ``force_*_norm_target``.
    rng : numpy.random.Generator
        The trial's random stream; draws in the order timeline, top strap, bottom strap.
    walking_s : float
        Duration of the walking bout, s.

    Returns
    -------
    dict
        ``time_s``, ``signals`` (per strap, :func:`_strap_force`), ``duration_s``, ``raise_period_s``,
        ``stride_s``, ``n_strides`` and ``phases_s`` (start and end of each part, s).
    """
    timeline = _timeline(participant, rng=rng, walking_s=walking_s)
    signals = {
        sensor: _strap_force(
            rng,
            timeline,
            f0_N=effects[f"f0_{sensor}_N"],
            norm_target=effects[f"force_{sensor}_norm_target"],
            peak_phase=_SWING_PEAK_PHASE[sensor],
        )
        for sensor in ("top", "bottom")
    }
    return {
        "time_s": timeline.time_s,
        "signals": signals,
        "duration_s": float(timeline.time_s[-1]),
        "raise_period_s": timeline.raise_period_s,
        "stride_s": timeline.stride_s,
        "n_strides": int(len(timeline.stride_times_s) - 1),
        "phases_s": timeline.phases_s,
    }


# --------------------------------------------------------------------------- writing


def _gzip_bytes(data: bytes) -> bytes:
    buffer = io.BytesIO()
    with gzip.GzipFile(filename="", mode="wb", fileobj=buffer, mtime=0, compresslevel=6) as gz:
        gz.write(data)
    return buffer.getvalue()


def _write_if_changed(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not (path.is_file() and path.read_bytes() == data):
        path.write_bytes(data)


def _round(x, digits=6):
    if isinstance(x, dict):
        return {k: _round(v, digits) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_round(v, digits) for v in x]
    if isinstance(x, (float, np.floating)):
        return round(float(x), digits)
    return x


def _trial_id(brace: str) -> str:
    return f"brace_{brace.lower()}"


def write_brace_study(
    out_dir: Path, truth_dir: Path, *, seed: int, n_participants: int = 10, walking_s: float = 60.0
) -> list[str]:
    """Write a simulated knee-brace study and its ground truth.

    Parameters
    ----------
    out_dir : Path
        Raw-data folder; one subject folder ``BRnn/`` per participant is written in it
        (``subject.yaml`` and ``brace/brace_<brace>.csv.gz`` for Control, SA, PPC, PSC).
    truth_dir : Path
        Folder for the truth; ``<truth_dir>/<subject>/<trial>.json`` per trial.
    seed : int
        Entropy of the :class:`numpy.random.SeedSequence`; the same seed gives
        byte-identical files.
    n_participants : int, optional
        Number of participants (>= 1).  Up to 10 they are BR01-BR10 of thesis table A.4;
        beyond that BR11, BR12, ... are drawn from the ranges of that table.
    walking_s : float, optional
        Duration of the walking bout, s.  **Shortened** from the thesis' 7 min (420 s)
        to 60 s by default; must be at least 10 s.

    Returns
    -------
    list of str
        The subject ids written, in order.

    Raises
    ------
    ValueError
        If ``n_participants`` < 1 or ``walking_s`` < 10 s.
    TypeError
        If ``seed`` or ``n_participants`` is not an integer.

    Notes
    -----
    Each truth JSON holds: the subject, trial and brace; the seed (``entropy`` and
    ``spawn_key``); the rate, the simulated and the thesis walking time; the timeline
    (phase start/end times, stride time, leg-raise period, sample count); per sensor
    the fit force ``f0_*_N``, the peak of the noiseless signal ``peak_*_N_noiseless``,
    the peak of the written signal after the 10 Hz low-pass ``peak_*_N_filtered``
    (what :func:`gaitstats.metrics.brace.peak_strap_force` returns on the file), the
    drawn target ``force_*_norm_target`` and the resulting
    ``force_*_norm_noiseless`` / ``force_*_norm_filtered``; the migration
    ``migration_mm``, the Control migration ``migration_control_mm`` and
    ``migration_norm_expected`` (eq. 5.1 from the written values; null for Control);
    and the noise and drift parameters.
    """
    if isinstance(walking_s, bool) or not isinstance(walking_s, (int, float)) or not walking_s >= 10.0:
        raise ValueError(f"walking_s must be a number of seconds >= 10; got {walking_s!r}")
    if not math.isfinite(walking_s):
        raise ValueError(f"walking_s must be finite; got {walking_s!r}")
    participants = study_participants(n_participants, seed=seed)
    out_dir, truth_dir = Path(out_dir), Path(truth_dir)
    return [
        _write_participant(p, out_dir=out_dir, truth_dir=truth_dir, seed=int(seed), walking_s=float(walking_s))
        for p in participants
    ]


def _write_participant(participant: dict, *, out_dir: Path, truth_dir: Path, seed: int, walking_s: float) -> str:
    """Write one participant's four brace trials, their truth JSON files and ``subject.yaml``.

    Parameters
    ----------
    participant : dict
        A participant of :func:`study_participants`.
    out_dir, truth_dir : Path
        Raw-data folder and truth folder (see :func:`write_brace_study`).
    seed : int
        Entropy of the SeedSequence of every trial.
    walking_s : float
        Duration of the walking bout, s.

    Returns
    -------
    str
        The subject id.
    """
    number, subject = participant["participant"], participant["subject"]
    effects = _brace_effects(number, seed=seed)
    folder = out_dir / subject
    trials = []
    for index, brace in enumerate(BRACES):
        trial = _trial_id(brace)
        spawn_key = (number, _STREAM_TRIAL, index)
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=spawn_key))
        sim = _trial_signals(participant, effects[brace], rng=rng, walking_s=walking_s)
        rel = f"brace/{trial}.csv.gz"
        as_written = _write_strap_csv(folder / rel, sim)
        truth = _trial_truth(
            subject, brace, sim=sim, effects=effects, as_written=as_written, seed=seed, spawn_key=spawn_key,
            walking_s=walking_s,
        )
        truth_text = json.dumps(_round(truth, 9), indent=2, sort_keys=False) + "\n"
        _write_if_changed(truth_dir / subject / f"{trial}.json", truth_text.encode("utf-8"))
        trials.append(_manifest_trial(brace, rel=rel, effects=effects[brace], walking_s=walking_s))
    text = yaml.safe_dump(
        _participant_manifest(participant, trials),
        sort_keys=False, default_flow_style=False, allow_unicode=True, width=100,
    )
    _write_if_changed(folder / "subject.yaml", text.encode("utf-8"))
    return subject


def _write_strap_csv(path: Path, sim: dict) -> np.ndarray:
    """Write the noisy strap forces of one trial as ``.csv.gz``; return the values as written.

    Parameters
    ----------
    path : Path
        Output file.
    sim : dict
        From :func:`_trial_signals`.

    Returns
    -------
    ndarray, shape (n, 3)
        ``time_s``, top and bottom strap force (N), exactly as a reader parses them back from the text.
    """
    signals = sim["signals"]
    samples = np.column_stack([sim["time_s"], signals["top"]["noisy"], signals["bottom"]["noisy"]])
    body = (_ROW_FORMAT * len(samples)) % tuple(samples.ravel().tolist())
    _write_if_changed(path, _gzip_bytes((_CSV_HEADER + body).encode("ascii")))
    return np.asarray(body.replace("\n", ",").split(",")[:-1], dtype=float).reshape(-1, 3)


def _trial_truth(
    subject: str, brace: str, *, sim: dict, effects: dict, as_written: np.ndarray, seed: int, spawn_key: tuple,
    walking_s: float,
) -> dict:
    """Return the truth of one brace trial (keys as listed in :func:`write_brace_study`'s Notes).

    Parameters
    ----------
    subject, brace : str
        Subject id and brace name.
    sim : dict
        From :func:`_trial_signals`.
    effects : dict
        Every brace of the participant (:func:`_brace_effects`); Control gives the reference migration.
    as_written : ndarray, shape (n, 3)
        From :func:`_write_strap_csv`.
    seed : int
        SeedSequence entropy.
    spawn_key : tuple of int
        SeedSequence spawn key of the trial.
    walking_s : float
        Duration of the walking bout, s.

    Returns
    -------
    dict
        JSON-ready truth, keys in the order they are written.
    """
    brace_effects, m_control = effects[brace], effects["Control"]["migration_mm"]
    truth = {
        "subject": subject,
        "trial": _trial_id(brace),
        "brace": brace,
        "simulated": True,
        "seed": {"entropy": seed, "spawn_key": list(spawn_key)},
        "rate_hz": RATE_HZ,
        "walking_s": walking_s,
        "walking_s_thesis": THESIS_WALKING_S,
        "note": (
            f"Walking bout shortened to {walking_s:g} s from the thesis' {THESIS_WALKING_S:g} s (7 min); "
            "brace levels are assumptions in the direction of figure 5.8; for participants 1-10 the "
            "spreads are built to give the p-values of section 5.5 (simulate.brace._DESIGN)."
        ),
        "walking_speed_m_s": WALKING_SPEED_M_S,
        "n_leg_raises_before": N_LEG_RAISES,
        "n_leg_raises_after": N_LEG_RAISES,
        "n_samples": int(sim["time_s"].size),
        "duration_s": sim["duration_s"],
        "phases_s": sim["phases_s"],
        "stride_s": sim["stride_s"],
        "n_strides": sim["n_strides"],
        "leg_raise_period_s": sim["raise_period_s"],
        "filter": dict(_FILTER),
    }
    for column, sensor in ((1, "top"), (2, "bottom")):
        truth.update(_strap_truth(sensor, brace_effects, signal=sim["signals"][sensor], written=as_written[:, column]))
    truth["migration_mm"] = brace_effects["migration_mm"]
    truth["migration_control_mm"] = m_control
    truth["migration_norm_expected"] = (
        None if brace == "Control" else (brace_effects["migration_mm"] - m_control) / m_control
    )
    truth["noise_sd_N"] = {"base_N": _NOISE_BASE_N, "per_N_of_force": _NOISE_PER_N}
    truth["quantization_N"] = _QUANTIZATION_N
    return truth


def _strap_truth(sensor: str, effects: dict, *, signal: dict, written: np.ndarray) -> dict:
    """Truth keys of one strap: fit force, noiseless and filtered peaks and their normalised values.

    Parameters
    ----------
    sensor : {'top', 'bottom'}
        The strap.
    effects : dict
        The brace's entry of :func:`_brace_effects`.
    signal : dict
        The strap's entry of :func:`_trial_signals`' ``signals``.
    written : ndarray, shape (n,)
        The strap force as written to the file, N.

    Returns
    -------
    dict
        ``f0_<sensor>_N``, ``peak_<sensor>_N_noiseless`` / ``_filtered``, ``force_<sensor>_norm_*``,
        ``drift_<sensor>_N`` and ``walking_load_fraction_<sensor>``.
    """
    f0 = effects[f"f0_{sensor}_N"]
    peak_filtered = peak_strap_force(written, sampling_rate_hz=RATE_HZ, **_FILTER)
    peak_clean = float(np.max(signal["clean"]))
    return {
        f"f0_{sensor}_N": f0,
        f"peak_{sensor}_N_noiseless": peak_clean,
        f"peak_{sensor}_N_filtered": peak_filtered,
        f"force_{sensor}_norm_target": effects[f"force_{sensor}_norm_target"],
        f"force_{sensor}_norm_noiseless": (peak_clean - f0) / f0,
        f"force_{sensor}_norm_filtered": (peak_filtered - f0) / f0,
        f"drift_{sensor}_N": signal["drift_N"],
        f"walking_load_fraction_{sensor}": signal["walk_fraction"],
    }


def _manifest_trial(brace: str, *, rel: str, effects: dict, walking_s: float) -> dict:
    """Return the ``subject.yaml`` entry of one brace trial (its file and the measured fit and migration)."""
    return {
        "id": _trial_id(brace),
        "study": "brace",
        "conditions": {"brace": brace},
        "files": {"brace_force": rel},
        "measurements": {
            "brace_f0_top_N": effects["f0_top_N"],
            "brace_f0_bottom_N": effects["f0_bottom_N"],
            "migration_mm": effects["migration_mm"],
        },
        "notes": f"simulated; walking bout {walking_s:g} s instead of 7 min",
    }


def _participant_manifest(participant: dict, trials: list) -> dict:
    """Return the ``subject.yaml`` content of one brace participant with its ``trials`` entries."""
    number = participant["participant"]
    return {
        "format": "gaitstats-raw/1",
        "id": participant["subject"],
        "simulated": True,
        "sex": participant["sex"],
        "age_years": participant["age_years"],
        "height_m": participant["height_m"],
        "mass_kg": participant["mass_kg"],
        "group": "able-bodied",
        "device_side": "right",
        "knee_width_m": participant["knee_width_m"],
        "notes": (
            f"Simulated knee-brace participant {number} "
            + ("(thesis table A.4). " if number <= 10 else "(drawn from the ranges of thesis table A.4). ")
            + "Made by gaitstats.simulate.brace; not real data."
        ),
        "trials": trials,
    }
