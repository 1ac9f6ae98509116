"""Tests for gaitstats.signals.kinematics: the sagittal ankle angle from markers."""

import numpy as np
import pytest
from conftest import simulated_c3d_trials

from gaitstats.errors import GaitDataError
from gaitstats.signals.kinematics import (
    ankle_angle_from_c3d,
    sagittal_ankle_angle_rad,
    sagittal_basis,
    sagittal_model_outputs,
)

#: (raw folder, truth folder) pairs written by `gaitstats simulate`, tiny set first.


def _leg(shank_rad, ankle_rad, *, prefix="R", forward=(0.0, -1.0, 0.0), up=(0.0, 0.0, 1.0),
         lateral=(-1.0, 0.0, 0.0)):
    """Markers (m) of a planar leg: shank rotated forward from vertical, ankle dorsiflexed."""
    f, u, lat = (np.asarray(v, dtype=float) for v in (forward, up, lateral))
    shank_rad, ankle_rad = np.broadcast_arrays(np.atleast_1d(shank_rad), np.atleast_1d(ankle_rad))
    foot_rad = shank_rad - ankle_rad          # toe-down rotation of the foot from horizontal

    def along(fwd, vert):
        return np.asarray(fwd)[:, None] * f + np.asarray(vert)[:, None] * u

    # lateral marker offsets (out of the sagittal plane) must not matter
    knee = np.array([0.1, 0.2, 0.0]) + 0.5 * u + 0.05 * lat + np.zeros((shank_rad.size, 1))
    ankle = knee + along(0.4 * np.sin(shank_rad), -0.4 * np.cos(shank_rad)) - 0.015 * lat
    heel = ankle + along(-0.05 * np.cos(foot_rad), 0.05 * np.sin(foot_rad) - 0.06)
    toe = ankle + along(0.15 * np.cos(foot_rad), -0.15 * np.sin(foot_rad) - 0.06) + 0.01 * lat
    return {prefix + "KNE": knee, prefix + "ANK": ankle, prefix + "HEE": heel, prefix + "TOE": toe}


def test_angle_of_a_planar_leg_dorsiflexion_positive():
    ankle = np.deg2rad([-20.0, -5.0, 0.0, 10.0, 25.0])
    shank = np.deg2rad([-10.0, 0.0, 15.0, 30.0, -25.0])
    got = sagittal_ankle_angle_rad(_leg(shank, ankle), side="right", walking_axis=(0, -1, 0), vertical_axis=2)
    np.testing.assert_allclose(got, ankle, atol=1e-12)


def test_toe_up_with_vertical_shank_is_dorsiflexion():
    # shank vertical, toe raised 10 deg above the horizontal (towards the shank)
    up, fwd = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    markers = {"LKNE": np.array([[0.0, 0.0, 0.5]]), "LANK": np.array([[0.0, 0.0, 0.1]]),
               "LHEE": np.array([[-0.05, 0.0, 0.05]]),
               "LTOE": np.array([[-0.05, 0.0, 0.05]]) + 0.2 * (np.cos(0.1745) * fwd + np.sin(0.1745) * up)}
    got = sagittal_ankle_angle_rad(markers, side="left", walking_axis=0, vertical_axis=2)
    assert got[0] == pytest.approx(0.1745, abs=1e-9)


def test_independent_of_the_lab_frame_and_lateral_offsets():
    ankle = np.deg2rad(np.linspace(-20, 15, 8))
    shank = np.deg2rad(np.linspace(30, -20, 8))
    # walking along +x, y up (a lab frame with a different vertical axis), left leg
    markers = _leg(shank, ankle, prefix="L", forward=(1, 0, 0), up=(0, 1, 0), lateral=(0, 0, 1))
    got = sagittal_ankle_angle_rad(markers, side="left", walking_axis=np.array([2.0, 0.3, 0.0]),
                                   vertical_axis=1)
    np.testing.assert_allclose(got, ankle, atol=1e-12)


def test_walking_backwards_frame_changes_the_sign():
    """The walking direction matters: reversed, the angle is -(angle) - 180 deg (wrapped)."""
    ankle = np.deg2rad([5.0, 12.0])
    markers = _leg(np.zeros(2), ankle)
    got = sagittal_ankle_angle_rad(markers, side="right", walking_axis=(0, 1, 0), vertical_axis=2)
    np.testing.assert_allclose(np.cos(got), np.cos(-ankle - np.pi), atol=1e-12)


