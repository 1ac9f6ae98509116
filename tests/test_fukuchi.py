"""Fukuchi et al. (2018) treadmill files: gaitstats.io.fukuchi and `gaitstats import fukuchi`."""

import gzip
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from numpy.testing import assert_allclose

from gaitstats.cli import main
from gaitstats.config import load_config
from gaitstats.conventions import STANDARD_GRAVITY_M_S2
from gaitstats.errors import GaitDataError, GaitDataWarning
from gaitstats.io import fukuchi
from gaitstats.io.treadmill import read_treadmill_csv
from gaitstats.manifest import load_subject, subject_problems
from gaitstats.workflow.checks import read_trial_file

ROOT = Path(__file__).resolve().parents[1]
CONFIG = load_config(ROOT / "config" / "config.yaml")
REAL = ROOT / ".." / "shared" / "data" / "reference" / "fukuchi2018"
REAL_FILES = sorted(REAL.glob("WBDS04walkT0[5-8]grf.txt")) if REAL.is_dir() else []
needs_real = pytest.mark.skipif(len(REAL_FILES) != 4, reason=f"{REAL} (the four Fukuchi 2018 files) is absent")
FS = 300.0
BW = 600.0
#: Unloaded vertical readings of the synthetic belts, N (the real files: down to -22 to -33 N).
UNLOADED = {1: 0.0, 2: -25.0}
COPZ = {1: 1150.0, 2: 1280.0}   # mm: belt 1 to the left of belt 2 in a right-handed frame walking +X


def _synthetic(n=3000, *, walking_sign=1):
    """Columns of a Fukuchi-style file: strides of 1 s, stances of 0.62 s, belt 2 half a stride later."""
    sample = np.arange(1, n + 1)
    t = (sample - 1) / FS
    columns = {"Time": sample}
    for belt, shift in ((1, 0.1), (2, 0.6)):
        phase = ((t - shift) % 1.0) / 0.62
        stance = phase < 1.0
        fy = np.where(stance, 1.1 * BW * np.sin(np.pi * phase), UNLOADED[belt])
        # braking (against walking) in the first half of stance, propulsion in the second
        fx = np.where(stance, -0.2 * BW * np.sin(2 * np.pi * phase), 0.0) * walking_sign
        # belt 1 is left: at the smaller Z walking +X (Z = X x Y points right), at the larger walking -X
        z = COPZ[belt] if walking_sign == 1 else COPZ[3 - belt]
        medial = np.sign(COPZ[3 - belt] - COPZ[belt]) * walking_sign    # towards the other belt along Z
        fz = np.where(stance, medial * 0.05 * BW * np.sin(np.pi * phase), 0.0)
        copx = np.where(stance, 2400.0 - 500.0 * phase * walking_sign, 2149.0)
        copz = np.where(stance, z, 976.7)
        ty = np.where(stance, 4000.0 * np.sin(2 * np.pi * phase), 0.0)
        for name, values in (("Fx", fx), ("Fy", fy), ("Fz", fz), ("COPx", copx), ("COPy", 0 * t), ("COPz", copz),
                             ("Ty", ty)):
            columns[f"{name}{belt}"] = np.round(values, 2)
    return columns


def _write(path, columns=None, **kwargs):
    columns = _synthetic(**kwargs) if columns is None else columns
    names = list(fukuchi.COLUMNS)
    lines = ["\t".join(names)]
    for k in range(len(columns["Time"])):
        lines.append("\t".join(f"{columns[c][k]:g}" for c in names))
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _import(files, out, *extra):
    return main(["import", "fukuchi", *map(str, files), "--out", str(out), "--left-belt", "1", "--height-m", "1.70",
                 "--study", "slopes", "--condition", "slope_deg=0", *extra])


