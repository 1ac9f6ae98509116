"""Bad input (issue 8): every case of the corpus gives one clear message, never a traceback.

The corpus is generated once per session by ``tests/data/bad/make_bad_corpus.py`` (see
its README for the list of cases).  For each case ``gaitstats validate <case>`` must exit
with the case's code and print exactly one ``error:`` line (or one ``warning:`` line when
the policy is to continue) that names the file and matches the case's fragments.  Cases
with a ``gap`` are strict xfails: they document a message that is missing or wrong today
and flip to XPASS (a failure) once the reader says what the case expects.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import load_script

from gaitstats.cli import main
from gaitstats.errors import GaitDataError, GaitDataWarning

ROOT = Path(__file__).resolve().parents[1]
CONFIG = str(ROOT / "config" / "config.yaml")
corpus_module = load_script(ROOT / "tests/data/bad/make_bad_corpus.py", "make_bad_corpus")
CASES = corpus_module.CASES


def _gaitstats() -> list[str]:
    exe = ROOT / ".venv" / "bin" / "gaitstats"
    if exe.is_file():
        return [str(exe)]
    found = shutil.which("gaitstats")
    return [found] if found else [sys.executable, "-m", "gaitstats.cli"]


@pytest.fixture(scope="session")
def corpus(tmp_path_factory):
    """{case name: case folder}, every case generated once."""
    return corpus_module.make_corpus(tmp_path_factory.mktemp("bad_corpus"))


def _run_validate(folder: Path, *, in_subprocess: bool, capsys) -> tuple[int, str, str]:
    args = ["validate", str(folder), "--config", CONFIG]
    if in_subprocess:
        proc = subprocess.run(_gaitstats() + args, capture_output=True, text=True, timeout=120, cwd=ROOT)
        return proc.returncode, proc.stdout, proc.stderr
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def _param(case):
    marks = [pytest.mark.xfail(strict=True, reason=case.gap)] if case.gap else []
    return pytest.param(case, id=case.name, marks=marks)


def test_corpus_has_at_least_40_distinct_cases_across_every_kind():
    names = [c.name for c in CASES]
    assert len(names) == len(set(names))
    assert len(names) >= 40
    kinds = {c.kind for c in CASES}
    assert {"c3d", "controller_log", "treadmill", "brace_force", "metadata"} <= kinds


def test_readme_lists_every_case():
    text = (ROOT / "tests/data/bad/README.md").read_text(encoding="utf-8")
    assert text == corpus_module.readme(), "run: .venv/bin/python tests/data/bad/make_bad_corpus.py --readme"


@pytest.mark.parametrize("case", [_param(c) for c in CASES if c.expect])
def test_validate_prints_one_clear_line(case, corpus, capsys):
    folder = corpus[case.name]
    code, out, err = _run_validate(folder, in_subprocess=case.subprocess, capsys=capsys)
    assert "Traceback" not in err, err
    assert code == case.exit_code, f"exit {code}, expected {case.exit_code}; stderr:\n{err}"
    prefix = "error: " if case.exit_code else "warning: "
    lines = [line for line in err.splitlines() if line.startswith(prefix)]
    assert len(lines) == 1, f"expected one {prefix!r} line; stderr:\n{err}"
    line = lines[0]
    if case.exit_code == 0:
        assert not [x for x in err.splitlines() if x.startswith("error: ")]
        assert out.strip().endswith(": ok")
    if case.file:
        assert f"{folder / case.file}:" in line or f"{folder / case.file} " in line, (
            f"the message does not name {case.file}: {line}"
        )
    for pattern in case.expect:
        assert re.search(pattern, line), f"{pattern!r} not found in: {line}"


@pytest.mark.parametrize("case", [_param(c) for c in CASES if not c.expect])
def test_known_undetectable_cases_are_accepted(case, corpus, capsys):
    """Known gaps the file alone cannot reveal (README, "Known gaps"): accepted without a word."""
    code, out, err = _run_validate(corpus[case.name], in_subprocess=case.subprocess, capsys=capsys)
    assert (code, err) == (0, "")
    assert out.strip().endswith(": ok")


# --------------------------------------------------------------------------- function-level cases
def test_too_few_cycles_for_the_analysis_is_refused():
    from gaitstats.metrics.gait import select_cycles

    per_cycle = pd.DataFrame({"cycle": np.arange(12), "stride_s": np.full(12, 1.1)})
    with pytest.raises(GaitDataError, match=r"AMP01/cont_01: 20 consecutive usable cycles requested from cycle "
                                            r"index 0; only 12 available \(12 cycles, 0 excluded\)"):
        select_cycles(per_cycle, count=20, source="AMP01/cont_01")


def test_too_few_cycles_after_exclusions_is_refused():
    from gaitstats.metrics.gait import select_cycles

    per_cycle = pd.DataFrame({"cycle": np.arange(12), "stride_s": np.full(12, 1.1)})
    with pytest.raises(GaitDataError, match=r"only 9 available \(12 cycles, 3 excluded\)"):
        select_cycles(per_cycle, count=10, exclude=[0, 5, 7], source="AMP01/cont_01")


def test_lyapunov_with_fewer_than_5_pairs_is_refused():
    from gaitstats.nonlinear import lyapunov_kantz_toe_off

    points = np.column_stack([np.linspace(0.1, 0.2, 9), np.linspace(-1.0, 1.0, 9)])
    with pytest.warns(GaitDataWarning, match=r"odd count \(9\); dropped the last point"):
        with pytest.raises(GaitDataError, match=r"9 point\(s\) give 4 pair\(s\); need at least 5 "
                                                r"\(at least 10 cycles\)"):
            lyapunov_kantz_toe_off(points, raw_units=True)


def test_lyapunov_with_a_missing_toe_off_point_is_refused():
    from gaitstats.nonlinear import lyapunov_kantz_toe_off

    points = np.column_stack([np.linspace(0.1, 0.2, 12), np.linspace(-1.0, 1.0, 12)])
    points[3, 1] = np.nan
    with pytest.raises(GaitDataError, match=r"point 3 \(0-based cycle\) is NaN or inf"):
        lyapunov_kantz_toe_off(points, raw_units=True)


def test_unbalanced_brace_design_drops_the_subject_listwise_with_a_warning():
    from gaitstats.stats import analyze_repeated_measures

    rng = np.random.default_rng(8)
    braces = ["Control", "SA", "PPC", "PSC"]
    rows = [{"subject": f"BR{s:02d}", "brace": b, "migration_norm": float(rng.normal(10 + i, 2))}
            for s in range(1, 9) for i, b in enumerate(braces)]
    table = pd.DataFrame([r for r in rows if not (r["subject"] == "BR03" and r["brace"] == "PSC")])
    with pytest.warns(GaitDataWarning, match=r"brace_table\.csv: dropped 1 subject\(s\) listwise for missing "
                                             r"cells: BR03 \(.*PSC.*\)"):
        report = analyze_repeated_measures(table, subject="subject", within="brace", dv="migration_norm",
                                           source="brace_table.csv")
    assert list(report.data.dropped) == ["BR03"]
    assert "BR03" not in report.data.values.index
    assert len(report.data.values) == 7


def test_never_unloaded_c3d_plate_is_refused_when_belts_are_built(corpus):
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d

    path = corpus["c3d_plate_never_unloaded"] / "AMP01" / "c3d" / "walk_01.c3d"
    trial = read_c3d(path, require_unloaded=False)   # read_c3d itself refuses it by default
    with pytest.raises(GaitDataError, match=rf"{re.escape(str(path))}: plate1: the plate is never unloaded: its "
                                            r"lowest vertical force level is \d+(\.\d+)? N"):
        belts_from_c3d(trial)


def test_function_cases_are_listed_in_the_readme():
    text = (ROOT / "tests/data/bad/README.md").read_text(encoding="utf-8")
    for name, *_ in corpus_module.FUNCTION_CASES:
        assert f"`{name}`" in text


def test_no_python_warning_escapes_validate_of_a_damaged_line(corpus, capsys):
    """The dropped-line warning is printed once, as a 'warning:' line, not through warnings.warn."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["validate", str(corpus["br_garbage_line"]), "--config", CONFIG]) == 0
    err = capsys.readouterr().err
    assert err.count("warning: ") == 1
