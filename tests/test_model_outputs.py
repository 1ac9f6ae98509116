"""C3D model outputs per kg (Plug-in Gait / pyCGM2 / Nexus): read once, never divided twice (issue #15)."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.c3d import read_c3d
from gaitstats.io.c3d.model_outputs import MAX_PER_KG, model_output_units
from gaitstats.signals.kinematics import model_output_body_mass_kg, sagittal_model_outputs

ROOT = Path(__file__).resolve().parents[1]
C3D_DIR = ROOT / ".." / "shared" / "data" / "c3d"
needs_shared = pytest.mark.skipif(not C3D_DIR.is_dir(), reason=f"shared C3D files not found at {C3D_DIR}")
# PROCESSING:Bodymass of the four model-output files of shared/data/c3d (kg; gait-pig.c3d has none)
BODY_MASS = {"treadmill_events.c3d": 55.326, "test_small.c3d": 63.6, "pyCGM2_lower_limb_CGM24_Walking01.c3d": 77.625,
             "gait-pig.c3d": None}


def _read(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        return read_c3d(C3D_DIR / name, strict=False)


@needs_shared
@pytest.mark.parametrize("name", sorted(BODY_MASS))
def test_vicon_model_outputs_are_per_kg_although_their_unit_parameters_say_nmm_and_w(name):
    trial = _read(name)
    assert trial.model_output_units == {"moments": "N*m/kg", "powers": "W/kg"}
    assert trial.body_mass_kg == pytest.approx(BODY_MASS[name], abs=1e-3) if BODY_MASS[name] else trial.body_mass_kg is None


@needs_shared
def test_sagittal_moment_and_power_are_absolute_and_per_kg_exactly_the_files_values():
    """treadmill_events.c3d: the file's own LAnkleMoment (N.mm/kg) and LAnklePower (W/kg, total in z)."""
    import ezc3d

    trial = _read("treadmill_events.c3d")
    mass = model_output_body_mass_kg(trial, 55.33)
    table = sagittal_model_outputs(trial, "left", body_mass_kg=mass)
    raw = ezc3d.c3d(str(C3D_DIR / "treadmill_events.c3d"))
    labels = raw["parameters"]["POINT"]["LABELS"]["value"]
    points = raw["data"]["points"]
    moment_Nmm_per_kg = points[0, labels.index("LAnkleMoment"), :]
    power_W_per_kg = points[2, labels.index("LAnklePower"), :]
    np.testing.assert_allclose(table["ankle_moment_Nm"] / mass, moment_Nmm_per_kg / 1000.0, rtol=1e-12)
    np.testing.assert_allclose(table["ankle_power_W"] / mass, power_W_per_kg, rtol=1e-12)
    # per kg, the peaks are those of a walking adult (Nexus: 1.4-1.5 N.m/kg and 3.6-4.1 W/kg on clean cycles),
    # not 0.03 N.m/kg as when the per-kg values were divided by the mass again
    assert 1.0 < np.nanmax(table["ankle_moment_Nm"]) / mass < 4.0


@needs_shared
def test_pycgm2_outputs_are_chosen_by_their_label_suffix():
    trial = _read("pyCGM2_lower_limb_CGM24_Walking01.c3d")
    pig = sagittal_model_outputs(trial, "left", body_mass_kg=77.625)
    cgm = sagittal_model_outputs(trial, "left", body_mass_kg=77.625, label_suffix="_CGM_2.4")
    np.testing.assert_array_equal(cgm["ankle_angle_rad"], trial.model_outputs["angles"]["LAnkleAngles_CGM_2.4"][:, 0])
    assert not np.allclose(cgm["ankle_angle_rad"], pig["ankle_angle_rad"], equal_nan=True)


def test_the_bundled_simulated_model_outputs_follow_the_vicon_convention():
    trial = read_c3d(ROOT / "raw" / "AMP01" / "c3d" / "mpk_p00.c3d")
    assert trial.model_output_units == {"moments": "N*m/kg", "powers": "W/kg"} and trial.body_mass_kg == 66.0
    assert not trial.warnings


def test_values_too_large_to_be_per_kg_are_read_as_absolute_with_a_note():
    moments = {"LAnkleMoment": np.array([[95.0, 1.0, 2.0], [np.nan, 0, 0]])}   # 95 N.m: an adult's, absolute
    units, notes = model_output_units({"moments": moments}, per_kg=None, path="lab.c3d")
    assert units == {"moments": "N*m"} and "lab.c3d" in notes[0] and "c3d.model_outputs_per_kg" in notes[0]
    per_kg = {"LAnkleMoment": np.array([[MAX_PER_KG["moments"] * 0.99, 0, 0]])}
    assert model_output_units({"moments": per_kg}, per_kg=None, path="lab.c3d") == ({"moments": "N*m/kg"}, [])
    # the lab's word wins
    assert model_output_units({"moments": moments}, per_kg=True, path="lab.c3d")[0] == {"moments": "N*m/kg"}


def test_a_body_mass_that_disagrees_with_the_manifest_is_named_and_the_files_is_used():
    from types import SimpleNamespace

    trial = SimpleNamespace(path="s.c3d", body_mass_kg=70.0)
    with pytest.warns(GaitDataWarning, match=r"s.c3d: PROCESSING:Bodymass is 70.00 kg but .* mass_kg 60 kg \(\+16.7 %\)"):
        assert model_output_body_mass_kg(trial, 60.0) == 70.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert model_output_body_mass_kg(trial, 69.0) == 70.0        # within 2 %
        assert model_output_body_mass_kg(SimpleNamespace(path="s", body_mass_kg=None), 61.0) == 61.0


def test_per_kg_outputs_without_any_body_mass_are_refused_naming_the_file():
    from types import SimpleNamespace

    time = np.arange(0.0, 1.0, 0.01)
    trial = SimpleNamespace(path="s.c3d", point_time_s=time, model_output_units={"moments": "N*m/kg"},
                            model_outputs={"angles": {"RAnkleAngles": np.zeros((100, 3))},
                                           "moments": {"RAnkleMoment": np.zeros((100, 3))}})
    with pytest.raises(GaitDataError, match=r"s.c3d: the moments model outputs are per kg .* set mass_kg"):
        sagittal_model_outputs(trial, "right")


def test_a_setting_that_is_not_auto_true_or_false_is_refused():
    with pytest.raises(GaitDataError, match=r"model_outputs_per_kg must be 'auto', true or false .* 'yes'"):
        read_c3d(ROOT / "raw" / "AMP01" / "c3d" / "mpk_p00.c3d", model_outputs_per_kg="yes")
