"""Simulated demo data of the dissertation's gait studies (``gaitstats simulate``).

:func:`simulate_dataset` writes a raw folder in the format of ``docs/raw-data.md``
(``subject.yaml`` manifests, ``controller/*.csv.gz``, ``treadmill/*.csv.gz``,
``c3d/*.c3d``, a ``README.md`` saying the data are simulated) and one ground-truth JSON
per trial under ``truth_dir/<subject>/<trial>.json``.  :mod:`gaitstats.simulate.trial`
makes each trial from the walking body, the prosthesis and the instruments (its docstring
names their modules, whose docstrings give the models).  Every trial draws from its own
``numpy.random.Generator`` seeded by ``SeedSequence([seed, crc32(id)])``, so trials are
independent and the output is byte-identical for the same seed.
"""

from __future__ import annotations

import zlib
from pathlib import Path

import numpy as np

from gaitstats import __version__
from gaitstats.simulate._write import write_csv_gz, write_json, write_yaml
from gaitstats.simulate.spec import Subject, TrialSpec
from gaitstats.simulate.trial import simulate_trial

__all__ = ["PRESETS", "demo_trials", "simulate_dataset", "tiny_trials"]

PRESETS = ("demo", "tiny")

AB01 = Subject("AB01", "M", 1.70, 70.0, "able-bodied", "right",
               notes="Simulated. Able-bodied subject on an L-shape simulator with AMPRO II (thesis section 3.2).")
AMP01 = Subject("AMP01", "F", 1.64, 66.0, "transfemoral amputee", "right",
                notes="Simulated. Own device: Ottobock X3 knee + Freedom Runaway foot (thesis sections 3.3, 4.4).")
AB02 = Subject("AB02", "F", 1.64, 50.0, "able-bodied", "left",
               notes="Simulated. Able-bodied subject with AMPRO II on an L-shape simulator (thesis section 4.4).")

_LOG_FORMATS = {"time_s": "%.3f", "phase": "%.6f", "state": "%d", "heel_contact": "%d"}
for _j in ("ankle", "knee"):
    _LOG_FORMATS.update({f"{_j}_angle_rad": "%.6f", f"{_j}_velocity_rad_s": "%.5f", f"{_j}_torque_Nm": "%.6f",
                         f"{_j}_stiffness_Nm_per_rad": "%.4f", f"{_j}_damping_Nms_per_rad": "%.5f",
                         f"{_j}_ref_angle_rad": "%.6f"})
_TREADMILL_FORMATS = {"time_s": "%.3f"}
for _b in (1, 2):
    _TREADMILL_FORMATS.update({f"belt{_b}_F{a}_N": "%.2f" for a in "xyz"})
    _TREADMILL_FORMATS.update({f"belt{_b}_M{a}_Nm": "%.3f" for a in "xyz"})


def _slope_id(prefix: str, psi: float) -> str:
    return f"{prefix}_{'m' if psi < 0 else 'p'}{abs(int(psi)):02d}"


def demo_trials() -> list[TrialSpec]:
    """Return the trial specifications of the ``demo`` preset (all thesis gait studies)."""
    specs = []
    for s in "ABCD":                                                       # section 3.2
        specs.append(TrialSpec(AB01, f"set_{s}", "reference_angle_sets",
                               {"set": s, "speed_m_s": 0.7, "slope_deg": 0, "device": "L-shape simulator"},
                               "level_set", 0.7, 22, ("controller_log",), joints=("ankle",), set_name=s))
    specs += _cvd_trials(30)                                               # section 3.3
    for psi in (-5.0, 0.0, 5.0):                                           # chapter 4, amputee
        specs.append(TrialSpec(AMP01, _slope_id("ampro", psi), "slopes",
                               {"device": "AMPRO II", "slope_deg": psi, "speed_m_s": 0.54},
                               "slope", 0.54, 13, ("controller_log", "treadmill"), slope_deg=psi))
    specs.append(TrialSpec(AMP01, "ampro_p00_fast", "slopes",
                           {"device": "AMPRO II", "slope_deg": 0.0, "speed_m_s": 0.72},
                           "slope", 0.72, 13, ("controller_log", "treadmill"), slope_deg=0.0))
    for psi in (-5.0, 0.0, 5.0):
        specs.append(TrialSpec(AMP01, _slope_id("mpk", psi), "slopes",
                               {"device": "microprocessor knee", "slope_deg": psi, "speed_m_s": 0.54},
                               "passive", 0.54, 13, ("c3d",), slope_deg=psi))
    for psi in (-10.0, -5.0, 0.0, 5.0, 10.0):                              # chapter 4, able-bodied
        specs.append(TrialSpec(AB02, _slope_id("slope", psi), "slopes",
                               {"device": "AMPRO II", "slope_deg": psi, "speed_m_s": 0.62},
                               "slope", 0.62, 13, ("controller_log", "treadmill"), slope_deg=psi))
    return specs


