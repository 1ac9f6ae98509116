"""Data behind the thesis figures made from the pipeline's tables (figures 3.3, 3.7-3.9, 4.5-4.8).

Small tables with known values are built by hand; the tests check that ``figure_data``
selects exactly the right rows and values, that a missing condition is an error naming
it, and that ``build`` returns a figure with the expected axes and leaves the global
matplotlib state alone.
"""

import importlib
import io

import matplotlib
import numpy as np
import pandas as pd
import pytest

from gaitstats.errors import GaitDataError
from gaitstats.figures._style import figure_style, save_figure

PCT = np.linspace(0.0, 100.0, 101)
ALL_SIGNALS = (
    "ankle_angle_deg", "ankle_moment_Nm", "ankle_moment_Nm_per_kg", "ankle_power_W", "ankle_power_W_per_kg",
    "knee_angle_deg", "knee_moment_Nm", "knee_moment_Nm_per_kg", "knee_power_W", "knee_power_W_per_kg",
    "grf_vertical_N", "grf_vertical_BW",
)


def _value(trial: str, signal: str) -> float:
    """A distinct constant per trial x signal, so a wrong selection shows."""
    return float(sum(map(ord, trial)) % 97) + 0.01 * ALL_SIGNALS.index(signal)


def _curves(trials, *, signals=ALL_SIGNALS, n_cycles=10):
    """Curve table: ``trials`` = [(subject, trial, study, {conditions})]; mean = _value, sd = 0.5."""
    frames = []
    for subject, trial, study, conditions in trials:
        for signal in signals:
            frames.append(pd.DataFrame({"subject": subject, "trial": trial, "study": study, **conditions,
                                        "signal": signal, "cycle_pct": PCT, "mean": _value(trial, signal),
                                        "sd": 0.5, "n_cycles": n_cycles}))
    return pd.concat(frames, ignore_index=True)


def _metrics(trials, metrics, *, normalised=True):
    """Metric table: mean = _value-like constant, mean_norm = mean / 2 (healthy_mean = 2)."""
    rows = []
    for subject, trial, study, conditions in trials:
        for k, metric in enumerate(metrics):
            mean = float(sum(map(ord, trial)) % 89) + 0.1 * k
            rows.append({"subject": subject, "trial": trial, "study": study, **conditions, "metric": metric,
                         "mean": mean, "sd": 0.3, "n_cycles": 30,
                         "mean_norm": mean / 2.0 if normalised else np.nan,
                         "sd_norm": 0.15 if normalised else np.nan, "healthy_mean": 2.0 if normalised else np.nan})
    return pd.DataFrame(rows)


SET_TRIALS = [("S1", f"set_{s}", "reference_angle_sets",
               {"set": s, "speed_m_s": 0.7, "slope_deg": 0.0, "device": "L-shape simulator"}) for s in "ABCD"]
CVD_TRIALS = [("P1", tid, "continuous_vs_discrete",
               {"controller": c, "speed_m_s": 0.67, "slope_deg": 0.0, "device": "AMPRO II"})
              for tid, c in (("d1", "discrete"), ("c1", "continuous"))]


def _slope_trials():
    """An amputee P1 (AMPRO II and microprocessor knee, 0.54 m/s, and a 0.72 m/s level
    trial) and an able-bodied Q7 (AMPRO II, -10..+10 deg at 0.62 m/s)."""
    out = []
    for dev, prefix in (("AMPRO II", "amp"), ("microprocessor knee", "mpk")):
        for s in (-5.0, 0.0, 5.0):
            out.append(("P1", f"{prefix}_{s:+.0f}", "slopes", {"device": dev, "slope_deg": s, "speed_m_s": 0.54}))
    out.append(("P1", "amp_fast", "slopes", {"device": "AMPRO II", "slope_deg": 0.0, "speed_m_s": 0.72}))
    for s in (-10.0, -5.0, 0.0, 5.0, 10.0):
        out.append(("Q7", f"ab_{s:+.0f}", "slopes", {"device": "AMPRO II", "slope_deg": s, "speed_m_s": 0.62}))
    return out