# --------------------------------------------------------------------------- reading and converting
def test_axes_units_and_moments_of_the_conversion(tmp_path):
    grf = fukuchi.read_fukuchi_grf(_write(tmp_path / "WBDS01walkT01grf.txt"))
    table = fukuchi.to_treadmill_table(grf, rate_hz=FS)
    assert list(table.columns) == fukuchi.treadmill_columns()
    assert_allclose(table["time_s"], (grf.sample - 1) / FS, rtol=0, atol=0)        # sample k -> (k - 1) / 300 s
    c = grf.channels
    for b in (1, 2):
        assert_allclose(table[f"belt{b}_Fx_N"], c[f"Fx{b}"])        # along the belt, walking +X
        assert_allclose(table[f"belt{b}_Fy_N"], -c[f"Fz{b}"])       # lateral, to the left: -Z (Z = X x Y, right)
        assert_allclose(table[f"belt{b}_Fz_N"], c[f"Fy{b}"])        # up
        loaded = c[f"Fy{b}"] > 100
        fz = table[f"belt{b}_Fz_N"][loaded]
        # the CoP comes back from the moments about the origin: x = -My / Fz, y = Mx / Fz (z = 0), in m
        assert_allclose(-table[f"belt{b}_My_Nm"][loaded] / fz, c[f"COPx{b}"][loaded] / 1000, rtol=1e-12)
        assert_allclose(table[f"belt{b}_Mx_Nm"][loaded] / fz, -c[f"COPz{b}"][loaded] / 1000, rtol=1e-12)
        # about the vertical: r x F plus the free moment, N*mm -> N*m
        x, y = c[f"COPx{b}"] / 1000, -c[f"COPz{b}"] / 1000
        expected = x * table[f"belt{b}_Fy_N"] - y * table[f"belt{b}_Fx_N"] + c[f"Ty{b}"] / 1000
        assert_allclose(table[f"belt{b}_Mz_Nm"], expected, rtol=1e-12, atol=1e-9)


def test_walking_towards_minus_x_turns_the_frame_about_the_vertical(tmp_path):
    grf = fukuchi.read_fukuchi_grf(_write(tmp_path / "f.txt", walking_sign=-1))
    table = fukuchi.to_treadmill_table(grf, rate_hz=FS, walking_sign=-1)
    assert_allclose(table["belt1_Fx_N"], -grf.channels["Fx1"])
    assert_allclose(table["belt1_Fy_N"], grf.channels["Fz1"])     # y = z x x = Y x (-X) = +Z
    assert_allclose(table["belt1_Fz_N"], grf.channels["Fy1"])
    assert fukuchi.walking_direction(grf, rate_hz=FS)["sign"] == -1


def test_walking_direction_from_braking_then_propulsion(tmp_path):
    grf = fukuchi.read_fukuchi_grf(_write(tmp_path / "f.txt"))
    found = fukuchi.check_walking_direction(grf, rate_hz=FS, walking_sign=1)
    assert found["sign"] == 1 and found["towards_minus_x"] == 0
    assert found["belt1"]["stances"] >= 8                      # 10 s of 1-s strides, cut ones left out
    backwards = fukuchi.read_fukuchi_grf(_write(tmp_path / "b.txt", walking_sign=-1))
    with pytest.raises(GaitDataError, match=r"b\.txt: columns Fx1, Fx2: the subject walks towards -X, not \+X as "
                                            r"declared \(0 of \d+ stances .* towards -X\)\. Pass --walking-axis=-x"):
        fukuchi.check_walking_direction(backwards, rate_hz=FS, walking_sign=1)


def test_no_stances_means_no_direction(tmp_path):
    columns = _synthetic()
    for b in (1, 2):
        columns[f"Fy{b}"] = np.full(3000, -20.0)
    grf = fukuchi.read_fukuchi_grf(_write(tmp_path / "quiet.txt", columns))
    with pytest.raises(GaitDataError, match=r"quiet\.txt: columns Fx1, Fx2: cannot tell the walking direction"):
        fukuchi.check_walking_direction(grf, rate_hz=FS)


