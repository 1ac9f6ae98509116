"""Any lab's C3D runs (issue #31): real walking files of other labs and systems, without model outputs.

Each subject folder is made as a new user would make one (tests/real_folders.OTHER_LABS): one real C3D
of ../shared/data, its own lab's marker names, the file's model outputs left unread where it has them
(subject.yaml ``settings: {model_outputs: {use: false}}``), a marker map where the labels are not a
built-in preset's.  Every number is checked against the file read independently with ezc3d and numpy.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import real_folders
from conftest import run_snakemake

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not real_folders.other_labs_available(), reason="../shared/data (real C3D files) is absent"),
]

CUTOFF_HZ = 20.0          # the bundled config's GRF cut-off
WITH_PLATES = [s for s in real_folders.OTHER_LABS if s != "MAR01"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    work = real_folders.build_other_labs(tmp_path_factory.mktemp("other_labs"))
    run_snakemake(work, "--cores", "2")
    return work


def _c3d(subject: str):
    import ezc3d

    folder, name, *_ = real_folders.OTHER_LABS[subject]
    return ezc3d.c3d(str(real_folders.SHARED / folder / name), extract_forceplat_data=True)


def _csv(work: Path, *parts: str) -> pd.DataFrame:
    table = pd.read_csv(work.joinpath("results", *parts), dtype={"excluded": str, "kinetics_excluded": str})
    for col in ("excluded", "kinetics_excluded"):
        if col in table:
            table[col] = table[col].fillna("")
    return table


def _report(work: Path, subject: str) -> dict:
    return json.loads((work / "results" / "ingest" / subject / "walk.json").read_text())


def _point_time(c) -> np.ndarray:
    return (int(c["header"]["points"]["first_frame"]) + np.arange(c["data"]["points"].shape[2])) / float(
        c["header"]["points"]["frame_rate"])


def _file_events(c) -> pd.DataFrame:
    """EVENT:CONTEXTS / LABELS / TIMES of the Nexus convention, as side, kind, time_s."""
    ev = c["parameters"].get("EVENT", {})
    if not ev or not ev.get("LABELS", {}).get("value"):
        return pd.DataFrame(columns=["side", "kind", "time_s"])
    times = np.asarray(ev["TIMES"]["value"], dtype=float)
    kinds = {"Foot Strike": "heel_strike", "Foot Off": "toe_off"}
    rows = [(ctx.strip().lower(), kinds[lab.strip()], 60.0 * times[0, i] + times[1, i])
            for i, (ctx, lab) in enumerate(zip(ev["CONTEXTS"]["value"], ev["LABELS"]["value"]))
            if lab.strip() in kinds and ctx.strip() in ("Left", "Right")]
    return pd.DataFrame(rows, columns=["side", "kind", "time_s"])


def _plate_forces(c):
    """Each plate's vertical force from ezc3d, upwards, less its unloaded level, 20-Hz zero-lag Butterworth."""
    from scipy.signal import butter, sosfiltfilt

    rate = float(c["header"]["analogs"]["frame_rate"])
    ratio = int(round(rate / float(c["header"]["points"]["frame_rate"])))
    out = []
    for plate in c["data"]["platform"]:
        fz = np.asarray(plate["force"][2], dtype=float)
        fz = fz if np.max(fz) > -np.min(fz) else -fz
        unloaded = fz < np.min(fz) + 0.05 * (np.max(fz) - np.min(fz))
        fz = fz - np.median(fz[unloaded])
        out.append(sosfiltfilt(butter(2, CUTOFF_HZ / (rate / 2), output="sos"), fz))
    time = (int(c["header"]["points"]["first_frame"]) * ratio + np.arange(out[0].size)) / rate
    return time, out


def _onsets(time: np.ndarray, force: np.ndarray, threshold_N: float = 20.0) -> np.ndarray:
    return time[1:][(force[1:] >= threshold_N) & (force[:-1] < threshold_N)]


