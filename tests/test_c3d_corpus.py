"""``gaitstats inspect --json`` on every real C3D file in shared/data/c3d and shared/data/c3d-corpus (issue 16).

Each file is read or refused as ezc3d 1.7.2 reads or refuses it (the two READMEs say which), never
with a traceback.  The files run through ``gaitstats.cli.main`` in one child process, so that a
crash on one of them (ezc3d segfaults on some damaged files) fails this test instead of killing
the test session.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from gaitstats.errors import GaitDataError
from gaitstats.io.c3d import read_c3d

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
C3D_DIR, CORPUS_DIR = SHARED / "c3d", SHARED / "c3d-corpus"
pytestmark = pytest.mark.skipif(not (C3D_DIR / "README.md").is_file() or not (CORPUS_DIR / "README.md").is_file(),
                                reason=f"shared C3D files not found at {C3D_DIR} and {CORPUS_DIR}")

#: Runs ``gaitstats inspect FILE --json`` for each file named on the command line; prints one
#: JSON line per file (exit code, stdout, stderr), after a line naming the file it starts on.
_DRIVER = """
import contextlib, io, json, sys
from gaitstats.cli import main
for path in sys.argv[1:]:
    print(json.dumps({"start": path}), flush=True)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["inspect", path, "--json"])
    print(json.dumps({"file": path, "code": code, "stdout": out.getvalue(), "stderr": err.getvalue()}), flush=True)
"""

# What each README's "what is unusual" column announces, as the warning fragments inspect must give.
EXPECTED_WARNINGS = {
    "sample_03_gait-pig-nz.c3d": [r"plate \d: the plate is never unloaded"],
    "sample_10_TYPE-3.c3d": [r"plate 3: the plate is never unloaded: its lowest vertical force level is -212"],
    "sample_11_2198928.c3d": [r"characters other than letters, digits and _.*'PROCESSING:Splines Fitted'"],
    "sample_11_evart.c3d": [r"ANALOG:SCALE has 24 values for ANALOG:USED = 28 channels",
                            r"ANALOG:RATE 1000 Hz .* 960 Hz"],
    "sample_13_Dance1.c3d": [r"data start at block 13 but POINT:DATA_START is 1;.*ezc3d 1\.7\.2 follows the header"],
    "sample_15_FP1.C3D": [r"unknown POINT:UNITS 'mete'.* Assumed 'm' \(the start of 'meters'\)"],
    "sample_20_phasespace_sample.c3d": [r"POINT:RATE and POINT:USED are missing", r"POINT:SCALE is missing"],
    "sample_24_MotionMonitorC3D.c3d": [r"ANALOG:RATE 980 Hz disagrees with the header .* 980 Hz"],
    "sample_28_standing.C3D": [r"POINT:RATE is missing; the header's frame rate 100 Hz is used",
                               r"plate 1: a type-1 plate needs 6 analog channels"],
    "sample_34_Basketball.c3d": [r"POINT:RATE is missing; the header's frame rate 120 Hz is used"],
}

_READS = re.compile(r"(?P<rate>[\d.]+) Hz, (?P<frames>\d+) frames from (?P<first>\d+), (?P<points>\d+) points; "
                    r"analog (?P<arate>[\d.]+) Hz, (?P<channels>\d+) ch; plates (?P<used>\d+) \[(?P<types>[\d, ]*)\]")


def _readme_rows(readme):
    """{file name: its table rows, joined} for the table rows of a README that start with a backticked file name."""
    rows = {}
    for line in readme.read_text(encoding="utf-8").splitlines():
        found = re.match(r"\| `([^`]+\.c3d)` \|", line, flags=re.IGNORECASE)
        if found:
            rows[found.group(1)] = rows.get(found.group(1), "") + line
    return rows


def _expected():
    """{path: None (refused) or the corpus README's values (or {} for shared/data/c3d)}."""
    expected = {}
    for folder in (C3D_DIR, CORPUS_DIR):
        for name, row in _readme_rows(folder / "README.md").items():
            if re.search(r"ezc3d( 1\.7\.2)? (refuses|cannot open)", row):
                expected[folder / name] = None
            else:
                values = _READS.search(row)
                expected[folder / name] = values.groupdict() if values and folder == CORPUS_DIR else {}
    return expected


@pytest.fixture(scope="module")
def expected():
    return _expected()


@pytest.fixture(scope="module")
def inspected(expected):
    """{path: {"code", "stdout", "stderr"}} of ``gaitstats inspect --json`` on every file."""
    paths = sorted(expected)
    done = subprocess.run([sys.executable, "-c", _DRIVER, *map(str, paths)], capture_output=True, text=True,
                          timeout=900)
    lines = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("{")]
    results = {Path(r["file"]): r for r in lines if "file" in r}
    assert done.returncode == 0, (f"inspect crashed (exit {done.returncode}) on {lines[-1] if lines else '?'}: "
                                  f"{done.stderr[-2000:]}")
    return results


