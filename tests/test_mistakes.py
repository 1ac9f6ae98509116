"""Lab mistakes (issue #17): every case of the corpus is refused (or warned) with one clear line.

The corpus is generated once per session by ``tests/data/mistakes/make_mistakes.py`` from
the demo data.  For each mistake ``gaitstats validate <case>`` exits with the case's code,
prints exactly one ``error:`` (or ``warning:``) line naming the file, the field or column,
the value and the band or cause, and no traceback; the subject's job
(:func:`gaitstats.workflow.jobs.process_subject`) refuses it with the same line.  The
legitimate variants pass and give the numbers of the unchanged trial.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import load_script
from numpy.testing import assert_allclose

from gaitstats.cli import main
from gaitstats.config import load_config
from gaitstats.errors import GaitDataError, GaitDataWarning

ROOT = Path(__file__).resolve().parents[1]
CONFIG = str(ROOT / "config" / "config.yaml")
mistakes = load_script(ROOT / "tests/data/mistakes/make_mistakes.py", "make_mistakes")
MISTAKES = [c for c in mistakes.CASES if c.expect]
VARIANTS = [c for c in mistakes.CASES if not c.expect]


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    """{case name: case folder}, every case generated once."""
    return mistakes.make_cases(tmp_path_factory.mktemp("mistakes"))


@pytest.fixture(scope="module")
def config():
    return load_config(Path(CONFIG))


def _validate(folder: Path, capsys) -> tuple[int, str, str]:
    code = main(["validate", str(folder), "--config", CONFIG])
    out, err = capsys.readouterr()
    return code, out, err


def test_corpus_has_at_least_40_distinct_mistakes_of_every_kind():
    names = [c.name for c in mistakes.CASES]
    assert len(names) == len(set(names))
    assert len(MISTAKES) >= 40
    assert {"controller_log", "treadmill", "c3d", "brace_force", "metadata", "cross-check"} <= {c.kind for c in MISTAKES}
    assert {"ok_bom", "ok_crlf", "ok_upper_case_c3d", "ok_swapped_belts", "ok_unix_clock"} <= {c.name for c in VARIANTS}


@pytest.mark.parametrize("case", MISTAKES, ids=lambda c: c.name)
def test_validate_names_file_field_value_and_band(case, corpus, capsys):
    folder = corpus[case.name]
    code, out, err = _validate(folder, capsys)
    assert "Traceback" not in err, err
    assert code == case.exit_code, f"exit {code}, expected {case.exit_code}; stderr:\n{err}"
    prefix = "error: " if case.exit_code else "warning: "
    lines = [line for line in err.splitlines() if line.startswith(prefix)]
    assert len(lines) == 1, f"expected one {prefix!r} line; stderr:\n{err}"
    if case.exit_code == 0:
        assert "error: " not in err and out.strip().endswith(": ok")
    line = lines[0]
    if case.file:
        assert f"{folder / case.file}:" in line, f"the message does not name {case.file}: {line}"
    for pattern in case.expect:
        assert re.search(pattern, line), f"{pattern!r} not found in: {line}"


@pytest.mark.parametrize("case", [c for c in MISTAKES if c.exit_code], ids=lambda c: c.name)
def test_the_subjects_job_refuses_it_with_the_same_line(case, corpus, config, capsys):
    """validate runs the job's checks: the job (what Snakemake runs per subject) stops with the same message."""
    from gaitstats.manifest import find_subjects, load_subject
    from gaitstats.workflow.jobs import process_subject

    folder = corpus[case.name]
    _, _, err = _validate(folder, capsys)
    expected = next(line for line in err.splitlines() if line.startswith("error: "))[len("error: "):]
    problems = []
    try:
        (subject_id,) = find_subjects(folder, studies=config["studies"])
    except GaitDataError as exc:   # metadata: the workflow stops when it parses the manifests
        problems = str(exc).splitlines()
    else:
        subject = load_subject(folder, subject_id, studies=config["studies"])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", GaitDataWarning)
            with pytest.raises(GaitDataError) as info:
                for _ in process_subject(subject, dict(config, raw_dir=str(folder))):
                    pass
        problems = str(info.value).splitlines()
    assert expected in problems


# --------------------------------------------------------------------------- legitimate variants
def _cycles(folder: Path, config) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    from gaitstats.manifest import find_subjects, load_subject
    from gaitstats.workflow import steps

    (subject_id,) = find_subjects(folder, studies=config["studies"])
    subject = load_subject(folder, subject_id, studies=config["studies"])
    trial = subject.trials[0]
    signals, grf, report, _ = steps.ingest_trial(subject, trial, config)
    filtered, filtered_grf = steps.filter_trial(signals, grf, report, config)
    events = steps.detect_trial_events(filtered, filtered_grf, report, config)
    cycles, table = steps.normalize_trial_cycles(filtered, filtered_grf, events, report, config)
    return cycles, table, report


