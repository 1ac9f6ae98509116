"""Reader of the brace strap-force log (gaitstats.io.brace)."""

import gzip
import json
import warnings

import numpy as np
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.brace import BraceForceLog, read_brace_force
from gaitstats.simulate.brace import write_brace_study

HEADER = "time_s,strap_top_N,strap_bottom_N"
RATE_HZ = 90.0


def _rows(n=450, *, rate_hz=RATE_HZ):
    """n samples of two slowly varying strap forces, formatted like the logger."""
    t = np.arange(n) / rate_hz
    top = 20.0 + 5.0 * np.sin(2 * np.pi * 0.5 * t)
    bottom = 15.0 + 4.0 * np.sin(2 * np.pi * 0.5 * t + 1.0)
    return [f"{a:.4f},{b:.2f},{c:.2f}" for a, b, c in zip(t, top, bottom)]


def _write(path, rows, *, header=HEADER, newline_at_end=True):
    text = "\n".join([header, *rows]) + ("\n" if newline_at_end else "")
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    base = tmp_path_factory.mktemp("brace_io")
    write_brace_study(base / "raw", base / "truth", seed=11, n_participants=1, walking_s=10.0)
    return base


def test_reads_simulated_gzip_file(simulated):
    log = read_brace_force(simulated / "raw" / "BR01" / "brace" / "brace_sa.csv.gz")
    truth = json.loads((simulated / "truth" / "BR01" / "brace_sa.json").read_text())
    assert isinstance(log, BraceForceLog)
    assert log.n_samples == truth["n_samples"]
    assert log.rate_hz == pytest.approx(90.0, rel=1e-5)  # time written to 0.1 ms over ~150 s
    assert log.warnings == () and log.dropped_lines == ()
    assert log.time_s[0] == 0.0 and np.all(np.diff(log.time_s) > 0)
    assert list(log.to_frame().columns) == ["time_s", "strap_top_N", "strap_bottom_N"]


def test_returned_arrays_are_read_only(simulated):
    log = read_brace_force(simulated / "raw" / "BR01" / "brace" / "brace_control.csv.gz")
    with pytest.raises(ValueError):
        log.strap_top_N[0] = 0.0


def test_plain_csv_is_read(tmp_path):
    log = read_brace_force(_write(tmp_path / "a.csv", _rows()))
    assert log.n_samples == 450
    assert log.strap_top_N[0] == 20.0


def test_gzip_plain_text_under_gz_name_is_refused(tmp_path):
    with pytest.raises(GaitDataError, match=r"a\.csv\.gz: cannot be read .*named \.gz but not gzip"):
        read_brace_force(_write(tmp_path / "a.csv.gz", _rows()))


def test_missing_column_lists_expected_and_found_and_the_config_key(tmp_path):
    path = _write(tmp_path / "a.csv", _rows(), header="time_s,top,strap_bottom_N")
    with pytest.raises(GaitDataError, match=r"a\.csv: missing column\(s\) \['strap_top_N'\]") as info:
        read_brace_force(path)
    message = str(info.value)
    assert "['time_s', 'strap_top_N', 'strap_bottom_N']" in message
    assert "found ['time_s', 'top', 'strap_bottom_N']" in message
    assert "brace_force.rename in config/config.yaml" in message


def test_rename_then_scale_are_applied(tmp_path):
    rows = [f"{i * 1000 / RATE_HZ:.3f},{20 + np.sin(i / 9):.2f},{15 + np.cos(i / 9):.2f}" for i in range(300)]
    path = _write(tmp_path / "lab.csv", rows, header="t_ms,Top,Bottom")
    log = read_brace_force(
        path,
        rename={"t_ms": "time_s", "Top": "strap_top_N", "Bottom": "strap_bottom_N"},
        scale={"time_s": 0.001},
    )
    assert log.rate_hz == pytest.approx(RATE_HZ, rel=1e-4)
    assert log.time_s[-1] == pytest.approx(299 / RATE_HZ, abs=1e-6)


def test_scale_of_unknown_column_names_the_config_key(tmp_path):
    with pytest.raises(GaitDataError, match=r"brace_force\.scale .* names column\(s\) \['force_N'\]"):
        read_brace_force(_write(tmp_path / "a.csv", _rows()), scale={"force_N": 2.0})