# --------------------------------------------------------------------------- tests
def test_every_job_succeeds_and_each_trial_says_what_it_gives(run):
    for subject in real_folders.OTHER_LABS:
        report = _report(run, subject)
        assert report["kinematics"].startswith("absent: "), subject
        assert (run / "results" / "spatiotemporal" / subject / "walk.csv").is_file()
        metrics = _csv(run, "metrics", subject, "walk.csv")
        assert "stance_pct" in set(metrics["metric"]), subject
        if subject in WITH_PLATES:
            assert {"grf_peak1_N", "grf_peak2_N"} <= set(metrics["metric"]), subject
    assert (run / "results" / "spatiotemporal" / "other_labs.csv").is_file()
    assert (run / "results" / "curves" / "other_labs.csv").is_file()


def test_the_marker_presets_are_detected_and_reported(run):
    assert _report(run, "SMA01")["markers"]["preset"] == "plug_in_gait"
    mar = _report(run, "MAR01")["markers"]
    assert mar["preset"] in ("map", "plug_in_gait", "cortex", "qualisys", "bts")
    assert mar["roles"]["left_heel"] == "TLNG" and "left_heel" in mar["from_map"]


@pytest.mark.parametrize("subject", WITH_PLATES)
def test_grf_peaks_of_each_clean_strike_within_one_percent_of_ezc3d(run, subject):
    c = _c3d(subject)
    time, plates = _plate_forces(c)
    table = _csv(run, "cycles", subject, "walk.table.csv")
    cycles = pd.read_csv(run / "results" / "cycles" / subject / "walk.csv.gz")
    compared = 0
    for r in table[(table["excluded"] == "") & (table["kinetics_excluded"] == "")].itertuples():
        force = min(plates, key=lambda f, hs=r.start_s: np.min(np.abs(_onsets(time, f) - hs), initial=np.inf))
        grid = r.start_s + (r.end_s - r.start_s) * np.linspace(0, 1, 101)
        mine = cycles[(cycles["side"] == r.side) & (cycles["cycle"] == r.cycle)].sort_values("cycle_pct")
        theirs = np.interp(grid, time, force)
        stance = np.linspace(0, 100, 101) <= r.stance_pct
        assert np.max(mine["grf_vertical_N"].to_numpy()[stance]) == pytest.approx(np.max(theirs[stance]), rel=0.01)
        compared += 1
    if subject != "ZWR01":   # zerowire's one plate is struck across a cycle boundary only
        assert compared >= 1, subject


@pytest.mark.parametrize("subject", [s for s in real_folders.OTHER_LABS if len(_file_events(_c3d(s)))]
                         if real_folders.other_labs_available() else [])
def test_file_events_are_used_within_two_frames(run, subject):
    c = _c3d(subject)
    frame_s = 1.0 / float(c["header"]["points"]["frame_rate"])
    theirs = _file_events(c)
    ours = _csv(run, "events", subject, "walk.csv")
    assert set(ours["source"]) == {"file"}
    for (side, kind), group in theirs.groupby(["side", "kind"]):
        mine = ours[(ours["side"] == side) & (ours["kind"] == kind)]["time_s"].to_numpy()
        assert len(mine) == len(group)
        assert np.max(np.abs(np.sort(mine) - np.sort(group["time_s"].to_numpy()))) <= 2 * frame_s + 1e-9


@pytest.mark.parametrize("subject", ["SMA01", "ZWR01", "CGM02"])
def test_marker_events_within_50_ms_of_the_plates_load_onsets(run, subject):
    """Zeni et al. 2008 heel strikes against the onset of the plate each clean strike is on."""
    c = _c3d(subject)
    time, plates = _plate_forces(c)
    report = _report(run, subject)
    marker = pd.DataFrame(report["marker_events"], columns=["side", "kind", "time_s"])
    strikes = marker[marker["kind"] == "heel_strike"]
    onsets = np.concatenate([_onsets(time, f) for f in plates])
    table = _csv(run, "cycles", subject, "walk.table.csv")
    clean = table[table["kinetics_excluded"] == ""]
    assert len(strikes) and len(clean)
    for r in clean.itertuples():   # the plate onset of a clean strike has a marker heel strike of that foot near it
        onset = onsets[np.argmin(np.abs(onsets - r.start_s))]
        mine = strikes[strikes["side"] == r.side]["time_s"].to_numpy()
        assert np.min(np.abs(mine - onset)) <= 0.05, (subject, r.side, onset)


