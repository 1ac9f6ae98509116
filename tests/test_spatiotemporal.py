"""Spatio-temporal parameters per cycle (gaitstats.metrics.spatiotemporal) on walks built with known values."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from gaitstats.metrics.spatiotemporal import cycle_spatiotemporal, forward_direction

RATE_HZ = 100.0


def _walk(*, step_width_m, stride_s, speed_m_s, belt_m_s=0.0, n_strides=4, stance=0.6, heading_deg=30.0,
          reach_m=0.3):
    """Heels of a walk with known steps, in a lab frame turned by ``heading_deg`` about Z (vertical).

    Left strikes at 0, T, 2T..., right half a stride later.  Overground a heel lands where the
    body is (``speed_m_s`` x strike time) and rests until toe-off; on a treadmill it lands
    ``reach_m`` ahead and rides back with the belt.  Between toe-off and the next strike it
    moves straight to the next landing.
    """
    time = np.arange(0.0, n_strides * stride_s + 1e-9, 1.0 / RATE_HZ)
    heels, events = {}, []
    for side, phase, lateral in (("left", 0.0, step_width_m / 2), ("right", stride_s / 2, -step_width_m / 2)):
        strikes = phase + stride_s * np.arange(-1, n_strides + 2)
        landing = speed_m_s * strikes + (reach_m if belt_m_s else 0.0)
        x = np.empty_like(time)
        for k, t in enumerate(time):
            j = int(np.searchsorted(strikes, t + 1e-12) - 1)
            off = strikes[j] + stance * stride_s
            lift = landing[j] - belt_m_s * (min(t, off) - strikes[j])
            if t <= off:
                x[k] = lift
            else:
                w = (t - off) / (strikes[j + 1] - off)
                x[k] = (1 - w) * lift + w * landing[j + 1]
        for t in strikes:
            events += [(side, "heel_strike", t), (side, "toe_off", t + stance * stride_s)]
        heels[side] = np.column_stack([x, np.full_like(x, lateral), np.zeros_like(x)])
    turn = np.deg2rad(heading_deg)
    rot = np.array([[np.cos(turn), -np.sin(turn), 0], [np.sin(turn), np.cos(turn), 0], [0, 0, 1]])
    heels = {s: v @ rot.T for s, v in heels.items()}
    ev = pd.DataFrame(events, columns=["side", "kind", "time_s"]).sort_values("time_s").reset_index(drop=True)
    ev = ev[(ev["time_s"] >= 0) & (ev["time_s"] <= time[-1])].reset_index(drop=True)
    return time, heels, ev, rot @ np.array([1.0, 0, 0])


def _cycles(ev: pd.DataFrame, stance_pct: float) -> pd.DataFrame:
    rows = []
    for side, group in ev[ev["kind"] == "heel_strike"].groupby("side"):
        t = group["time_s"].to_numpy()
        rows += [(side, k, a, b, stance_pct) for k, (a, b) in enumerate(zip(t[:-1], t[1:]))]
    return pd.DataFrame(rows, columns=["side", "cycle", "start_s", "end_s", "stance_pct"])


def test_overground_steps_stride_speed_and_width_are_the_walks_own():
    # 1.2 m/s at 1.1 s strides: stride 1.32 m, so each step 0.66 m; 0.12 m between the heels
    stride_s, speed = 1.1, 1.2
    time, heels, ev, _ = _walk(step_width_m=0.12, stride_s=stride_s, speed_m_s=speed)
    forward, in_place, _ = forward_direction(heels, None, vertical_axis=2, stationary_speed_m_s=0.2, time_s=time)
    assert not in_place and forward == pytest.approx([np.cos(np.pi / 6), np.sin(np.pi / 6), 0.0], abs=1e-3)
    table = cycle_spatiotemporal(_cycles(ev, 60.0), ev, heels_m=heels, point_time_s=time, forward=forward,
                                 vertical_axis=2, belt_speed_m_s=0.0)
    assert len(table) >= 6
    assert table["stride_time_s"].to_numpy() == pytest.approx(stride_s)
    assert table["step_time_s"].to_numpy() == pytest.approx(stride_s / 2)
    assert table["cadence_steps_per_min"].to_numpy() == pytest.approx(120 / stride_s)
    assert table["step_length_m"].to_numpy() == pytest.approx(speed * stride_s / 2, abs=2e-3)
    assert table["step_width_m"].to_numpy() == pytest.approx(0.12, abs=1e-9)
    assert table["stride_length_m"].to_numpy() == pytest.approx(speed * stride_s, abs=2e-3)
    assert table["walking_speed_m_s"].to_numpy() == pytest.approx(speed, abs=2e-3)
    # stance 60 %: each double support is 60 - 50 = 10 % of the cycle, twice
    assert table["double_support_pct"].to_numpy() == pytest.approx(20.0, abs=1e-6)
    assert table["swing_pct"].to_numpy() == pytest.approx(40.0)


def test_on_a_treadmill_stride_length_adds_the_belt_and_the_direction_comes_from_the_feet():
    stride_s, belt = 1.2, 1.0
    time, heels, ev, true_forward = _walk(step_width_m=0.15, stride_s=stride_s,
                                          speed_m_s=0.0, belt_m_s=belt, heading_deg=-90.0)
    toes = {s: v + 0.2 * true_forward for s, v in heels.items()}
    forward, in_place, how = forward_direction(heels, toes, vertical_axis=2, stationary_speed_m_s=0.2, time_s=time)
    assert in_place and "treadmill" in how
    assert forward == pytest.approx(true_forward, abs=1e-9)
    table = cycle_spatiotemporal(_cycles(ev, 60.0), ev, heels_m=heels, point_time_s=time, forward=forward,
                                 vertical_axis=2, belt_speed_m_s=belt)
    assert table["stride_length_m"].to_numpy() == pytest.approx(belt * stride_s, abs=2e-3)
    assert table["walking_speed_m_s"].to_numpy() == pytest.approx(belt, abs=2e-3)
    # the trailing heel struck half a stride earlier and has ridden back belt * T / 2 since
    assert table["step_length_m"].to_numpy() == pytest.approx(belt * stride_s / 2, abs=2e-3)
    assert table["step_width_m"].to_numpy() == pytest.approx(0.15, abs=1e-9)


def test_without_markers_the_times_are_kept_and_the_distances_are_missing():
    _, _, ev, _ = _walk(step_width_m=0.1, stride_s=1.0, speed_m_s=1.0)
    table = cycle_spatiotemporal(_cycles(ev, 60.0), ev, heels_m=None, point_time_s=None, forward=None,
                                 vertical_axis=None, belt_speed_m_s=0.0)
    assert table["stride_time_s"].to_numpy() == pytest.approx(1.0)
    assert table[["step_length_m", "step_width_m", "walking_speed_m_s"]].isna().all().all()


def test_the_simulated_treadmill_trial_gives_the_simulators_stride_time_step_width_and_belt_speed():
    """tests/data/raw AMP01 cont_01 through the job's steps, against the simulator's ground truth."""
    import json
    from pathlib import Path

    from gaitstats.config import load_config
    from gaitstats.manifest import load_subject
    from gaitstats.simulate.body import _FOOT_LATERAL_M   # the feet's lateral CoP positions of the simulated body
    from gaitstats.workflow.jobs import process_trial

    root = Path(__file__).resolve().parents[1]
    config = load_config(root / "config" / "config.yaml")
    config["studies"]["continuous_vs_discrete"].update(cycles={"first": 0, "count": None}, lyapunov=False)
    subject = load_subject(root / "tests" / "data" / "raw", "AMP01", studies=config["studies"])
    trial = subject.trial("cont_01")
    truth = json.loads((root / "tests" / "data" / "truth_tiny" / "AMP01" / "cont_01.json").read_text())
    out = process_trial(subject, trial, config)
    table = out["spatiotemporal"]
    assert out["ingest_report"]["spatiotemporal"]["distances"] == "from the heel markers"
    assert table["stride_time_s"].mean() == pytest.approx(truth["stride_time_mean_s"], abs=0.01)
    assert table["step_width_m"].to_numpy() == pytest.approx(_FOOT_LATERAL_M["left"] - _FOOT_LATERAL_M["right"],
                                                               abs=0.01)
    belt = float(trial.conditions["speed_m_s"])
    assert table["walking_speed_m_s"].to_numpy() == pytest.approx(belt, rel=0.02)
    assert table["cadence_steps_per_min"].to_numpy() == pytest.approx(120.0 / table["stride_time_s"].to_numpy())
