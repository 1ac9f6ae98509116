"""Tests for the reference family fits (gaitstats.impedance.reference) and the impedance job's file list."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import load_script
from numpy.testing import assert_allclose

from gaitstats.config import apply_defaults
from gaitstats.errors import GaitDataError
from gaitstats.impedance import reference
from gaitstats.workflow import impedance as job

ROOT = Path(__file__).resolve().parents[1]
SCHWARTZ = ROOT / ".." / "shared" / "data" / "reference" / "schwartz2008"


def test_bundled_reference_holds_five_childrens_speed_groups_slowest_first():
    table = reference.read_reference("schwartz2008_children")
    assert reference.conditions(table) == list(reference.GROUPS)
    assert "children" in reference.BUNDLED["schwartz2008_children"][1]
    assert table.groupby("condition").size().eq(51).all()
    t, theta, omega, tau, phi, speed = reference.condition_curves(table, "Free", "ankle")
    assert (phi, t[0], t[-1]) == (0.59, 0.0, 1.0)   # ipsilateral foot off 59 %, whole cycle
    assert 0.4 < speed < 0.45                        # dimensionless speed of the Free group
    assert np.max(np.abs(theta)) < 0.5               # degrees were converted to rad


@pytest.mark.skipif(not SCHWARTZ.is_dir(), reason=f"Schwartz 2008 reference data not found at {SCHWARTZ}")
def test_bundled_reference_is_what_its_generator_makes_from_the_shared_tables():
    path = ROOT / "src" / "gaitstats" / "data" / "make_impedance_reference.py"
    module = load_script(path, "make_impedance_reference")
    assert module.main(str(SCHWARTZ)) == (path.parent / "impedance_reference_schwartz2008.csv").read_text()


def test_schwartz_velocity_is_the_angle_slope_over_the_stride_time():
    # two groups of a made-up long table: a sine angle of 10 deg, cadence 1 -> stride 2 sqrt(L/g)
    pct = np.arange(0.0, 101.0, 2.0)
    rows, events, desc = [], [], []
    for group in reference.GROUPS:
        for domain, var in (("angle", "Ankle Dorsi/Plantarflexion"), ("angle", "Knee Flex/Extension"),
                            ("moment", "Ankle Dorsi/Plantarflexion"), ("moment", "Knee Ext/Flexion")):
            rows.append(pd.DataFrame({"domain": domain, "variable": var, "pct_gait_cycle": pct, "speed_group": group,
                                      "mean": 10.0 * np.sin(2 * np.pi * pct / 100.0)}))
        events.append({"parameter": "Ipsilateral Foot Off", "speed_group": group, "mean": 60.0})
        desc += [{"parameter": "Dimensionless Cadence", "speed_group": group, "mean": 1.0},
                 {"parameter": "Dimensionless Speed", "speed_group": group, "mean": 0.4}]
    table = reference.schwartz_curves_table(pd.concat(rows), pd.DataFrame(events), pd.DataFrame(desc),
                                            leg_length_m=0.5)
    stride_s = 2.0 * np.sqrt(0.5 / 9.81)
    inner = table[(table["condition"] == "Free") & table["cycle_pct"].between(10, 90)]
    exact = 10.0 * 2 * np.pi * np.cos(2 * np.pi * inner["cycle_pct"] / 100.0) / stride_s
    # central differences of a 2 % grid: relative error (2 pi 0.02)^2 / 6 = 0.26 % of the amplitude
    assert_allclose(inner["ankle_velocity_deg_per_s"], exact, atol=0.003 * 20 * np.pi / stride_s)


def test_reference_without_a_condition_value_column_is_refused_naming_it(tmp_path):
    path = tmp_path / "lab.csv"
    pd.DataFrame({"condition": ["a"], "cycle_pct": [0.0]}).to_csv(path, index=False)
    with pytest.raises(GaitDataError, match=r"lab.csv: no column\(s\) \['condition_value', 'stance_end_pct'\]"):
        reference.read_reference(str(path))
    with pytest.raises(GaitDataError, match="is not a file.*schwartz2008_children"):
        reference.read_reference(str(tmp_path / "missing.csv"))


def test_family_map_of_the_childrens_ankle_fits_each_group_and_its_basis_rebuilds_their_K():
    table = reference.read_reference("schwartz2008_children")
    fits, family, results = reference.family_map(table, "ankle", mass_kg=70.0, theta_ref_deg=(-30.0, 30.0))
    assert list(fits["condition"]) == list(reference.GROUPS)
    assert (fits["max_violation"] <= 1e-6).all() and (fits["iterations"] < 36).all()   # thesis: 36 iterations
    assert (fits["torque_rms_error_pct_of_peak"] < 15.0).all()   # docs/impedance.md: 1.4-13 % at the ankle
    # two uncentred components: weights x basis give each group's K up to the unexplained share
    u = family.u_grid
    K = np.array([r.parameters(u * r.stance_end * (1 - 1e-12))[0] for r in results])
    rebuilt = family.weights_K @ family.basis_K
    unexplained = 1.0 - family.explained_K.sum()
    assert np.sum((K - rebuilt) ** 2) / np.sum(K**2) == pytest.approx(unexplained, abs=1e-12)


def test_discrete_sets_start_their_sections_at_the_conditions_toe_off():
    table = reference.read_reference("schwartz2008_children")
    fits, results = reference.discrete_set_fits(table, "VerySlow", "ankle", sets=("B",))
    assert_allclose(results["B"].section_starts, [0.0, 0.40 * 0.68 / 0.63, 0.68])
    assert fits["max_violation"].iloc[0] <= 1e-6


def test_impedance_job_names_its_files_and_none_when_the_reference_is_null():
    config = apply_defaults({"raw_dir": "raw", "studies": {}})
    outputs = job.impedance_outputs(config)
    assert outputs["continuous_fits"] == "results/impedance/continuous_fits.csv"
    assert outputs["impedance_fit_torque.png"] == "results/impedance/figA_1_impedance_fit_torque.png"
    assert len(outputs) == len(job.TABLES) + 3 * len(job.FIGURE_MODULES)
    assert Path(job.reference_file(config)[0]).is_file()
    config["impedance"]["reference"] = None
    assert job.impedance_outputs(config) == {} and job.reference_file(config) == []