def test_side_check_warns_only_when_the_declared_left_belt_lies_right(tmp_path):
    grf = fukuchi.read_fukuchi_grf(_write(tmp_path / "f.txt"))
    assert fukuchi.side_check(grf, left_belt=1) is None
    assert "belt 2 is declared left" in fukuchi.side_check(grf, left_belt=2)
    assert fukuchi.side_check(grf, left_belt=2, walking_sign=-1) is None   # walking -X: larger Z is left


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda lines: lines.__setitem__(0, lines[0].replace("Fy1", "Fy_1")),
         r"f\.txt: line 1, column 3: expected the header field 'Fy1' .*; found 'Fy_1'"),
        (lambda lines: lines.__setitem__(0, lines[0] + "\tFx3"),
         r"f\.txt: line 1, column 16: expected the header field '\(the end of the line\)' .*; found 'Fx3'"),
        (lambda lines: lines.__setitem__(0, lines[0].replace("\t", ",")),
         r"f\.txt: line 1, column 1: expected the header field 'Time' .*; found 'Time,Fx1,"),
        (lambda lines: lines.__setitem__(5, "\t".join(["5", "abc"] + lines[5].split("\t")[2:])),
         r"f\.txt: line 6, column Fx1: expected a finite number \(N\); found 'abc'"),
        (lambda lines: lines.__setitem__(7, "\t".join(lines[7].split("\t")[:6] + ["nan"] + lines[7].split("\t")[7:])),
         r"f\.txt: line 8, column COPz1: expected a finite number \(mm\); found 'nan'"),
        (lambda lines: lines.pop(10),
         r"f\.txt: line 11, column Time: expected sample 10 \(Time counts consecutive samples, one per line\); "
         r"found '11'"),
        (lambda lines: lines.__setitem__(1, "\t".join(["0.5"] + lines[1].split("\t")[1:])),
         r"f\.txt: line 2, column Time: expected a whole sample number >= 1 \(Time counts samples, not seconds\); "
         r"found '0.5'"),
        (lambda lines: lines.__setitem__(20, lines[20].rsplit("\t", 2)[0]),
         r"f\.txt: line 21: expected 15 tab-separated fields; found 13"),
    ],
    ids=["header", "extra-column", "commas", "text-cell", "nan", "missing-sample", "time-in-seconds", "short-line"],
)
def test_bad_input_is_one_line_naming_file_line_column(tmp_path, edit, message):
    path = _write(tmp_path / "f.txt")
    lines = path.read_text().splitlines()
    edit(lines)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(GaitDataError, match=message) as info:
        fukuchi.read_fukuchi_grf(path)
    assert "\n" not in str(info.value)


def test_empty_and_missing_files(tmp_path):
    (tmp_path / "empty.txt").write_text("")
    with pytest.raises(GaitDataError, match=r"empty\.txt: empty file; expected the tab-separated header Time, Fx1"):
        fukuchi.read_fukuchi_grf(tmp_path / "empty.txt")
    with pytest.raises(GaitDataError, match=r"none\.txt: file not found"):
        fukuchi.read_fukuchi_grf(tmp_path / "none.txt")


# --------------------------------------------------------------------------- the command
def test_import_round_trip_through_the_treadmill_reader(tmp_path, capsys):
    source = _write(tmp_path / "WBDS01walkT03grf.txt")
    assert _import([source], tmp_path / "raw", "--mass-kg", "61.2") == 0
    folder = tmp_path / "raw" / "WBDS01"
    assert sorted(p.name for p in (tmp_path / "raw").iterdir()) == ["WBDS01"]      # no scratch folder left
    meta = yaml.safe_load((folder / "subject.yaml").read_text())
    assert meta["format"] == "gaitstats-raw/1" and meta["simulated"] is False and meta["device_side"] is None
    assert meta["group"] == "able-bodied" and meta["mass_kg"] == 61.2
    assert "doi:10.6084/m9.figshare.5722711" in meta["notes"] and "CC BY 4.0" in meta["notes"]
    trial = load_subject(tmp_path / "raw", "WBDS01", studies=CONFIG["studies"]).trial("T03")
    assert trial.conditions == {"slope_deg": 0} and trial.rate_hz == {"treadmill": 300.0}
    assert meta["trials"][0]["belt_sides"] == {"belt1": "left", "belt2": "right"}
    assert trial.files["treadmill"] == folder / "treadmill" / "T03.csv.gz"
    with gzip.open(trial.files["treadmill"], "rt") as handle:
        assert handle.readline().strip() == ",".join(fukuchi.treadmill_columns())

    raw = fukuchi.read_fukuchi_grf(source)
    grf = read_treadmill_csv(trial.files["treadmill"], rate_hz=trial.rate_hz["treadmill"], remove_offset=False)
    assert_allclose(grf.time_s, (np.arange(1, 3001) - 1) / 300.0, rtol=1e-9)    # written with 10 digits
    assert grf.rate_hz_measured == pytest.approx(300.0, rel=1e-9)
    assert_allclose(grf.belt("belt1").force_N[:, 2], raw.channels["Fy1"], rtol=1e-9)
    assert_allclose(grf.belt("belt2").force_N[:, 0], raw.channels["Fx2"], rtol=1e-9)
    assert_allclose(grf.belt("belt2").force_N[:, 1], -raw.channels["Fz2"], rtol=1e-9)
    # through the workflow's reader with the trial's rate; the config's 1000 Hz refuses the file
    read = read_trial_file("treadmill", trial.files["treadmill"], CONFIG, rate_hz=trial.rate_hz["treadmill"])
    assert_allclose(read.belt("belt2").offset_force_N[2], UNLOADED[2], atol=0.01)   # the reader removes -25 N
    with pytest.raises(GaitDataError, match=r"declared 1000 Hz"):
        read_trial_file("treadmill", trial.files["treadmill"], CONFIG)
    assert "T03, 3000 samples at 300 Hz, walking towards +X" in capsys.readouterr().out