def test_gaps_give_nan_only_there():
    ankle = np.deg2rad(np.linspace(-10, 10, 6))
    markers = _leg(np.zeros(6), ankle)
    markers["RTOE"][2] = np.nan
    got = sagittal_ankle_angle_rad(markers, side="right", walking_axis=(0, -1, 0), vertical_axis=2)
    assert np.isnan(got[2]) and np.isfinite(np.delete(got, 2)).all()
    np.testing.assert_allclose(np.delete(got, 2), np.delete(ankle, 2), atol=1e-12)


def test_missing_markers_name_the_file_and_the_markers():
    markers = _leg(np.zeros(3), np.zeros(3))
    del markers["RHEE"]
    with pytest.raises(GaitDataError, match=r"trial\.c3d.*\['RHEE'\] missing.*expected \['RKNE', 'RANK', "
                                            r"'RHEE', 'RTOE'\].*found \['RANK', 'RKNE', 'RTOE'\]"):
        sagittal_ankle_angle_rad(markers, side="right", walking_axis=1, vertical_axis=2, source="trial.c3d")
    with pytest.raises(GaitDataError, match="LKNE"):
        sagittal_ankle_angle_rad(markers, side="left", walking_axis=1, vertical_axis=2)


def test_refuses_bad_side_and_vertical_walking_direction():
    markers = _leg(np.zeros(3), np.zeros(3))
    with pytest.raises(GaitDataError, match="side must be"):
        sagittal_ankle_angle_rad(markers, side="both", walking_axis=1, vertical_axis=2)
    with pytest.raises(GaitDataError, match="vertical"):
        sagittal_basis((0, 0, 1), 2)
    with pytest.raises(GaitDataError, match="unknown"):
        sagittal_basis(None, 2)


@pytest.mark.parametrize(("folder", "entry", "truth"), simulated_c3d_trials())
def test_simulated_marker_angle_is_the_encoder_angle(folder, entry, truth):
    """The simulator's markers carry the logged ankle angle (same sign, no offset)."""
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.prosthesis_log import read_controller_log

    c3d = read_c3d(folder / entry["files"]["c3d"])
    log = read_controller_log(folder / entry["files"]["controller_log"])
    time, angle = ankle_angle_from_c3d(c3d, truth["prosthetic_side"])
    on_log = time + truth["controller"]["time_offset_s"]
    inside = (on_log > log.time_s[0]) & (on_log < log.time_s[-1])
    encoder = np.interp(on_log[inside], log.time_s, log.data["ankle_angle_rad"].to_numpy())
    assert inside.sum() > 100
    np.testing.assert_allclose(angle[inside], encoder, atol=1e-3)


def _model_c3d(**outputs):
    from types import SimpleNamespace

    time = np.arange(0.0, 1.0, 0.01)
    return SimpleNamespace(path="trial.c3d", point_time_s=time, model_outputs=outputs)


def test_model_outputs_give_the_sagittal_component_of_the_asked_side_and_its_rate():
    time = np.arange(0.0, 1.0, 0.01)
    ankle = np.stack([0.2 * np.sin(2 * np.pi * time), np.ones_like(time), np.zeros_like(time)], axis=1)
    c3d = _model_c3d(angles={"RAnkleAngles": ankle, "LAnkleAngles": -ankle},
                     moments={"RAnkleMoment": 3.0 * ankle})
    table = sagittal_model_outputs(c3d, "right")
    assert list(table.columns) == ["time_s", "ankle_angle_rad", "ankle_velocity_rad_s", "ankle_moment_Nm"]
    np.testing.assert_array_equal(table["ankle_angle_rad"], ankle[:, 0])
    np.testing.assert_array_equal(table["ankle_moment_Nm"], 3.0 * ankle[:, 0])
    # d/dt 0.2 sin(2 pi t) = 0.4 pi cos(2 pi t); central differences at 100 Hz: error < 0.2 % of the peak
    core = slice(1, -1)
    np.testing.assert_allclose(table["ankle_velocity_rad_s"][core], 0.4 * np.pi * np.cos(2 * np.pi * time)[core],
                               atol=2e-3 * 0.4 * np.pi)


def test_model_outputs_without_that_sides_ankle_angles_are_refused_naming_the_file():
    with pytest.raises(GaitDataError, match=r"trial.c3d: no LAnkleAngles .* found angles \['RAnkleAngles'\]"):
        sagittal_model_outputs(_model_c3d(angles={"RAnkleAngles": np.zeros((100, 3))}), "left")
    with pytest.raises(GaitDataError, match="must be 'left' or 'right'"):
        sagittal_model_outputs(_model_c3d(angles={}), None)