def test_text_in_numeric_column_names_line_column_and_text(tmp_path):
    rows = _rows()
    rows[9] = rows[9].split(",")[0] + ",ERR,15.0"  # data row 10 is file line 11
    with pytest.raises(
        GaitDataError, match=r"a\.csv: text in a numeric column at line 11 column 'strap_top_N' \(N\): 'ERR'"
    ):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_time_going_back_names_the_line(tmp_path):
    rows = _rows()
    rows[20], rows[21] = rows[21], rows[20]  # file lines 22 and 23
    with pytest.raises(GaitDataError, match=r"a\.csv: time_s goes backwards at line 23 \(.* at line 22\)"):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_repeated_time_stamp_names_the_line(tmp_path):
    rows = _rows()
    rows[30] = rows[29]  # file line 32 repeats line 31
    with pytest.raises(GaitDataError, match=r"a\.csv: duplicated time stamps at lines 31 and 32"):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_rate_different_from_declared_is_refused(tmp_path):
    path = _write(tmp_path / "a.csv", _rows(rate_hz=100.0))
    with pytest.raises(GaitDataError, match=r"sampling rate 100 Hz \(measured .*declared 90 Hz.*tolerance 2 %"):
        read_brace_force(path)


def test_rate_within_tolerance_is_accepted(tmp_path):
    log = read_brace_force(_write(tmp_path / "a.csv", _rows(rate_hz=91.0)), rate_tolerance_pct=2.0)
    assert log.rate_hz == pytest.approx(91.0, rel=1e-4)
    assert log.declared_rate_hz == 90.0


def test_truncated_last_line_is_dropped_with_a_warning(tmp_path):
    rows = _rows() + ["5.0111,21.3"]  # the logger stopped mid-line
    path = _write(tmp_path / "a.csv", rows, newline_at_end=False)
    with pytest.warns(GaitDataWarning, match=r"a\.csv: line 452 \(the last\) is truncated"):
        log = read_brace_force(path)
    assert log.n_samples == 450
    assert log.dropped_lines == (452,)
    assert len(log.warnings) == 1 and "line 452" in log.warnings[0]


def test_incomplete_last_value_is_dropped_with_a_warning(tmp_path):
    rows = _rows() + ["5.0111,21.3,"]
    path = _write(tmp_path / "a.csv", rows, newline_at_end=False)
    with pytest.warns(GaitDataWarning, match=r"line 452 \(the last\) is truncated \(an incomplete last value"):
        assert read_brace_force(path).n_samples == 450


def test_serial_garbage_line_is_dropped_with_a_warning(tmp_path):
    rows = _rows()
    rows[100] = "\x00\x13\xff\x07,,"  # damaged bytes from the serial link, file line 102
    path = tmp_path / "a.csv.gz"
    path.write_bytes(gzip.compress(("\n".join([HEADER, *rows]) + "\n").encode("latin-1")))
    with pytest.warns(GaitDataWarning, match=r"a\.csv\.gz: line 102 is damaged \(control characters"):
        log = read_brace_force(path)
    assert log.n_samples == 449 and log.dropped_lines == (102,)
    assert log.rate_hz == pytest.approx(RATE_HZ, rel=1e-4)  # the gap of the dropped line does not bias it


def test_line_with_wrong_field_count_is_dropped_with_a_warning(tmp_path):
    rows = _rows()
    rows[50] = "0.5556,20.1,17.2,17.3"
    with pytest.warns(GaitDataWarning, match=r"line 52 is damaged \(4 fields, expected 3\)"):
        assert read_brace_force(_write(tmp_path / "a.csv", rows)).n_samples == 449


def test_many_damaged_lines_stop_reading(tmp_path):
    rows = _rows()
    for i in range(10, 60, 5):
        rows[i] = "###"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GaitDataWarning)
        with pytest.raises(GaitDataError, match=r"10 of 450 data lines are damaged, more than logger damage "
                                                r"explains \(at most 5\)"):
            read_brace_force(_write(tmp_path / "a.csv", rows))


def test_nan_run_names_its_lines(tmp_path):
    rows = _rows()
    for i in range(40, 45):  # file lines 42-46
        rows[i] = rows[i].split(",")[0] + ",nan,15.0"
    with pytest.raises(GaitDataError, match=r"'strap_top_N': 5 missing values \('nan'\) at lines 42-46"):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_all_zero_sensor_is_refused(tmp_path):
    rows = [",".join([r.split(",")[0], r.split(",")[1], "0.00"]) for r in _rows()]
    with pytest.raises(GaitDataError, match=r"column strap_bottom_N is 0 N in all 450 samples"):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_saturated_sensor_is_refused(tmp_path):
    rows = _rows(900)
    for i in range(200, 260):  # 60 samples = 0.67 s at the maximum reading
        t, _, bottom = rows[i].split(",")
        rows[i] = f"{t},99.99,{bottom}"
    with pytest.raises(GaitDataError, match=r"strap_top_N is saturated: .* maximum 99.99 N for 60 consecutive"):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_empty_file_is_refused(tmp_path):
    path = tmp_path / "a.csv"
    path.write_text("")
    with pytest.raises(GaitDataError, match=r"a\.csv: the file is empty"):
        read_brace_force(path)


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(GaitDataError, match=r"nope\.csv: file not found"):
        read_brace_force(tmp_path / "nope.csv")