def test_import_estimates_the_mass_from_the_mean_vertical_force(tmp_path, capsys):
    source = _write(tmp_path / "WBDS01walkT03grf.txt")
    assert _import([source], tmp_path / "raw") == 0
    raw = fukuchi.read_fukuchi_grf(source)
    # offsets removed: belt 2 rests at -25 N when unloaded
    expected = np.mean(raw.channels["Fy1"] + raw.channels["Fy2"] - UNLOADED[2]) / STANDARD_GRAVITY_M_S2
    meta = yaml.safe_load((tmp_path / "raw" / "WBDS01" / "subject.yaml").read_text())
    assert meta["mass_kg"] == pytest.approx(expected, abs=0.01)    # rounded to 10 g
    assert "mass_kg estimated as the mean total vertical force / g" in meta["notes"]
    assert f"estimated {meta['mass_kg']:g} kg" in capsys.readouterr().out


def test_import_condition_from_the_trial_id_and_the_left_belt(tmp_path, capsys):
    sources = [_write(tmp_path / "WBDS01walkT03grf.txt"), _write(tmp_path / "WBDS01walkT04grf.txt", n=2400)]
    with warnings.catch_warnings():   # the CLI prints a warning on one line (and the suite makes them errors)
        warnings.simplefilter("always", GaitDataWarning)
        code = main(["import", "fukuchi", *map(str, sources), "--out", str(tmp_path / "raw"), "--left-belt", "2",
                     "--height-m", "1.7", "--study", "treadmill_walking", "--condition", "speed={trial}",
                     "--condition", "slope_deg=0", "--mass-kg", "60"])
    assert code == 0
    assert re.search(r"warning: \S+WBDS01walkT03grf\.txt: belt 2 is declared left, but its loaded COPz \(median 1280 "
                     r"mm, belt 1: 1150 mm\) puts it on the right", capsys.readouterr().err)
    meta = yaml.safe_load((tmp_path / "raw" / "WBDS01" / "subject.yaml").read_text())
    assert [(t["id"], t["conditions"]) for t in meta["trials"]] == [("T03", {"speed": "T03", "slope_deg": 0}),
                                                                   ("T04", {"speed": "T04", "slope_deg": 0})]
    assert meta["trials"][1]["belt_sides"] == {"belt1": "right", "belt2": "left"}
    assert subject_problems(tmp_path / "raw" / "WBDS01") == []


def test_import_refuses_and_writes_nothing(tmp_path, capsys):
    backwards = _write(tmp_path / "WBDS01walkT03grf.txt", walking_sign=-1)
    assert _import([backwards], tmp_path / "raw") == 1
    assert "Pass --walking-axis=-x" in capsys.readouterr().err
    assert not (tmp_path / "raw").exists()
    assert _import([backwards], tmp_path / "raw", "--walking-axis=-x", "--mass-kg", "60", "--height-m", "170") == 1
    assert re.search(r"raw/WBDS01/subject\.yaml: field height_m: expected a number > 0\.5 and <= 2\.5.*found 170\.0",
                     capsys.readouterr().err)
    assert not (tmp_path / "raw").exists()
    assert _import([backwards], tmp_path / "raw", "--walking-axis=-x", "--mass-kg", "60") == 0
    assert _import([backwards], tmp_path / "raw", "--walking-axis=-x", "--mass-kg", "60") == 1
    assert "WBDS01: already exists; expected a new subject folder" in capsys.readouterr().err


def test_import_needs_the_left_belt(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["import", "fukuchi", str(_write(tmp_path / "WBDS01walkT03grf.txt")), "--out", str(tmp_path / "raw"),
              "--height-m", "1.7", "--study", "slopes"])
    assert info.value.code == 2
    assert "--left-belt" in capsys.readouterr().err


@pytest.mark.parametrize(("sides", "message"), [
    ({"belt1": "middle"}, r"field trials\[0\]\.belt_sides\.belt1: expected one of \['left', 'right'\]"),
    ({"plate1": "left"}, r"field trials\[0\]\.belt_sides: expected text matching '\^belt\[0-9\]\+\$'; found 'plate1'"),
])
def test_belt_sides_schema(tmp_path, sides, message):
    assert _import([_write(tmp_path / "WBDS01walkT03grf.txt")], tmp_path / "raw", "--mass-kg", "60") == 0
    path = tmp_path / "raw" / "WBDS01" / "subject.yaml"
    meta = yaml.safe_load(path.read_text())
    meta["trials"][0]["belt_sides"] = sides
    path.write_text(yaml.safe_dump(meta, sort_keys=False))
    problems = subject_problems(tmp_path / "raw" / "WBDS01")
    assert len(problems) == 1 and re.search(message, problems[0]), problems