@pytest.mark.parametrize("subject", ["SMA01", "ZWR01", "MAR01", "TRE01"])
def test_stride_time_and_step_length_against_the_files_markers(run, subject):
    """Stride time within one frame of consecutive strikes; step length within 1 cm, from ezc3d's heel markers."""
    c = _c3d(subject)
    frame_s = 1.0 / float(c["header"]["points"]["frame_rate"])
    labels = [x.strip().split(":")[-1].upper() for x in c["parameters"]["POINT"]["LABELS"]["value"]]
    heel_label = {"MAR01": {"left": "TLNG", "right": "TLND"}}.get(subject, {"left": "LHEE", "right": "RHEE"})
    t = _point_time(c)
    heel = {side: np.asarray(c["data"]["points"][:3, labels.index(lab), :], dtype=float).T / 1000.0
            for side, lab in heel_label.items()}   # mm -> m (all four files are in mm)
    events = _csv(run, "events", subject, "walk.csv")
    st = _csv(run, "spatiotemporal", subject, "walk.csv")
    mid = (heel["left"] + heel["right"]) / 2
    ok = np.isfinite(mid).all(axis=1)
    travel = mid[ok][-1] - mid[ok][0]
    vertical = int(_report(run, subject)["vertical_axis"])
    travel[vertical] = 0
    overground = np.linalg.norm(travel) / (t[ok][-1] - t[ok][0]) > 0.2
    assert overground == (subject != "TRE01")
    checked = 0
    for r in st.itertuples():
        strikes = np.sort(events[(events["side"] == r.side) & (events["kind"] == "heel_strike")]["time_s"].to_numpy())
        start = strikes[r.cycle] if r.cycle < len(strikes) else np.nan
        ends = strikes[strikes > start + 1e-9]
        assert r.stride_time_s == pytest.approx(ends[0] - start, abs=frame_s)
        if overground and np.isfinite(r.step_length_m):
            forward = travel / np.linalg.norm(travel)
            at = int(np.argmin(np.abs(t - ends[0])))
            other = "right" if r.side == "left" else "left"
            step = float((heel[r.side][at] - heel[other][at]) @ forward)
            assert r.step_length_m == pytest.approx(step, abs=0.01)
            checked += 1
    assert checked >= 1 or subject == "TRE01"


def test_validate_and_the_jobs_agree_and_refusals_are_one_line_naming_the_file(run, tmp_path):
    gaitstats = str(Path(sys.executable).with_name("gaitstats"))
    done = subprocess.run([gaitstats, "validate", "raw"], cwd=run, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    raw = tmp_path / "raw"
    for subject in real_folders.OTHER_LABS_REFUSED:
        folder, name, cause = real_folders.OTHER_LABS_REFUSED[subject]
        real_folders.write_other_lab_subject(raw, subject, {subject: (folder, name, "overground", "refused", {})})
    done = subprocess.run([gaitstats, "validate", str(raw), "--config", str(run / "config" / "config.yaml")],
                          capture_output=True, text=True)
    errors = [line for line in done.stderr.splitlines() if line.startswith("error:")]
    assert done.returncode != 0 and len(errors) == len(real_folders.OTHER_LABS_REFUSED)
    for subject, (_, name, cause) in real_folders.OTHER_LABS_REFUSED.items():
        line = next(e for e in errors if subject in e)
        assert name in line and cause in line