def test_extra_column_is_refused_like_the_other_kinds(tmp_path):
    rows = [r + ",3.3" for r in _rows()]
    with pytest.raises(GaitDataError, match=r"unknown column\(s\) \['battery_V'\].*brace_force\.rename"):
        read_brace_force(_write(tmp_path / "a.csv", rows, header=HEADER + ",battery_V"))


def test_empty_field_is_an_error(tmp_path):
    rows = _rows()
    rows[60] = rows[60].split(",")[0] + ",,15.0"  # file line 62
    with pytest.raises(GaitDataError, match=r"empty field\(s\) at line 62 column 'strap_top_N' \(N\)"):
        read_brace_force(_write(tmp_path / "a.csv", rows))


def test_rate_from_the_span_is_robust_to_stamps_rounded_to_ms(tmp_path):
    rows = [f"{i / RATE_HZ:.3f},{20 + np.sin(i / 9):.2f},{15 + np.cos(i / 9):.2f}" for i in range(900)]
    log = read_brace_force(_write(tmp_path / "a.csv", rows), rate_tolerance_pct=0.5)
    assert log.rate_hz == pytest.approx(RATE_HZ, rel=1e-4)  # 1 / median step would give 90.9 Hz


def test_no_warning_when_the_file_is_refused(tmp_path):
    rows = [",".join([r.split(",")[0], r.split(",")[1], "0.00"]) for r in _rows()]
    rows[100] = "\x00\x13~,,"  # a damaged line, dropped ...
    with warnings.catch_warnings():
        warnings.simplefilter("error", GaitDataWarning)
        with pytest.raises(GaitDataError, match=r"strap_bottom_N is 0 N"):  # ... but the sensor is dead
            read_brace_force(_write(tmp_path / "a.csv", rows))


def test_saturation_duration_is_a_keyword(tmp_path):
    rows = _rows(900)
    for i in range(200, 230):  # 30 samples = 0.33 s at the maximum reading
        t, _, bottom = rows[i].split(",")
        rows[i] = f"{t},99.99,{bottom}"
    path = _write(tmp_path / "a.csv", rows)
    assert read_brace_force(path).n_samples == 900
    with pytest.raises(GaitDataError, match=r"saturated: .* for 30 consecutive samples"):
        read_brace_force(path, saturation_min_s=0.25)


# --------------------------------------------------------------------------- clipped peaks (#34)
def _peaks(n=90 * 40, *, clip=None, step=0.01):
    """A strap force with one peak per second whose height varies (20-40 N), optionally cut at ``clip``."""
    t = np.arange(n) / RATE_HZ
    heights = 20.0 + 20.0 * np.random.default_rng(3).uniform(size=int(t[-1]) + 1)
    top = 15.0 + heights[t.astype(int)] * np.sin(np.pi * (t % 1.0)) ** 8
    if clip is not None:
        top = np.minimum(top, clip)
    top = np.round(top / step) * step
    return [f"{a:.4f},{b:.2f},{15.0 + np.sin(a):.2f}" for a, b in zip(t, top)]


def test_peaks_cut_at_one_level_are_refused_as_clipped(tmp_path):
    path = _write(tmp_path / "b.csv", _peaks(clip=45.0))
    with pytest.raises(GaitDataError, match=r"column strap_top_N is clipped: its maximum 45\.0 N is held flat in "
                                            r"\d+ separate peaks .*sensor's range"):
        read_brace_force(path, clip_min_flat_tops=3, clip_top_excess=3.0)


def test_peaks_of_varying_height_are_not_clipped_even_when_coarsely_quantised(tmp_path):
    for step in (0.01, 0.5, 1.0):   # a coarse converter repeats its top level, without a pile-up
        log = read_brace_force(_write(tmp_path / f"b{step}.csv", _peaks(step=step)), clip_min_flat_tops=3,
                               clip_top_excess=3.0)
        assert log.strap_top_N.max() > 45.0


def test_clipping_is_not_judged_without_its_settings(tmp_path):
    assert read_brace_force(_write(tmp_path / "b.csv", _peaks(clip=45.0))).strap_top_N.max() == 45.0