def _cvd_trials(n_cycles: int) -> list[TrialSpec]:
    out = []
    for scheme, tid, rate, sync in (("discrete", "disc_01", -0.0428, False), ("continuous", "cont_01", -0.1059, True)):
        out.append(TrialSpec(AMP01, tid, "continuous_vs_discrete",
                             {"controller": scheme, "speed_m_s": 0.67, "slope_deg": 0, "device": "AMPRO II"},
                             scheme, 0.67, n_cycles, ("controller_log", "c3d"),
                             lyapunov_rate_per_cycle=rate, sync_channel=sync))
    return out


def tiny_trials() -> list[TrialSpec]:
    """Return the ``tiny`` preset: AMP01, one continuous and one discrete trial of 12 cycles."""
    return _cvd_trials(12)


def _trial_rng(seed: int, subject: str, trial: str):
    key = zlib.crc32(f"{subject}/{trial}".encode("utf-8"))
    ss = np.random.SeedSequence([int(seed), key])
    return np.random.default_rng(ss), [int(seed), int(key)]


def simulate_dataset(out_dir: Path, truth_dir: Path, *, seed: int = 20240601, preset: str = "demo",
                     trials: list[TrialSpec] | None = None) -> dict:
    """Write a simulated raw folder and its ground truth.

    Parameters
    ----------
    out_dir : Path
        Raw folder to write (``docs/raw-data.md`` layout); created if missing.
    truth_dir : Path
        Folder for ``<subject>/<trial>.json`` ground truth (keep it outside ``out_dir``).
    seed : int
        Master seed; the same seed gives byte-identical files.
    preset : {'demo', 'tiny'}
        ``demo``: every gait study of the thesis; ``tiny``: two AMP01 trials (and two
        brace participants) for the workflow tests.
    trials : list of TrialSpec, optional
        Gait trials to write instead of the preset's (``benchmarks/bench_lab.py`` writes a
        lab-sized study this way); the preset still sets the brace participants.

    Returns
    -------
    dict
        ``{subject id: [trial ids]}`` of everything written.
    """
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {list(PRESETS)}; got {preset!r}.")
    out_dir, truth_dir = Path(out_dir), Path(truth_dir)
    specs = trials if trials is not None else demo_trials() if preset == "demo" else tiny_trials()
    by_subject: dict[str, list] = {}
    for spec in specs:
        rng, seeds = _trial_rng(seed, spec.subject.id, spec.trial_id)
        sim = simulate_trial(spec, rng=rng)
        subj_dir = out_dir / spec.subject.id
        files = {}
        measurements = {}
        if sim.controller_log is not None:
            rel = f"controller/{spec.trial_id}.csv.gz"
            write_csv_gz(subj_dir / rel, sim.controller_log, formats=_LOG_FORMATS)
            files["controller_log"] = rel
        if sim.treadmill is not None:
            rel = f"treadmill/{spec.trial_id}.csv.gz"
            write_csv_gz(subj_dir / rel, sim.treadmill, formats=_TREADMILL_FORMATS)
            files["treadmill"] = rel
        if sim.c3d is not None:
            from gaitstats.simulate.c3d_writer import write_c3d

            rel = f"c3d/{spec.trial_id}.c3d"
            write_c3d(subj_dir / rel, point_rate_hz=100.0, analog_rate_hz=1000.0, subject=spec.subject.id, **sim.c3d)
            files["c3d"] = rel
            sim.truth["c3d"] = {"first_frame": sim.c3d["first_frame"], "n_frames": sim.c3d["n_frames"],
                                "event_times": "rounded to the nearest point frame (0.01 s)"}
        if sim.controller_log is not None and (sim.treadmill is not None or sim.c3d is not None):
            measurements["time_offset_s"] = None
            measurements["sync_channel"] = "Voltage.Sync" if (spec.sync_channel and sim.c3d is not None) else None
        measurements["n_cycles_expected"] = spec.n_cycles
        sim.truth["sync_channel"] = measurements.get("sync_channel")
        if sim.truth["sync_channel"]:
            sim.truth["sync_pulse"] = "5 V for 50 ms from each controller heel-strike detection (phase reset)"
        sim.truth["seed"] = {"master": int(seed), "seed_sequence_entropy": seeds}
        sim.truth["generator"] = f"gaitstats {__version__} simulate --preset {preset} --seed {seed}"
        write_json(truth_dir / spec.subject.id / f"{spec.trial_id}.json", sim.truth)
        entry = {"id": spec.trial_id, "study": spec.study, "conditions": dict(spec.conditions), "files": files,
                 "measurements": measurements, "notes": "simulated"}
        by_subject.setdefault(spec.subject.id, [spec.subject, []])[1].append(entry)
    for sid, (subject, trials) in by_subject.items():
        manifest = {
            "format": "gaitstats-raw/1", "id": sid, "simulated": True, "sex": subject.sex,
            "age_years": subject.age_years, "height_m": subject.height_m, "mass_kg": subject.mass_kg,
            "group": subject.group, "device_side": subject.device_side, "knee_width_m": None,
            "notes": subject.notes, "trials": trials,
        }
        write_yaml(out_dir / sid / "subject.yaml", manifest,
                   header=f"Simulated by gaitstats {__version__} (gaitstats simulate --preset {preset} --seed {seed}).")
    written = {sid: [t["id"] for t in trials] for sid, (_, trials) in by_subject.items()}
    from gaitstats.simulate import brace

    n_brace = 10 if preset == "demo" else 2
    for sid in brace.write_brace_study(out_dir, truth_dir, seed=seed, n_participants=n_brace):
        written.setdefault(sid, [])
    _write_readme(out_dir, seed=seed, preset=preset, written=written)
    return written


