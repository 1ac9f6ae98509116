"""Tests for gaitstats.io.treadmill: treadmill CSV reader, unloaded offsets, C3D belts."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io.treadmill import read_treadmill_csv, unloaded_offset

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared"
FS = 1000.0
BW = 700.0
OFFSETS = {"belt1": (3.0, -2.0, -25.0, 0.5, -0.2, 0.1), "belt2": (-1.0, 4.0, 18.0, -0.3, 0.0, 0.2)}


def _fz(t, *, shift_s=0.0, stride_s=1.0, stance_s=0.62):
    phase = (t - shift_s) % stride_s
    return np.where(phase < stance_s, 1.1 * BW * np.sin(np.pi * phase / stance_s), 0.0)


def _write(path, *, n=6000, offsets=OFFSETS, rate_hz=FS, fz2=None):
    t = np.arange(n) / rate_hz
    columns, data = ["time_s"], [t]
    for belt, shift in (("belt1", 0.1), ("belt2", 0.6)):
        fz = _fz(t, shift_s=shift) if (belt == "belt1" or fz2 is None) else fz2(t)
        channels = [0.2 * fz, 0.05 * fz, fz, 0.01 * fz, 0.1 * fz, 0.001 * fz]
        for k, (name, values) in enumerate(zip(("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"),
                                               channels)):
            columns.append(f"{belt}_{name}")
            data.append(values + offsets[belt][k])
    np.savetxt(path, np.column_stack(data), delimiter=",", header=",".join(columns),
               comments="", fmt="%.6f")
    return path, t


def test_reads_belts_and_removes_offsets(tmp_path):
    path, t = _write(tmp_path / "walk.csv")
    grf = read_treadmill_csv(path)
    assert [b.name for b in grf.belts] == ["belt1", "belt2"]
    assert grf.belt("belt1").force_N.shape == (t.size, 3)
    assert grf.belt("belt2").moment_Nm.shape == (t.size, 3)
    for belt in grf.belts:
        expected = np.array(OFFSETS[belt.name])
        # quiet windows are exactly the offset (the synthetic swing is noise-free)
        np.testing.assert_allclose(belt.offset_force_N, expected[:3], atol=1e-6)
        np.testing.assert_allclose(belt.offset_moment_Nm, expected[3:], atol=1e-6)
        np.testing.assert_allclose(belt.vertical_N,
                                   _fz(t, shift_s=0.1 if belt.name == "belt1" else 0.6),
                                   atol=1e-5)
        assert belt.quiet_s > 1.0  # 38 % swing of 6 s


def test_keeps_offsets_when_asked(tmp_path):
    path, _ = _write(tmp_path / "walk.csv")
    grf = read_treadmill_csv(path, remove_offset=False)
    assert grf.belt("belt1").vertical_N.min() == pytest.approx(-25.0)


def test_belt_never_unloaded_is_an_error(tmp_path):
    path, _ = _write(tmp_path / "walk.csv", fz2=lambda t: 350.0 + 20.0 * np.sin(t))  # standing
    with pytest.raises(GaitDataError, match=r"walk\.csv: belt2: the plate is never unloaded"):
        read_treadmill_csv(path)


def test_belt_constant_zero_is_an_error(tmp_path):
    path, _ = _write(tmp_path / "walk.csv", fz2=lambda t: 0.0 * t, offsets={**OFFSETS, "belt2": (0.0,) * 6})
    with pytest.raises(GaitDataError, match=r"walk\.csv: belt2: belt2_Fz_N is 0 N in all 6000 samples; "
                                            r"expected a loaded belt"):
        read_treadmill_csv(path)


def test_negated_vertical_force_names_the_sign_and_the_scale_fix(tmp_path):
    path, _ = _write(tmp_path / "walk.csv")
    grf = read_treadmill_csv(path, remove_offset=False)
    negated = {"belt1_Fz_N": -1.0, "belt2_Fz_N": -1.0}
    with pytest.raises(GaitDataError, match=r"walk\.csv: belt1: belt1_Fz_N is negative under load \(down to "
                                            r"-7\d\d(\.\d+)? N.*expected loaded Fz > 0 \(force on the foot, z up\)\. "
                                            r"Multiply it by -1 with treadmill\.scale in config/config\.yaml; "
                                            r"belt2_Fz_N is negative too"):
        read_treadmill_csv(path, scale=negated)
    # the fix the message gives: scaling the negated file back by -1 reads it again
    flipped = tmp_path / "flipped.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    cols = [header.index("belt1_Fz_N"), header.index("belt2_Fz_N")]
    out = [lines[0]]
    for line in lines[1:]:
        fields = line.split(",")
        for c in cols:
            fields[c] = repr(-float(fields[c]))
        out.append(",".join(fields))
    flipped.write_text("\n".join(out) + "\n")
    fixed = read_treadmill_csv(flipped, scale=negated, remove_offset=False)
    np.testing.assert_allclose(fixed.belt("belt1").vertical_N, grf.belt("belt1").vertical_N)


def test_offset_settings_are_passed_to_the_offset_estimate(tmp_path):
    path, _ = _write(tmp_path / "walk.csv", fz2=lambda t: 150.0 + 20.0 * np.sin(t))
    with pytest.raises(GaitDataError, match=r"belt2: the plate is never unloaded"):
        read_treadmill_csv(path)
    grf = read_treadmill_csv(path, offset={"max_offset_N": 200.0, "band_N": 30.0})
    assert grf.belt("belt2").offset_force_N[2] > 100.0
    with pytest.raises(TypeError, match=r"unknown setting\(s\) \['window'\]"):
        read_treadmill_csv(path, offset={"window": 0.1})


def test_empty_force_field_is_an_error_without_a_warning(tmp_path):
    path, _ = _write(tmp_path / "walk.csv")
    lines = path.read_text().splitlines()
    fields = lines[99].split(",")
    fields[1] = ""
    lines[99] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error", GaitDataWarning)
        with pytest.raises(GaitDataError, match=r"empty field\(s\) at line 100 column 'belt1_Fx_N'\. "):
            read_treadmill_csv(path)


def test_missing_belt_column(tmp_path):
    path, _ = _write(tmp_path / "walk.csv")
    text = path.read_text().replace("belt2_Mz_Nm", "belt2_Tz")
    path.write_text(text)
    with pytest.raises(GaitDataError, match=r"missing column\(s\) \['belt2_Mz_Nm'\].*treadmill\.rename"):
        read_treadmill_csv(path)


def test_rate_far_from_declared(tmp_path):
    path, _ = _write(tmp_path / "walk.csv", rate_hz=300.0, n=3000)
    with pytest.raises(GaitDataError, match=r"sampling rate 300(\.0\d*)? Hz.*declared 1000 Hz.*treadmill\.rate_hz"):
        read_treadmill_csv(path)


def test_missing_force_value_is_an_error(tmp_path):
    path, _ = _write(tmp_path / "walk.csv")
    lines = path.read_text().splitlines()
    fields = lines[100].split(",")
    fields[3] = "nan"
    lines[100] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error", GaitDataWarning)  # the error alone, no NaN-run warning
        with pytest.raises(GaitDataError, match=r"column 'belt1_Fz_N': 1 missing value \('nan'\) at "
                                                r"line 101; expected a number in every sample"):
            read_treadmill_csv(path)


def test_unloaded_offset_uses_quiet_windows_only():
    t = np.arange(0.0, 5.0, 1 / FS)
    fz = _fz(t) + 12.0
    offset, quiet_s = unloaded_offset(np.column_stack([fz, fz, fz]), sampling_rate_hz=FS)
    assert offset[2] == pytest.approx(12.0, abs=1e-9)
    assert quiet_s == pytest.approx(5.0 * 0.38, abs=0.2)  # swing share; the band admits edge windows


@pytest.mark.skipif(not (SHARED / "data" / "c3d" / "treadmill_events.c3d").exists(),
                    reason="shared/data/c3d/treadmill_events.c3d not available")
def test_belts_from_c3d_treadmill_trial():
    from gaitstats.io.c3d import read_c3d
    from gaitstats.io.treadmill import belts_from_c3d

    trial = read_c3d(SHARED / "data" / "c3d" / "treadmill_events.c3d")
    grf = belts_from_c3d(trial)
    assert [b.name for b in grf.belts] == ["belt1", "belt2"]
    assert grf.time_s[0] == pytest.approx(0.44) and grf.rate_hz_measured == 1000.0
    for belt, peak in zip(grf.belts, (609.0, 600.0)):  # README: peak resultant 609, 600 N
        assert np.linalg.norm(belt.force_N, axis=1).max() == pytest.approx(peak, abs=5.0)
        assert abs(belt.offset_force_N[2]) < 5.0  # Nexus zeroed these plates
        # x is the walking direction: the belt pushes the foot backwards at heel strike
        # and forwards at push-off, so Fx takes both signs during stance
        assert belt.force_N[:, 0].min() < -20.0 < 20.0 < belt.force_N[:, 0].max()