@pytest.mark.parametrize("case", VARIANTS, ids=lambda c: c.name)
def test_legitimate_variant_is_accepted_without_a_word(case, corpus, capsys):
    code, out, err = _validate(corpus[case.name], capsys)
    assert (code, err) == (0, ""), err
    assert out.strip().endswith(": ok")


@pytest.mark.parametrize(("name", "reference", "atol"), [
    ("ok_bom", "ok_baseline", 0.0),
    ("ok_crlf", "ok_baseline", 0.0),
    ("ok_swapped_belts", "ok_baseline", 0.0),
    # time stamps near 1.7e9 s are spaced 2.4e-7 s in float64, so the estimated clock offset moves by ~1e-6 s;
    # times the fastest signal slope (~300 N*m/s at push-off) that is 3e-4 in the resampled cycles
    ("ok_unix_clock", "ok_baseline", 1e-3),
    ("ok_upper_case_c3d", "ok_c3d_lower", 0.0),
])
def test_legitimate_variant_gives_unchanged_numbers(name, reference, atol, corpus, config):
    cycles, table, report = _cycles(corpus[name], config)
    ref_cycles, ref_table, ref_report = _cycles(corpus[reference], config)
    numeric = [c for c in ref_cycles.columns if ref_cycles[c].dtype.kind == "f"]
    assert list(cycles.columns) == list(ref_cycles.columns)
    assert_allclose(cycles[numeric].to_numpy(), ref_cycles[numeric].to_numpy(), rtol=0, atol=atol)
    assert_allclose(table["duration_s"].to_numpy(), ref_table["duration_s"].to_numpy(), rtol=0, atol=atol)
    assert report.get("prosthetic_belt") != ref_report.get("prosthetic_belt") if name == "ok_swapped_belts" else True


# --------------------------------------------------------------------------- no false alarms
@pytest.mark.parametrize("raw", ["raw", "tests/data/raw"])
def test_demo_folders_raise_no_alarm(raw, capsys):
    code, out, err = _validate(ROOT / raw, capsys)
    assert code == 0, err
    assert not [line for line in err.splitlines() if line.startswith("error: ")]
    assert not [line for line in err.splitlines() if "plausib" in line or "n_cycles_expected" in line], err


SHARED = ROOT.parent / "shared" / "data"
_REAL_C3D = ["gait-pig.c3d", "pyCGM2_lower_limb_CGM24_Walking01.c3d", "test_small.c3d", "treadmill_events.c3d"]


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/data is absent")
@pytest.mark.parametrize("name", _REAL_C3D)
def test_real_c3d_model_outputs_and_plates_are_plausible(name, config):
    """Real Plug-in Gait / pyCGM2 walking trials (shared/data/c3d): every signal inside its band."""
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d
    from gaitstats.signals.kinematics import model_output_body_mass_kg, sagittal_model_outputs
    from gaitstats.workflow.checks import grf_problems, joint_signal_problems

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        c3d = read_c3d(SHARED / "c3d" / name)
        mass = c3d.body_mass_kg or 70.0   # per-kg checks do not depend on it when the file has none
        for side in ("left", "right"):
            signals = sagittal_model_outputs(c3d, side, body_mass_kg=model_output_body_mass_kg(c3d, mass))
            assert joint_signal_problems(signals, source=name, mass_kg=mass, config=config, from_log=False) == []
        if c3d.force_plates and c3d.body_mass_kg:
            assert grf_problems(belts_from_c3d(c3d), mass_kg=mass, config=config) == []


@pytest.mark.skipif(not (SHARED / "reference/fukuchi2018").is_dir(), reason="../shared/data/reference is absent")
@pytest.mark.parametrize("speed", ["T05", "T06", "T07", "T08"])
def test_real_treadmill_forces_are_plausible(speed, config):
    """Fukuchi 2018 dual-belt treadmill forces (300 Hz, y vertical): peaks, body weight, no stuck runs."""
    from gaitstats.plausibility import flat_run_problem, ratio_problem, value_problem

    table = pd.read_csv(SHARED / f"reference/fukuchi2018/WBDS04walk{speed}grf.txt", sep="\t")
    p = config["plausibility"]
    fz = [table[f"Fy{b}"].to_numpy(dtype=float) - np.percentile(table[f"Fy{b}"], 5) for b in (1, 2)]
    weight = float(np.mean(fz[0] + fz[1]))   # the subject's mass is not in the files: body weight from the belts
    for b, force in zip((1, 2), fz):
        assert value_problem(force.max() / weight, band=p["grf_peak_BW"], field=f"Fy{b}", unit="BW", source=speed,
                             setting="grf_peak_BW") is None
        assert flat_run_problem(force, sampling_rate_hz=300.0, max_s=p["flat_run_max_s"], column=f"Fy{b}", unit="N",
                                source=speed) is None
    assert ratio_problem(1.0, band=p["plate_body_weight_ratio"], what="r", source=speed, setting="s") is None