# --------------------------------------------------------------------------- the real files
@pytest.fixture(scope="module")
def real_import(tmp_path_factory):
    out = tmp_path_factory.mktemp("fukuchi")
    assert main(["import", "fukuchi", *map(str, REAL_FILES), "--out", str(out), "--left-belt", "1",
                 "--height-m", "1.70", "--study", "treadmill_walking", "--condition", "speed={trial}"]) == 0
    return out / "WBDS04"


@needs_real
def test_real_files_walk_towards_plus_x_in_every_stance():
    for path in REAL_FILES:
        found = fukuchi.check_walking_direction(fukuchi.read_fukuchi_grf(path), rate_hz=FS, walking_sign=1)
        assert found["towards_minus_x"] == 0 and found["towards_plus_x"] == found["stances"] >= 56


@needs_real
def test_real_files_centre_of_pressure_travels_backwards_with_the_belt():
    """An independent check of the direction: on a treadmill the stance foot rides the belt backwards."""
    from gaitstats.signals.contacts import detect_contacts

    grf = fukuchi.read_fukuchi_grf(REAL_FILES[0])
    for b in (1, 2):
        contacts = [c for c in detect_contacts(grf.channels[f"Fy{b}"], sampling_rate_hz=FS, threshold_N=100.0,
                                               min_contact_s=0.2) if not (c.starts_at_edge or c.ends_at_edge)]
        copx = grf.channels[f"COPx{b}"]
        travel = [copx[c.off_index - 5] - copx[c.on_index + 5] for c in contacts]
        assert np.all(np.array(travel) < -200.0)     # mm; the README: about 900 mm over a whole stance


@needs_real
def test_real_stride_times_are_the_documented_ones(real_import):
    """shared/data/reference/README.md: strides of 1.01, 0.95, 0.91 and 0.88 s for T05 to T08."""
    from gaitstats.signals.events import belt_events
    from gaitstats.signals.filtering import butterworth_lowpass

    subject = load_subject(real_import.parent, "WBDS04")
    weight = subject.mass_kg * STANDARD_GRAVITY_M_S2
    for trial, expected in zip(("T05", "T06", "T07", "T08"), (1.01, 0.95, 0.91, 0.88)):
        t = subject.trial(trial)
        grf = read_trial_file("treadmill", t.files["treadmill"], CONFIG, rate_hz=t.rate_hz["treadmill"])
        for belt in grf.belts:
            fz = butterworth_lowpass(belt.vertical_N, sampling_rate_hz=grf.rate_hz_measured, cutoff_hz=20.0)
            events = belt_events(grf.time_s, fz, body_weight_N=weight, min_contact_s=0.2, belt=belt.name)
            strikes = events.loc[events["kind"] == "heel_strike", "time_s"].to_numpy()
            assert 28 <= strikes.size <= 35                                  # README: 29 to 34 contacts per belt
            # the README gives two decimals; 1/300 s sample steps
            assert np.median(np.diff(strikes)) == pytest.approx(expected, abs=0.006)


@needs_real
def test_real_mass_estimate_and_peak_forces(real_import):
    subject = load_subject(real_import.parent, "WBDS04")
    assert 56.0 < subject.mass_kg < 60.0          # 58.1 kg: mean total vertical force / g, offsets removed
    peaks = []
    for trial in subject.trials:
        grf = read_trial_file("treadmill", trial.files["treadmill"], CONFIG, rate_hz=trial.rate_hz["treadmill"])
        peaks += [float(b.vertical_N.max()) for b in grf.belts]
    assert 660.0 < min(peaks) and max(peaks) < 950.0     # README: peaks of about 730 to 940 N


def test_inspect_reads_an_imported_file_at_its_own_rate(tmp_path, capsys):
    import json

    assert _import([_write(tmp_path / "WBDS01walkT03grf.txt")], tmp_path / "raw", "--mass-kg", "60") == 0
    capsys.readouterr()
    assert main(["inspect", str(tmp_path / "raw" / "WBDS01" / "treadmill" / "T03.csv.gz"), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["rate_hz"] == 300.0
    assert len(summary["detected_events"]["belt1"]["heel_strike"]) >= 8    # 10 s of 1-s strides
