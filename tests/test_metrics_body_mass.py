"""Body mass from the force plates (issue #31): quiet standing, else whole gait cycles on the plates, else none."""

from pathlib import Path

import numpy as np
import pytest

from gaitstats.conventions import STANDARD_GRAVITY_M_S2
from gaitstats.metrics.body_mass import MIN_UNCERTAINTY_FRACTION, body_mass_from_plates

ROOT = Path(__file__).resolve().parents[1]
SHARED_C3D = ROOT / ".." / "shared" / "data" / "c3d"
RATE_HZ = 1000.0


def test_a_constant_load_on_two_plates_is_quiet_standing_of_its_total_over_g():
    rng = np.random.default_rng(31)
    t = np.arange(0.0, 5.0, 1.0 / RATE_HZ)
    left, right = 380.0 + rng.normal(0.0, 2.0, t.size), 306.5 + rng.normal(0.0, 2.0, t.size)
    est = body_mass_from_plates(t, [left, right])
    assert est.method == "quiet standing"
    # 2 N of white noise per plate: the mean of 5000 samples is within 0.1 N of 686.5 N
    assert est.mass_kg == pytest.approx(686.5 / STANDARD_GRAVITY_M_S2, abs=0.1 / STANDARD_GRAVITY_M_S2)
    assert est.uncertainty_kg == pytest.approx(MIN_UNCERTAINTY_FRACTION * est.mass_kg, rel=1e-3)   # sway ~0.3 N
    assert "0.00-" in est.detail


def test_quiet_standing_before_walking_off_the_plates_is_found():
    t = np.arange(0.0, 6.0, 1.0 / RATE_HZ)
    force = np.where(t < 2.0, 700.0 + 5.0 * np.sin(2 * np.pi * 0.5 * t), 0.0)   # stands 2 s, sways 5 N, leaves
    est = body_mass_from_plates(t, [force])
    assert est.method == "quiet standing"
    assert est.mass_kg == pytest.approx(700.0 / STANDARD_GRAVITY_M_S2, rel=2e-3)   # a whole sway period or so


def test_walking_on_a_treadmill_gives_the_mean_over_whole_cycles():
    """Each belt: a stance of 0.62 s per 1 s stride whose force integrates to the weight; the belts alternate."""
    t = np.arange(0.0, 10.0, 1.0 / RATE_HZ)
    weight = 650.0
    phase = t % 1.0
    stance = 0.62
    shape = np.where(phase < stance, np.sin(np.pi * phase / stance), 0.0)
    left = weight * np.pi / (4 * stance) * shape                   # mean over a stride: weight / 2 ...
    right = np.interp((t + 0.5) % 1.0, t[:1000], left[:1000])               # ... and the other foot half a stride on
    strikes = [np.arange(0.0, 10.0, 1.0), np.arange(0.5, 10.0, 1.0)]
    est = body_mass_from_plates(t, [left, right], heel_strikes_s=strikes)
    assert est.method == "whole gait cycles"
    assert "18 whole gait cycles" in est.detail                    # 9 strides of each belt
    assert est.mass_kg == pytest.approx(weight / STANDARD_GRAVITY_M_S2, rel=1e-3)   # sampling of the half sines


def test_overground_plates_the_feet_leave_give_no_estimate_saying_why():
    t = np.arange(0.0, 4.0, 1.0 / RATE_HZ)
    plate = np.where((t > 1.0) & (t < 1.6), 700.0 * np.sin(np.pi * (t - 1.0) / 0.6), 0.0)
    est = body_mass_from_plates(t, [plate], heel_strikes_s=[[1.0]])
    assert (est.mass_kg, est.uncertainty_kg, est.method) == (None, None, "none")
    assert "the feet leave the plates" in est.detail


@pytest.mark.skipif(not SHARED_C3D.is_dir(), reason=f"shared C3D files not found at {SHARED_C3D}")
def test_treadmill_recording_gives_the_mass_its_nexus_session_stores_within_the_uncertainty():
    """treadmill_events.c3d: PROCESSING:Bodymass 55.33 kg; 12 s of walking on both belts, no quiet standing."""
    import warnings

    from gaitstats.errors import GaitDataWarning
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d
    from gaitstats.signals.events import belt_event_tables

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        trial = read_c3d(SHARED_C3D / "treadmill_events.c3d", strict=False)
    grf = belts_from_c3d(trial)
    events = belt_event_tables(grf, body_weight_N=550.0, cutoff_hz=20.0, order=2)
    strikes = [t.loc[t["kind"] == "heel_strike", "time_s"].to_numpy() for t in events.values()]
    est = body_mass_from_plates(grf.time_s, [b.vertical_N for b in grf.belts], heel_strikes_s=strikes)
    assert est.method == "whole gait cycles"
    assert abs(est.mass_kg - trial.body_mass_kg) <= est.uncertainty_kg          # 55.85 vs 55.33 kg, +- 0.56 kg