def _portrait_tables():
    rows, lyap = [], []
    for tid, c, lam in (("d1", "discrete", -0.04), ("c1", "continuous", -0.11)):
        for cycle in range(6):
            half = "A" if cycle < 3 else "B"
            t = cycle + np.linspace(0.0, 0.99, 12)
            rows.append(pd.DataFrame({"subject": "P1", "trial": tid, "study": "continuous_vs_discrete",
                                      "controller": c, "cycle": cycle, "half": half, "time_s": t,
                                      "ankle_angle_deg": 10 * np.sin(2 * np.pi * t),
                                      "ankle_velocity_deg_per_s": 60 * np.cos(2 * np.pi * t), "is_toe_off": 0}))
            rows.append(pd.DataFrame({"subject": "P1", "trial": tid, "study": "continuous_vs_discrete",
                                      "controller": c, "cycle": [cycle], "half": [half], "time_s": [cycle + 0.62],
                                      "ankle_angle_deg": [-8.0 - cycle], "ankle_velocity_deg_per_s": [-90.0 + cycle],
                                      "is_toe_off": [1]}))
        lyap.append({"subject": "P1", "trial": tid, "study": "continuous_vs_discrete", "controller": c,
                     "speed_m_s": 0.67, "exponent_per_cycle": lam, "standard_error": 0.01, "ci95_low": lam - 0.02,
                     "ci95_high": lam + 0.02, "r_squared": 0.9, "multiplier_per_cycle": np.exp(lam), "n_pairs": 3,
                     "fit_window": "", "scaled": True})
    return pd.concat(rows, ignore_index=True), pd.DataFrame(lyap)


SLOPE_METRICS = ("peak_ankle_power_W_per_kg", "peak_dorsiflexion_deg", "stance_pct")
CVD_METRICS = ("peak_dorsiflexion_deg", "grf_peak1_BW", "grf_peak2_BW", "peak_ankle_power_W_per_kg", "stance_pct")


def _inputs(module):
    if module == "ankle_phase_portrait":
        portrait, lyapunov = _portrait_tables()
        return {"portrait": portrait, "lyapunov": lyapunov}
    if module == "normalized_peaks_by_scheme":
        return {"metrics": _metrics(CVD_TRIALS, CVD_METRICS)}
    if module == "peak_push_off_power_by_slope":
        return {"metrics": _metrics(_slope_trials(), SLOPE_METRICS)}
    trials = {"ankle_curves_by_set": SET_TRIALS, "discrete_vs_continuous_curves": CVD_TRIALS}.get(module)
    trials = trials if trials is not None else _slope_trials()
    return {"curves": _curves(trials), "metrics": _metrics(trials, SLOPE_METRICS)}


def _fig(module):
    return importlib.import_module(f"gaitstats.figures.{module}")


def _check_curves(data, expected):
    """Every (panel, series) of ``data`` is one flat curve with the value of its trial x signal."""
    got = {}
    for (panel, series), g in data.groupby(["figure_panel", "series"]):
        assert len(g) == len(PCT) and np.allclose(g["cycle_pct"], PCT)
        assert g["trial"].nunique() == 1 and g["signal"].nunique() == 1
        trial, signal = g["trial"].iloc[0], g["signal"].iloc[0]
        assert np.allclose(g["mean"], _value(trial, signal)) and np.allclose(g["sd"], 0.5)
        got[(panel, series)] = (trial, signal)
    assert got == expected


# ---- figure 3.3 --------------------------------------------------------------------------

def test_fig3_3_selects_angle_torque_power_per_set():
    curves = pd.concat([_curves(SET_TRIALS), _curves(CVD_TRIALS)], ignore_index=True)  # other study ignored
    data = _fig("ankle_curves_by_set").figure_data({"curves": curves})
    expected = {}
    for s in "ABCD":
        for panel, signal in (("A", "ankle_angle_deg"), ("B", "ankle_moment_Nm_per_kg"),
                              ("C", "ankle_power_W_per_kg")):
            expected[(panel, f"Set {s}")] = (f"set_{s}", signal)
    _check_curves(data, expected)
    raw = _fig("ankle_curves_by_set").figure_data({"curves": curves}, per_kg=False)
    assert set(raw["signal"]) == {"ankle_angle_deg", "ankle_moment_Nm", "ankle_power_W"}


