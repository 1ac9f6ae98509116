"""Marker labels of other labs mapped to roles (gaitstats.io.c3d.marker_names), on real files' label sets."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gaitstats.errors import GaitDataError
from gaitstats.io.c3d.marker_names import CANONICAL_LABELS, canonical_markers, find_marker_map

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"

#: Qualisys IOR/CAST gait labels as QTM's gait module writes them (issue #31).
QUALISYS = ["L_IAS", "R_IAS", "L_IPS", "R_IPS", "L_FLE", "R_FLE", "L_FAL", "R_FAL", "L_FCC", "R_FCC",
            "L_FM1", "R_FM1", "L_FM2", "R_FM2", "L_FM5", "R_FM5"]


def _labels(name: str) -> list[str]:
    ezc3d = pytest.importorskip("ezc3d")
    path = SHARED / name
    if not path.exists():
        pytest.skip(f"{path} is absent (../shared not checked out)")
    return list(ezc3d.c3d(str(path))["parameters"]["POINT"]["LABELS"]["value"])


def test_qualisys_cast_labels_are_detected_and_every_role_is_found():
    m = find_marker_map(QUALISYS)
    assert m.preset == "qualisys" and m.detected
    assert m.labels["left_heel"] == "L_FCC" and m.labels["right_toe"] == "R_FM2"
    assert m.labels["right_lateral_malleolus"] == "R_FAL" and m.labels["left_asis"] == "L_IAS"
    assert set(m.missing) == {"sacrum", "left_greater_trochanter", "right_greater_trochanter"}


def test_the_motion_analysis_evart_file_is_read_as_cortex_with_its_vsac_sacrum():
    m = find_marker_map(_labels("c3d-corpus/sample_11_evart.c3d"))
    assert m.preset == "cortex"
    assert m.labels["sacrum"] == "VSAC" and m.labels["left_heel"] == "LHEE" and m.labels["right_asis"] == "RASI"


def test_the_bts_style_labels_with_spaces_and_lower_case_are_found():
    m = find_marker_map(_labels("c3d-corpus/sample_28_standing.C3D"))
    assert m.preset == "bts"
    assert (m.labels["right_heel"], m.labels["left_toe"], m.labels["sacrum"]) == ("r heel", "l met", "sacrum")
    assert m.labels["right_lateral_malleolus"] == "r mall" and m.labels["left_asis"] == "l asis"


def test_the_vicon_files_stay_plug_in_gait_and_their_markers_are_unchanged():
    labels = _labels("c3d/test_small.c3d")
    m = find_marker_map(labels)
    assert m.preset == "plug_in_gait" and m.labels["left_heel"] == "LHEE" and m.labels["sacrum"] == "SACR"
    xyz = {label: np.full((2, 3), float(k)) for k, label in enumerate(labels)}
    out = canonical_markers(xyz, m)
    assert set(out) == set(xyz) and all(out[k] is xyz[k] for k in xyz)


def test_a_subject_prefix_and_separators_do_not_matter():
    m = find_marker_map(["Test:L.Heel", "Test:R.Heel", "Test:L.TO", "Test:R.TO", "Test:V.Sacral"])
    assert m.preset == "cortex" and m.labels["left_toe"] == "Test:L.TO" and m.labels["sacrum"] == "Test:V.Sacral"


def test_an_explicit_map_overrides_the_preset_and_names_the_canonical_label():
    labels = ["TLNG", "TLND", "MT1G", "MT1D"]
    m = find_marker_map(labels, explicit={"left_heel": "tlng", "right_heel": "TLND", "left_toe": "MT1G",
                                          "right_toe": "MT1D"})
    assert m.preset == "map" and set(m.from_map) == {"left_heel", "right_heel", "left_toe", "right_toe"}
    xyz = {label: np.full((1, 3), float(k)) for k, label in enumerate(labels)}
    out = canonical_markers(xyz, m)
    assert out[CANONICAL_LABELS["left_heel"]] is xyz["TLNG"] and out["RTOE"] is xyz["MT1D"]


def test_a_file_label_that_is_another_roles_canonical_name_is_not_read_as_that_role():
    # a BTS toe is "r met"; a stray marker called RTOE must not shadow it
    m = find_marker_map(["r heel", "r met", "RTOE"], preset="bts")
    xyz = {"r heel": np.zeros((1, 3)), "r met": np.ones((1, 3)), "RTOE": np.full((1, 3), 9.0)}
    assert m.labels["right_toe"] == "r met"
    assert canonical_markers(xyz, m)["RTOE"] is xyz["r met"]


@pytest.mark.parametrize("kwargs, match", [
    ({"explicit": {"left_foot": "LHEE"}}, "unknown role"),
    ({"explicit": {"left_heel": "HEEL_L"}}, "does not have"),
    ({"preset": "vicon"}, "markers.preset"),
])
def test_bad_maps_are_refused_naming_the_file_and_what_was_expected(kwargs, match):
    with pytest.raises(GaitDataError, match=match) as err:
        find_marker_map(["LHEE", "RHEE"], source="raw/X/c3d/walk.c3d", **kwargs)
    assert str(err.value).startswith("raw/X/c3d/walk.c3d: ")
