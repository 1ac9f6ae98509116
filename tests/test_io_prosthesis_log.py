"""Tests for gaitstats.io.prosthesis_log and the shared CSV checks of gaitstats.io._table."""

import gzip
import warnings

import numpy as np
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.prosthesis_log import JOINT_QUANTITIES, read_controller_log

N = 400  # 2 s at 200 Hz


def _columns(joints=("ankle",)):
    return ["time_s", "phase", "state", "heel_contact"] + [
        f"{j}_{q}" for j in joints for q in JOINT_QUANTITIES]


def _rows(n=N, rate_hz=200.0, joints=("ankle",)):
    t = np.arange(n) / rate_hz
    phase = (t % 1.0)
    state = np.where(phase < 0.6, 1 + (phase * 6.6).astype(int), 0)
    contact = (phase < 0.35).astype(int)
    rows = []
    for i in range(n):
        values = [f"{t[i]:.4f}", f"{phase[i]:.4f}", str(state[i]), str(contact[i])]
        values += [f"{0.1 * np.sin(6.28 * t[i]) + k:.5f}" for k in range(6 * len(joints))]
        rows.append(",".join(values))
    return rows


def _write(path, rows, columns=None, header=None):
    text = (header or ",".join(columns or _columns())) + "\n" + "\n".join(rows) + "\n"
    if path.name.endswith(".gz"):
        with gzip.open(path, "wt") as handle:
            handle.write(text)
    else:
        path.write_text(text)
    return path


def test_reads_good_gzip_log(tmp_path):
    log = read_controller_log(_write(tmp_path / "walk.csv.gz", _rows()))
    assert log.joints == ("ankle",)
    assert log.data.shape == (N, 10)
    assert log.rate_hz_measured == pytest.approx(200.0, rel=1e-6)
    assert log.data["state"].dtype == np.int64 and log.data["heel_contact"].dtype == np.int64
    assert log.warnings == ()


def test_detects_knee_group(tmp_path):
    path = _write(tmp_path / "walk.csv", _rows(joints=("ankle", "knee")),
                  columns=_columns(("ankle", "knee")))
    assert read_controller_log(path).joints == ("ankle", "knee")


def test_refuses_partial_knee_group(tmp_path):
    columns = _columns(("ankle", "knee"))[:-1]
    rows = [",".join(r.split(",")[:-1]) for r in _rows(joints=("ankle", "knee"))]
    with pytest.raises(GaitDataError, match=r"knee columns are incomplete.*knee_ref_angle_rad"):
        read_controller_log(_write(tmp_path / "walk.csv", rows, columns=columns))


def test_rename_then_scale(tmp_path):
    columns = _columns()
    columns[0], columns[4] = "t", "AnkleAngleDeg"
    rows = _rows()
    log = read_controller_log(_write(tmp_path / "walk.csv", rows, columns=columns),
                              rename={"t": "time_s", "AnkleAngleDeg": "ankle_angle_rad"},
                              scale={"ankle_angle_rad": np.pi / 180.0})
    first = float(rows[0].split(",")[4])
    assert log.data["ankle_angle_rad"].iloc[0] == pytest.approx(np.deg2rad(first))


def test_missing_column_names_expected_found_and_config_key(tmp_path):
    columns = _columns()
    columns[1] = "gait_phase"
    with pytest.raises(GaitDataError, match=r"missing column\(s\) \['phase'\].*found.*"
                       r"gait_phase.*controller_log\.rename"):
        read_controller_log(_write(tmp_path / "walk.csv", _rows(), columns=columns))


def test_unknown_scale_key_is_refused(tmp_path):
    with pytest.raises(GaitDataError, match=r"controller_log\.scale .* \['knee_angle_rad'\]"):
        read_controller_log(_write(tmp_path / "walk.csv", _rows()),
                            scale={"knee_angle_rad": 0.01})