#: raw/README.md as the simulator writes it; ``{subjects}`` is the table of subjects and trials.
_README_TEMPLATE = """# Simulated gait data (not measured)

**Everything in this folder is simulated.** No person was measured. The files were made by

    gaitstats simulate --out <this folder> --truth-out <truth folder> --seed {seed} --preset {preset}

with gaitstats {version}. Running the same command with the same version and seed gives
byte-identical files; that is how to regenerate them. They follow `docs/raw-data.md`
(format `gaitstats-raw/1`) and imitate the gait studies of the dissertation (AMPRO II
reference-angle sets, continuous vs discrete control, sloped walking, knee braces).

| subject | trials |
|---|---|
{subjects}

## How the signals were made

* Joint angles: normative curves of Schwartz et al. (2008, children's data; see
  `src/gaitstats/data/README.md`) interpolated in walking speed, plus the slope, speed and
  controller effects reported in the dissertation, plus smooth cycle-to-cycle variability.
* Controller logs (200 Hz): the impedance law tau = K (theta - theta_ref) + D dtheta/dt of
  thesis eq. 3.1 with the published coefficients (`gaitstats.impedance.published`), evaluated at the
  logged phase, angle and velocity; the logged torque is exactly that law of the logged
  K, D and theta_ref. The published K and D go slightly negative in places and are logged
  as they are, not clipped. The state machine switches at the fixed phases 0.13, 0.40,
  0.63 on every slope (thesis section 4.7), while the simulated gait's own toe-off and
  heel-off move with the slope.
* Treadmill CSV and C3D force plates (1000 Hz): one foot per belt (belt 1 = left foot,
  belt 2 = right foot), heel strike where the belt load starts, toe-off where the vertical
  force falls below 10 % of body weight, the centre of pressure starting under the heel
  marker and rolling 0.18 m forward on the foot, 0.2 % belt cross-talk, a constant
  unloaded offset of a few newtons per channel and white noise.
* The controller log runs on its own clock: `time_offset_s` is left `null` in the
  manifests so the pipeline has to find it; some C3D trials record a sync pulse
  (`measurements.sync_channel`: 5 V for 50 ms at each controller heel-strike detection).
* Toe-off ankle state (angle, velocity) of successive cycles converges to a limit cycle at
  a known rate: deviation = exp(rate * j) * p_half + noise within each half of the trial
  (thesis section 3.3.4: -0.0428 per cycle discrete, -0.1059 continuous).

## Ground truth

Not in this folder (the workflow must not see it): one JSON per trial at
`<truth folder>/<subject>/<trial>.json` (`tests/data/truth` for the demo,
`tests/data/truth_tiny` for the tiny set). Every time is in seconds on the clock that
`clock` names:

* `capture` (trials with a C3D or treadmill file): C3D time, frame `f` at
  `(f - 1) / 100` s (the C3D files start at a `first_frame` > 1, so not at 0 s), or the
  treadmill file's `time_s` (from 0);
* `controller` (controller-log-only trials, e.g. AB01 `set_A`..`set_D`): the log's
  `time_s`, 0 at its first sample.

| key | clock | meaning |
|---|---|---|
| `subject`, `trial`, `study`, `scheme`, `conditions` | - | what the trial is |
| `clock` | - | `capture` or `controller`: the clock of every time marked `clock` here |
| `n_cycles` | - | analysed prosthetic-side cycles (complete, inside the capture or log) |
| `prosthetic_side`, `prosthetic_belt` | - | side of the device; belt (1 or 2) under it (null without a capture) |
| `stride_time_mean_s` | duration | nominal stride time, s |
| `window_s` | `clock` | [start, end] of the stored capture (or log: [0, end]) |
| `events` | `clock` | per side (`left`/`right`): `heel_strike_s`, `toe_off_s` (exact, 10 % BW rule) |
| `analysed_cycles` | `clock` | per cycle: `cycle`, `heel_strike_s`, `toe_off_s`, `next_heel_strike_s`, `half` |
| `controller.time_offset_s` | difference | controller-log time minus capture time (null without a capture) |
| `controller.log_start_capture_s` | capture | capture time of the log's first sample (null without a capture) |
| `controller.cycles` | - | per cycle: `peak_ankle_power_W_per_kg`, `peak_dorsiflexion_deg` from the generating law |
| `controller.heel_strike_latency_s` | duration | the controller detects heel strike this late (then rounds up to its next sample), so its phase reset and heel sensor rise come 10-15 ms after `heel_strike_s` |
| `lyapunov` | - | `rate_per_cycle`, `rate_per_second` (1/s), `limit_state`, `perturbation_A`/`_B`, `noise_sd`, `halves`, `toe_off_states` (angle rad, velocity rad/s) |
| `model_outputs` | capture | microprocessor-knee trials: per-cycle `heel_strike_s`, peak ankle power and dorsiflexion from the C3D model outputs |
| `c3d` | capture | `first_frame`, `n_frames`; C3D EVENT times are the exact times rounded to 0.01 s |
| `sync_channel`, `sync_pulse` | - | the recorded sync channel, if any |
| `seed` | - | master seed and the SeedSequence entropy of the trial |
| `generator` | - | the command that made it |

Brace trials (`BR*`) have their own keys; their times (`phases_s`, `duration_s`) are on
the strap-force logger's `time_s`.
"""


def _write_readme(out_dir: Path, *, seed: int, preset: str, written: dict) -> None:
    """Write ``README.md`` of a simulated raw folder: what was simulated, how, and where the truth is."""
    subjects = "\n".join(f"| `{sid}` | {', '.join(f'`{t}`' for t in trials) or '(brace trials)'} |"
                         for sid, trials in written.items())
    text = _README_TEMPLATE.format(seed=seed, preset=preset, version=__version__,
                                   subjects=subjects)
    (out_dir / "README.md").write_text(text, encoding="utf-8", newline="\n")