def test_fig3_3_missing_set_names_it():
    curves = _curves(SET_TRIALS[:3])
    with pytest.raises(GaitDataError, match="set = 'D'"):
        _fig("ankle_curves_by_set").figure_data({"curves": curves})


def test_fig3_3_two_subjects_need_a_choice():
    other = [("S2", f"b_{s}", "reference_angle_sets", {"set": s}) for s in "ABCD"]
    curves = pd.concat([_curves(SET_TRIALS), _curves(other)], ignore_index=True)
    with pytest.raises(GaitDataError, match="subject="):
        _fig("ankle_curves_by_set").figure_data({"curves": curves})
    data = _fig("ankle_curves_by_set").figure_data({"curves": curves}, subject="S2")
    assert set(data["subject"]) == {"S2"}


# ---- figure 3.7 --------------------------------------------------------------------------

def test_fig3_7_selects_seven_panels_per_scheme():
    data = _fig("discrete_vs_continuous_curves").figure_data({"curves": _curves(CVD_TRIALS)})
    panels = {"A": "ankle_angle_deg", "B": "knee_angle_deg", "C": "ankle_moment_Nm_per_kg",
              "D": "knee_moment_Nm_per_kg", "E": "ankle_power_W_per_kg", "F": "knee_power_W_per_kg",
              "G": "grf_vertical_BW"}
    expected = {(p, name): (tid, sig) for p, sig in panels.items()
                for tid, name in (("d1", "Discrete"), ("c1", "Continuous"))}
    _check_curves(data, expected)


def test_fig3_7_missing_signal_or_scheme():
    no_grf = _curves(CVD_TRIALS, signals=[s for s in ALL_SIGNALS if not s.startswith("grf")])
    with pytest.raises(GaitDataError, match="grf_vertical_BW"):
        _fig("discrete_vs_continuous_curves").figure_data({"curves": no_grf})
    with pytest.raises(GaitDataError, match="controller = 'continuous'"):
        _fig("discrete_vs_continuous_curves").figure_data({"curves": _curves(CVD_TRIALS[:1])})


# ---- figure 3.8 --------------------------------------------------------------------------

def test_fig3_8_bars_are_the_normalised_means():
    metrics = _metrics(CVD_TRIALS, CVD_METRICS)
    data = _fig("normalized_peaks_by_scheme").figure_data({"metrics": metrics})
    assert len(data) == 6
    assert list(dict.fromkeys(data["metric"])) == ["peak_dorsiflexion_deg", "grf_peak1_BW",
                                                   "peak_ankle_power_W_per_kg"]
    for _, r in data.iterrows():
        src = metrics[(metrics["controller"] == r["controller"]) & (metrics["metric"] == r["metric"])]
        assert len(src) == 1
        assert r["mean_norm"] == src["mean_norm"].iloc[0] and r["sd_norm"] == src["sd_norm"].iloc[0]
    second = _fig("normalized_peaks_by_scheme").figure_data({"metrics": metrics}, grf_metric="grf_peak2_BW")
    assert "grf_peak2_BW" in set(second["metric"]) and "grf_peak1_BW" not in set(second["metric"])


def test_fig3_8_needs_normalised_values():
    metrics = _metrics(CVD_TRIALS, CVD_METRICS, normalised=False)
    with pytest.raises(GaitDataError, match="mean_norm"):
        _fig("normalized_peaks_by_scheme").figure_data({"metrics": metrics})


# ---- figure 3.9 --------------------------------------------------------------------------