def test_text_in_numeric_column_names_line_column_and_text(tmp_path):
    rows = _rows()
    fields = rows[9].split(",")
    fields[4] = "1;5"
    rows[9] = ",".join(fields)
    with pytest.raises(GaitDataError, match=r"walk\.csv: text in a numeric column at line 11 "
                       r"column 'ankle_angle_rad': '1;5'"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_non_monotonic_time_names_line(tmp_path):
    rows = _rows()
    rows[50], rows[51] = rows[51], rows[50]
    with pytest.raises(GaitDataError, match=r"time_s goes backwards at line 53"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_duplicated_time_names_lines(tmp_path):
    rows = _rows()
    rows[100] = rows[99]
    with pytest.raises(GaitDataError, match=r"duplicated time stamps at lines 101 and 102"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_rate_far_from_declared_is_refused(tmp_path):
    path = _write(tmp_path / "walk.csv", _rows(rate_hz=100.0))
    with pytest.raises(GaitDataError, match=r"sampling rate 100 Hz.*declared 200 Hz"):
        read_controller_log(path)


def test_gap_in_time_is_reported(tmp_path):
    rows = _rows()
    del rows[200:203]
    with pytest.warns(GaitDataWarning, match=r"time gap.*line 202 \(20 ms"):
        log = read_controller_log(_write(tmp_path / "walk.csv", rows))
    assert len(log.warnings) == 1


def test_nan_run_reports_first_line_and_length(tmp_path):
    rows = _rows()
    for i in range(30, 34):
        fields = rows[i].split(",")
        fields[5] = "nan" if i % 2 else "NaN"
        rows[i] = ",".join(fields)
    with pytest.warns(GaitDataWarning, match=r"'ankle_velocity_rad_s' has 1 run.*line 32 "
                      r"\(4 samples\)"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


@pytest.mark.parametrize("text", ["NA", "null"])
def test_other_missing_spelling_is_an_error(tmp_path, text):
    rows = _rows()
    fields = rows[40].split(",")
    fields[5] = text
    rows[40] = ",".join(fields)
    with pytest.raises(GaitDataError, match=rf"text in a numeric column at line 42 column "
                                            rf"'ankle_velocity_rad_s': '{text}'.*'nan' for a missing value"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_empty_field_is_an_error_not_a_missing_value(tmp_path):
    rows = _rows()
    for i in (40, 41):
        fields = rows[i].split(",")
        fields[5] = " "
        rows[i] = ",".join(fields)
    with pytest.raises(GaitDataError, match=r"empty field\(s\) at line 42 column 'ankle_velocity_rad_s', line 43 "
                                            r"column 'ankle_velocity_rad_s'\. Expected a number in every field"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_infinite_value_is_an_error(tmp_path):
    rows = _rows()
    fields = rows[10].split(",")
    fields[4] = "inf"
    rows[10] = ",".join(fields)
    with pytest.raises(GaitDataError, match=r"infinite value\(s\) at line 12 column 'ankle_angle_rad' \(inf\)"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_rate_is_measured_over_the_span_not_from_the_median_step(tmp_path):
    """90 Hz stamps rounded to ms: steps of 11 and 12 ms, median 11 ms (90.9 Hz)."""
    rows = _rows(n=600, rate_hz=90.0)
    rows = [",".join([f"{i / 90.0:.3f}"] + r.split(",")[1:]) for i, r in enumerate(rows)]
    log = read_controller_log(_write(tmp_path / "walk.csv", rows), rate_hz=90.0, rate_tolerance_pct=0.5)
    assert log.rate_hz_measured == pytest.approx(90.0, rel=1e-4)


def test_warnings_are_not_issued_when_the_log_is_refused(tmp_path):
    rows = _rows()
    rows[100] = "\x02\x7f@@#" + rows[100]  # a garbage line: dropped with a warning ...
    fields = rows[200].split(",")
    fields[2] = "2.5"  # ... but a non-integer state refuses the log
    rows[200] = ",".join(fields)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GaitDataWarning)
        with pytest.raises(GaitDataError, match=r"'state' expected an integer"):
            read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_trailing_half_line_is_dropped_with_warning(tmp_path):
    rows = _rows()
    rows[-1] = rows[-1][:12]
    with pytest.warns(GaitDataWarning, match=r"line 401 \(the last\) is truncated"):
        log = read_controller_log(_write(tmp_path / "walk.csv", rows))
    assert len(log.data) == N - 1
    assert "truncated" in log.warnings[0]


def test_garbage_line_is_dropped_with_warning(tmp_path):
    rows = _rows()
    rows.insert(150, "\x00\xff#@!")
    with pytest.warns(GaitDataWarning, match=r"line 152 is damaged"):
        log = read_controller_log(_write(tmp_path / "walk.csv", rows))
    assert len(log.data) == N  # no sample lost: the garbage was between two good lines


def test_many_damaged_lines_are_an_error(tmp_path):
    rows = [r.replace(",", ";") for r in _rows()]
    with pytest.raises(GaitDataError, match=r"lines do not have the 10 fields"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_phase_outside_unit_interval_is_refused(tmp_path):
    rows = _rows()
    fields = rows[20].split(",")
    fields[1] = "37.5"
    rows[20] = ",".join(fields)
    with pytest.raises(GaitDataError, match=r"'phase' expected a gait-phase estimate in "
                       r"\[0, 1\].*line 22 \(37.5\).*scale"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_non_integer_state_is_refused(tmp_path):
    rows = _rows()
    fields = rows[5].split(",")
    fields[2] = "2.5"
    rows[5] = ",".join(fields)
    with pytest.raises(GaitDataError, match=r"'state' expected an integer.*line 7 \(2.5\)"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_heel_contact_must_be_binary(tmp_path):
    rows = _rows()
    fields = rows[5].split(",")
    fields[3] = "0.7"
    rows[5] = ",".join(fields)
    with pytest.raises(GaitDataError, match=r"'heel_contact' expected 0 \(unloaded\) or 1"):
        read_controller_log(_write(tmp_path / "walk.csv", rows))


def test_missing_file(tmp_path):
    with pytest.raises(GaitDataError, match="file not found"):
        read_controller_log(tmp_path / "nope.csv.gz")


def test_reads_100k_rows(tmp_path):
    """A long log (500 s) reads whole; its speed is measured in benchmarks/bench_readers.py."""
    t = np.arange(100_000) / 200.0
    phase = t % 1.0
    block = np.column_stack([t, phase, np.zeros_like(t), (phase < 0.3)] +
                            [np.sin(t)] * 6)
    path = tmp_path / "long.csv.gz"
    with gzip.open(path, "wt") as handle:
        handle.write(",".join(_columns()) + "\n")
        np.savetxt(handle, block, delimiter=",", fmt="%.6g")
    log = read_controller_log(path)
    assert len(log.data) == 100_000
    np.testing.assert_allclose(log.time_s[-1], 99_999 / 200.0, rtol=1e-6)


def test_unknown_column_is_refused(tmp_path):
    rows = [r + ",12.1" for r in _rows()]
    with pytest.raises(GaitDataError, match=r"unknown column\(s\) \['battery_V'\].*controller_log\.rename"):
        read_controller_log(_write(tmp_path / "walk.csv", rows, columns=_columns() + ["battery_V"]))


def test_signals_name_the_commanded_torque_as_the_internal_moment(tmp_path):
    from pathlib import Path

    src = sorted((Path(__file__).resolve().parent / "data" / "raw").glob("*/controller/*.csv*"))[0]
    log = read_controller_log(src)
    table = log.signals()
    assert list(table.columns[:3]) == ["time_s", "ankle_angle_rad", "ankle_velocity_rad_s"]
    np.testing.assert_array_equal(table["ankle_moment_Nm"], log.data["ankle_torque_Nm"])
    assert "ankle_torque_Nm" not in table and list(table.columns[-3:]) == ["phase", "state", "heel_contact"]


# --------------------------------------------------------------------------- declared states, phase resets (#34)
def test_state_outside_the_declared_machine_is_refused_with_its_line(tmp_path):
    rows = _rows()
    rows[7] = rows[7].split(",", 3)[0] + "," + rows[7].split(",")[1] + ",9," + rows[7].split(",", 3)[3]
    path = _write(tmp_path / "log.csv", rows)
    with pytest.raises(GaitDataError, match=r"column 'state' .* \[0, 1, 2, 3, 4\] .* 1 sample\(s\) in state\(s\) "
                                            r"\[9\].*first at line 9"):
        read_controller_log(path, states=[0, 1, 2, 3, 4])   # the test log's machine: stance 1-4, swing 0
    assert read_controller_log(path).data["state"].max() == 9   # not declared: any integer


def test_states_numbered_from_one_are_named_as_shifted(tmp_path):
    rows = []
    for row in _rows():
        fields = row.split(",")
        fields[2] = str(int(fields[2]) + 1)
        rows.append(",".join(fields))
    with pytest.raises(GaitDataError, match=r"numbered from 1, not 0 \(every state shifted by \+1\); subtract 1"):
        read_controller_log(_write(tmp_path / "log.csv", rows), states=[0, 1, 2, 3, 4])


def test_declared_states_accept_a_log_that_uses_some_of_them(tmp_path):
    log = read_controller_log(_write(tmp_path / "log.csv", _rows()), states=[0, 1, 2, 3, 4, 5])
    assert set(log.data["state"]) == {0, 1, 2, 3, 4}


def test_phase_that_never_resets_while_the_heel_sensor_strikes_is_refused(tmp_path):
    rows = []
    for i, row in enumerate(_rows(4 * 200)):   # 4 s: the heel sensor strikes at 1, 2 and 3 s
        fields = row.split(",")
        fields[1] = f"{i / (4 * 200 - 1):.4f}"   # a normalised time in the phase column
        rows.append(",".join(fields))
    with pytest.raises(GaitDataError, match=r"column 'phase' never resets \(no drop by more than half a stride in "
                                            r"lines 2-801\), but column heel_contact shows 3 heel strikes.*"
                                            r"rises from 0 to 1 over the whole log"):
        read_controller_log(_write(tmp_path / "log.csv", rows))


def test_phase_of_a_log_shorter_than_two_strides_is_not_judged(tmp_path):
    rows = [",".join(r.split(",")[:1] + ["0.5000"] + r.split(",")[2:]) for r in _rows()]   # 2 s: one strike
    assert read_controller_log(_write(tmp_path / "log.csv", rows)).data["phase"].eq(0.5).all()