def test_readmes_name_every_c3d_file(expected):
    on_disk = {p for folder in (C3D_DIR, CORPUS_DIR) for p in folder.iterdir() if p.suffix.lower() == ".c3d"}
    assert on_disk == set(expected)
    assert sum(v is None for v in expected.values()) == 2  # Eb015si.c3d (MIPS), sample_18 (damaged parameters)


def test_refused_files_exit_1_with_one_error_line_naming_the_file(expected, inspected):
    for path in (p for p, values in expected.items() if values is None):
        result = inspected[path]
        assert result["code"] == 1 and result["stdout"] == "", path
        lines = result["stderr"].splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: {path}: "), result["stderr"]


def test_read_files_give_json_and_only_warning_lines(expected, inspected):
    for path in (p for p, values in expected.items() if values is not None):
        result = inspected[path]
        assert result["code"] == 0, (path, result["stderr"])
        summary = json.loads(result["stdout"])
        assert summary["kind"] == "c3d" and summary["file"] == str(path)
        warned = [line.removeprefix("warning: ") for line in result["stderr"].splitlines()]
        assert all(line.startswith("warning: ") for line in result["stderr"].splitlines()), result["stderr"]
        assert warned == summary["warnings"], path  # every warning given is listed in the JSON
        assert not any("could not summarise" in w for w in warned), warned


def test_read_files_report_what_ezc3d_reads(expected, inspected):
    for path, values in expected.items():
        if not values:
            continue
        summary = json.loads(inspected[path]["stdout"])
        assert summary["point_rate_hz"] == pytest.approx(float(values["rate"]), rel=1e-5), path
        assert summary["analog_rate_hz"] == pytest.approx(float(values["arate"]), rel=1e-5), path
        found = (summary["n_frames"], summary["first_frame"], summary["n_points"], summary["n_analog_channels"])
        assert found == tuple(int(values[k]) for k in ("frames", "first", "points", "channels")), path
        types = [int(t) for t in values["types"].split(",") if t.strip()]
        assert summary["declared_plate_types"] == types[: int(values["used"])], path


@pytest.mark.parametrize("name", sorted(EXPECTED_WARNINGS))
def test_odd_parameters_are_warned_about(inspected, name):
    warnings = json.loads(inspected[CORPUS_DIR / name]["stdout"])["warnings"]
    for fragment in EXPECTED_WARNINGS[name]:
        assert any(re.search(fragment, w) for w in warnings), (fragment, warnings)
    assert all(w.startswith(f"{CORPUS_DIR / name}: ") for w in warnings), warnings


@pytest.mark.parametrize(("name", "message"), [
    ("sample_15_FP1.C3D", r"unknown POINT:UNITS 'mete'; expected one of \['cm', 'm', 'mm'\]\. Fix the unit"),
    ("sample_10_TYPE-3.c3d", r"plate 3: the plate is never unloaded"),
    ("sample_24_MotionMonitorC3D.c3d", r"ANALOG:RATE 980 Hz disagrees with the header"),
])
def test_analysis_read_refuses_what_inspect_only_warns_about(name, message):
    path = CORPUS_DIR / name
    with pytest.raises(GaitDataError, match=re.escape(f"{path}: ") + ".*" + message) as caught:
        read_c3d(path)
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize("name", ["sample_16_basketball.c3d", "sample_30_marche281.c3d",
                                  "sample_37_ART-Human_tools_integer_6dofLimbs.c3d"])
def test_files_with_points_only_are_read_for_analysis(name):
    trial = read_c3d(CORPUS_DIR / name)
    assert trial.markers and not trial.analogs and not trial.force_plates
    assert trial.analog_time_s.size == 0
