"""Sign conventions (gaitstats.conventions), on analytic cases and real normative curves."""

from pathlib import Path

import numpy as np
import pytest

from gaitstats.conventions import ANGLE_POSITIVE, MOMENT_POSITIVE, joint_power_W

SCHWARTZ = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "reference" / "schwartz2008" / "schwartz2008_curves.csv"


def test_push_off_generates_positive_power():
    # plantarflexor moment (+) while the ankle plantarflexes (angle velocity -) generates energy
    assert joint_power_W(120.0, -3.0) == pytest.approx(360.0)


def test_loading_response_absorbs_energy():
    # extensor knee moment (+) while the knee flexes (+) absorbs energy
    assert joint_power_W(40.0, 2.0) == pytest.approx(-80.0)


def test_power_of_sinusoids_peaks_at_product_of_amplitudes():
    # M = A sin(wt) and a moment-aligned velocity B sin(wt): peak power A*B (STYLE analytic case)
    t = np.linspace(0.0, 1.0, 10001)
    a, b = 80.0, 2.5
    moment = a * np.sin(2 * np.pi * t)
    angle_velocity = -b * np.sin(2 * np.pi * t)  # angle convention is opposite to the moment's
    assert joint_power_W(moment, angle_velocity).max() == pytest.approx(a * b, rel=1e-6)


def test_convention_names_are_written_down_once():
    assert ANGLE_POSITIVE == {"ankle": "dorsiflexion", "knee": "flexion"}
    assert MOMENT_POSITIVE == {"ankle": "plantarflexor", "knee": "extensor"}


@pytest.mark.parametrize(("joint", "angle", "moment"), [("Ankle", "Ankle Dorsi/Plantarflexion", "Ankle Dorsi/Plantarflexion"),
                                                         ("Knee", "Knee Flex/Extension", "Knee Ext/Flexion")])
def test_power_sign_matches_published_power_of_schwartz_2008(joint, angle, moment):
    """Our P = -M * dtheta/dt reproduces the sign of the published power curve (Free speed)."""
    if not SCHWARTZ.is_file():
        pytest.skip(f"normative data not available at {SCHWARTZ}")
    import pandas as pd

    curves = pd.read_csv(SCHWARTZ)
    free = curves[curves["speed_group"] == "Free"]

    def curve(domain, variable):
        rows = free[(free["domain"] == domain) & (free["variable"] == variable)].sort_values("pct_gait_cycle")
        return rows["mean"].to_numpy()

    theta = np.deg2rad(curve("angle", angle))
    m = curve("moment", moment)                         # N.m/kg, plantarflexor / extensor +
    published = curve("power", joint)                   # W/kg, + generated
    # any positive cycle duration gives the same sign; 1 s keeps the scale plausible
    dtheta = np.gradient(theta, np.linspace(0.0, 1.0, theta.size))
    ours = joint_power_W(m, dtheta)
    big = np.abs(published) > 0.3 * np.abs(published).max()   # where the sign is unambiguous
    assert big.sum() >= 4
    assert np.all(np.sign(ours[big]) == np.sign(published[big]))