def test_fig3_9_toe_off_circles_and_exponent():
    portrait, lyapunov = _portrait_tables()
    data = _fig("ankle_phase_portrait").figure_data({"portrait": portrait, "lyapunov": lyapunov})
    assert len(data) == len(portrait)
    for panel, c, lam in (("A", "discrete", -0.04), ("B", "continuous", -0.11)):
        rows = data[data["figure_panel"] == panel]
        assert set(rows["controller"]) == {c}
        toe = rows[rows["is_toe_off"] == 1].sort_values("cycle")
        src = portrait[(portrait["controller"] == c) & (portrait["is_toe_off"] == 1)].sort_values("cycle")
        assert np.allclose(toe["ankle_angle_deg"], src["ankle_angle_deg"])
        assert np.allclose(toe["ankle_velocity_deg_per_s"], src["ankle_velocity_deg_per_s"])
        assert np.allclose(rows["exponent_per_cycle"], lam)
        assert np.allclose(rows["ci95_low"], lam - 0.02) and np.allclose(rows["ci95_high"], lam + 0.02)


def test_fig3_9_missing_exponent_or_half():
    portrait, lyapunov = _portrait_tables()
    with pytest.raises(GaitDataError, match="lyapunov table has 0 rows"):
        _fig("ankle_phase_portrait").figure_data({"portrait": portrait, "lyapunov": lyapunov.iloc[:1]})
    one_half = portrait[~((portrait["controller"] == "discrete") & (portrait["half"] == "B"))]
    with pytest.raises(GaitDataError, match="both halves"):
        _fig("ankle_phase_portrait").figure_data({"portrait": one_half, "lyapunov": lyapunov})


# ---- figures 4.5-4.7 ---------------------------------------------------------------------

def test_fig4_5_two_level_speeds_of_the_powered_device():
    data = _fig("level_walking_speeds").figure_data({"curves": _curves(_slope_trials())})
    panels = {"A1": "ankle_angle_deg", "A2": "ankle_moment_Nm_per_kg", "K1": "knee_angle_deg",
              "K2": "knee_moment_Nm_per_kg"}
    expected = {(p, label): (tid, sig) for p, sig in panels.items()
                for tid, label in (("amp_+0", "0.54 m/s"), ("amp_fast", "0.72 m/s"))}
    _check_curves(data, expected)


def test_toe_off_line_is_the_trials_mean_stance_pct():
    trials = _slope_trials()
    metrics = _metrics(trials, SLOPE_METRICS)
    data = _fig("level_walking_speeds").figure_data({"curves": _curves(trials), "metrics": metrics})
    stance = metrics[metrics["metric"] == "stance_pct"].set_index("trial")["mean"]
    for trial, rows in data.groupby("trial"):
        assert np.allclose(rows["toe_off_pct"], stance[trial])
    without = _fig("level_walking_speeds").figure_data({"curves": _curves(trials)})
    assert without["toe_off_pct"].isna().all()
    without_stance = metrics[metrics["metric"] != "stance_pct"]
    data = _fig("level_walking_speeds").figure_data({"curves": _curves(trials), "metrics": without_stance})
    assert data["toe_off_pct"].isna().all()


def test_fig4_5_missing_speed_names_it():
    curves = _curves([t for t in _slope_trials() if t[1] != "amp_fast"])
    with pytest.raises(GaitDataError, match="speed_m_s = 0.72"):
        _fig("level_walking_speeds").figure_data({"curves": curves})


def test_fig4_6_amputee_devices_by_slope():
    data = _fig("amputee_slopes").figure_data({"curves": _curves(_slope_trials())})
    assert set(data["subject"]) == {"P1"} and set(data["speed_m_s"]) == {0.54}
    signals = ("ankle_angle_deg", "ankle_moment_Nm_per_kg", "knee_angle_deg", "knee_moment_Nm_per_kg")
    expected = {}
    for prefix, dev in (("A", "amp"), ("M", "mpk")):
        for k, sig in enumerate(signals, start=1):
            for s, label in ((-5, "−5°"), (0, "0°"), (5, "+5°")):
                expected[(f"{prefix}{k}", label)] = (f"{dev}_{s:+.0f}", sig)
    _check_curves(data, expected)


def test_fig4_6_missing_device_slope_names_it():
    curves = _curves([t for t in _slope_trials() if t[1] != "mpk_+5"])
    with pytest.raises(GaitDataError, match="slope_deg = 5.0"):
        _fig("amputee_slopes").figure_data({"curves": curves})


def test_fig4_7_able_bodied_up_and_down():
    data = _fig("able_bodied_slopes").figure_data({"curves": _curves(_slope_trials())})
    assert set(data["subject"]) == {"Q7"}
    up = data[data["figure_panel"].str.startswith("U")]
    down = data[data["figure_panel"].str.startswith("D")]
    assert sorted(up["slope_deg"].unique()) == [0.0, 5.0, 10.0]
    assert sorted(down["slope_deg"].unique()) == [-10.0, -5.0, 0.0]
    assert set(data["figure_panel"]) == {f"{p}{k}" for p in "UD" for k in range(1, 5)}
    u4 = data[(data["figure_panel"] == "U4") & (data["series"] == "+10°")]
    assert np.allclose(u4["mean"], _value("ab_+10", "knee_moment_Nm_per_kg"))


def test_fig4_7_missing_slope_names_it():
    curves = _curves([t for t in _slope_trials() if t[1] != "ab_-10"])
    with pytest.raises(GaitDataError, match="slope_deg = -10.0"):
        _fig("able_bodied_slopes").figure_data({"curves": curves})


# ---- figure 4.8 --------------------------------------------------------------------------

def test_fig4_8_one_row_per_device_and_slope():
    metrics = _metrics(_slope_trials(), SLOPE_METRICS)
    data = _fig("peak_push_off_power_by_slope").figure_data({"metrics": metrics})
    assert len(data) == 3 + 3 + 5
    assert not data.duplicated(["group", "slope_deg"]).any()
    assert "amp_fast" not in set(data["trial"])  # the 0.72 m/s level trial is not a slope trial
    assert set(data.loc[data["group"] == "Able-bodied, AMPRO II", "subject"]) == {"Q7"}
    assert set(data.loc[data["group"] == "Amputee, microprocessor knee", "device"]) == {"microprocessor knee"}
    src = metrics[metrics["metric"] == "peak_ankle_power_W_per_kg"].set_index("trial")
    for _, r in data.iterrows():
        assert r["mean"] == src.loc[r["trial"], "mean"] and r["sd"] == src.loc[r["trial"], "sd"]


def test_fig4_8_missing_slope_names_it():
    metrics = _metrics([t for t in _slope_trials() if t[1] != "mpk_-5"], SLOPE_METRICS)
    with pytest.raises(GaitDataError, match="slope_deg = -5.0"):
        _fig("peak_push_off_power_by_slope").figure_data({"metrics": metrics})


# ---- all figures -------------------------------------------------------------------------

N_AXES = {
    "ankle_curves_by_set": 3, "discrete_vs_continuous_curves": 7, "normalized_peaks_by_scheme": 1,
    "ankle_phase_portrait": 2, "level_walking_speeds": 4, "amputee_slopes": 8, "able_bodied_slopes": 8,
    "peak_push_off_power_by_slope": 1,
}


def test_missing_input_table_is_an_error():
    for module in N_AXES:
        with pytest.raises(GaitDataError, match="needs the"):
            _fig(module).figure_data({})


@pytest.mark.parametrize("module", sorted(N_AXES))
def test_build_returns_figure_and_leaves_rcparams(module, tmp_path):
    from matplotlib.figure import Figure

    mod = _fig(module)
    assert mod.NAME.startswith(f"fig{mod.THESIS_FIGURE.replace('.', '_')}_")
    before = dict(matplotlib.rcParams)
    fig = mod.build(mod.figure_data(_inputs(module)))
    assert isinstance(fig, Figure)
    assert len(fig.axes) == N_AXES[module]
    if module == "ankle_curves_by_set":
        assert len(fig.axes[1].child_axes) == 2  # the foot-drop and heel-off insets
    if module == "normalized_peaks_by_scheme":  # the renderer's save path once; the others are drawn small
        save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
        assert (tmp_path / "f.png").stat().st_size > 0
    else:
        with figure_style():
            fig.savefig(io.BytesIO(), format="png", dpi=40)
    after = dict(matplotlib.rcParams)
    assert after.keys() == before.keys()
    assert all(np.all(after[k] == before[k]) if not isinstance(before[k], str) else after[k] == before[k]
               for k in before)
