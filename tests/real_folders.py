"""Subject folders made from real recordings of other labs (../shared/data), as a new user would make them.

Four Vicon Nexus C3D files with Plug-in-Gait model outputs (one subject folder each, both
legs, since none has a device) and the four Fukuchi et al. (2018) treadmill force files
(one subject, imported with ``gaitstats import fukuchi``).  Mass and height come from the
files' PROCESSING:Bodymass / Height where they have them.  Used by
tests/test_real_recordings.py and shown in docs/running.md "Your own data".
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT / ".." / "shared" / "data"
C3D_DIR = SHARED / "c3d"
FUKUCHI_DIR = SHARED / "reference" / "fukuchi2018"

#: subject id -> (file, mass kg, height m, condition `mode`, lab / source repository)
VICON = {
    "GAIT01": ("treadmill_events.c3d", 55.33, 1.72, "treadmill", "python-gaitalytics"),
    "GAIT02": ("test_small.c3d", 63.6, 1.58, "overground", "python-gaitalytics"),
    "CGM01": ("pyCGM2_lower_limb_CGM24_Walking01.c3d", 77.625, 1.70, "overground", "pyCGM2 / c3d.org"),
    # gait-pig.c3d has no PROCESSING group: the mass is an assumption (per-kg Nexus outputs do not depend on it)
    "PIG01": ("gait-pig.c3d", 70.0, 1.75, "overground", "c3d.org sample 03"),
}
FUKUCHI_FILES = ("WBDS04walkT05grf.txt", "WBDS04walkT06grf.txt", "WBDS04walkT07grf.txt", "WBDS04walkT08grf.txt")

STUDIES = {
    "vicon_walking": {
        "title": "Real Vicon Nexus walking trials of four labs (Plug-in Gait model outputs)",
        "within": "mode",
        "conditions": {"mode": {"type": "string"}, "lab": {"type": "string"}},
    },
    "fukuchi_treadmill": {
        "title": "Fukuchi et al. 2018, subject WBDS04 on a dual-belt treadmill, speeds T05-T08",
        "within": "speed",
        "conditions": {"speed": {"type": "string"}},
    },
}


def available() -> bool:
    """True when ../shared holds the recordings."""
    return C3D_DIR.is_dir() and FUKUCHI_DIR.is_dir()


def write_vicon_subject(raw: Path, subject: str) -> Path:
    """One subject folder holding one real C3D file as trial ``walk``."""
    name, mass, height, mode, lab = VICON[subject]
    folder = raw / subject
    (folder / "c3d").mkdir(parents=True)
    shutil.copy2(C3D_DIR / name, folder / "c3d" / name)
    manifest = {
        "format": "gaitstats-raw/1", "id": subject, "simulated": False, "sex": "X", "age_years": None,
        "height_m": height, "mass_kg": mass, "group": "able-bodied", "device_side": None,
        "notes": f"Real recording {name} ({lab}), shared/data/c3d; see its README for provenance.",
        "trials": [{"id": "walk", "study": "vicon_walking", "conditions": {"mode": mode, "lab": lab},
                    "files": {"c3d": f"c3d/{name}"}}],
    }
    (folder / "subject.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False))
    return folder


def import_fukuchi(raw: Path) -> Path:
    """The Fukuchi files imported as a new user would: ``gaitstats import fukuchi``."""
    files = [str(FUKUCHI_DIR / name) for name in FUKUCHI_FILES]
    subprocess.run([str(Path(sys.executable).with_name("gaitstats")), "import", "fukuchi", *files, "--out", str(raw),
                    "--left-belt", "1", "--height-m", "1.75", "--study", "fukuchi_treadmill",
                    "--condition", "speed={trial}"], check=True, capture_output=True, text=True)
    return raw / "WBDS04"


def write_config(dest: Path, **events) -> Path:
    """The bundled config with the two real-data studies instead of the thesis's, impedance and SPM off."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = STUDIES
    config["spm"]["studies"] = {}          # the thesis studies it names are not these
    config["impedance"]["reference"] = None
    config["events"].update(events)
    path = dest / "config" / "config.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return path


def _copy_workflow(dest: Path) -> None:
    """What a user's clone holds besides raw/ and config/: Snakefile, workflow/, profiles/, the schemas."""
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake")
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    shutil.copytree(ROOT / "workflow", dest / "workflow", symlinks=True, ignore=ignore)
    shutil.copytree(ROOT / "profiles", dest / "profiles", ignore=ignore)
    shutil.copytree(ROOT / "src" / "gaitstats" / "schemas", dest / "src" / "gaitstats" / "schemas")


def build(dest: Path, **events) -> Path:
    """A work folder: the workflow, raw/ with the five real subjects, and config/config.yaml."""
    _copy_workflow(dest)
    raw = dest / "raw"
    raw.mkdir()
    for subject in VICON:
        write_vicon_subject(raw, subject)
    import_fukuchi(raw)
    write_config(dest, **events)
    return dest


# --------------------------------------------------------------------------- other labs, no model outputs
#: subject id -> (folder under shared/data, file, condition `mode`, lab, subject.yaml settings).  Every walking
#: trial with force plates of ../shared/data that the pipeline can analyse, and one marker-only walking file,
#: each with its own lab's marker names and with the file's model outputs left unread (``model_outputs.use``).
NO_OUTPUTS = {"model_outputs": {"use": False}}
OTHER_LABS = {
    "TRE01": ("c3d", "treadmill_events.c3d", "treadmill", "python-gaitalytics (Nexus 2.14)", NO_OUTPUTS),
    "SMA01": ("c3d", "test_small.c3d", "overground", "python-gaitalytics (Nexus 2.10)", NO_OUTPUTS),
    "CGM02": ("c3d", "pyCGM2_lower_limb_CGM24_Walking01.c3d", "overground", "pyCGM2 / c3d.org", NO_OUTPUTS),
    "PIG02": ("c3d", "gait-pig.c3d", "overground", "c3d.org sample 03", NO_OUTPUTS),
    "ZWR01": ("c3d", "vicon_zerowire.c3d", "overground", "c3d.org sample 32 (Nexus 1.6, no model)", {}),
    "GEN01": ("c3d-corpus", "sample_11_2198928.c3d", "overground", "c3d.org sample 11", NO_OUTPUTS),
    # French labels (talon = heel, gauche / droite), no plates, no pelvis markers: the trochanters give the body
    "MAR01": ("c3d-corpus", "sample_30_marche281.c3d", "overground", "c3d.org sample 30 (markers only)",
              {"markers": {"map": {"left_heel": "TLNG", "right_heel": "TLND", "left_toe": "MT1G",
                                   "right_toe": "MT1D", "left_greater_trochanter": "GTG",
                                   "right_greater_trochanter": "GTD"}}}),
}
#: Walking files with plates that the pipeline refuses, each with the cause its one-line refusal must name.
OTHER_LABS_REFUSED = {
    # Motion Analysis EVaRT: 28 analog channels, 24 scale factors, type-3 plates listed with 6 channels each
    "EVA01": ("c3d-corpus", "sample_11_evart.c3d", "ANALOG:SCALE has 24 values for ANALOG:USED = 28"),
    # unzeroed plates whose unloaded level cannot be told (-212 N resting level; a noisy third plate)
    "TY301": ("c3d-corpus", "sample_10_TYPE-3.c3d", "plate 3: the plate is never unloaded"),
    "PIG03": ("c3d-corpus", "sample_03_gait-pig-nz.c3d", "plate 3: the plate is never unloaded"),
    # one plate, no events, markers H, R, B, RF ... that no preset or role names
    "TY201": ("c3d", "TYPE-2.C3D", "no gait events"),
    "TY401": ("c3d", "TYPE-4.C3D", "no gait events"),
    # header events RIC 2.72 s, RHS 5.40 s, RTO 7.32 s: one right stride of 2.7 s with its toe-off after it
    "EB01": ("c3d", "Eb015pi.c3d", "has a toe-off between its heel strikes"),
    "EB02": ("c3d", "Eb015vr.c3d", "has a toe-off between its heel strikes"),
    "EB03": ("c3d", "Eb015si.c3d", "MIPS"),
}


def other_labs_available() -> bool:
    """True when ../shared holds the other labs' recordings."""
    return (SHARED / "c3d").is_dir() and (SHARED / "c3d-corpus").is_dir()


def _mass_kg(path: Path) -> float:
    """PROCESSING:Bodymass when the file states it, else 70 kg (a GRF in N does not depend on it)."""
    import ezc3d

    try:
        value = ezc3d.c3d(str(path), extract_forceplat_data=False)["parameters"]["PROCESSING"]["Bodymass"]["value"]
        mass = float(value[0])
    except (KeyError, IndexError, RuntimeError, ValueError):
        return 70.0
    return mass if 10 < mass < 300 else 70.0


def write_other_lab_subject(raw: Path, subject: str, table: dict | None = None) -> Path:
    """One subject folder holding one real C3D file as trial ``walk``, with its :data:`OTHER_LABS` settings."""
    folder_name, name, mode, lab, settings = (table or OTHER_LABS)[subject]
    source = SHARED / folder_name / name
    folder = raw / subject
    (folder / "c3d").mkdir(parents=True)
    shutil.copy2(source, folder / "c3d" / name)
    manifest = {
        "format": "gaitstats-raw/1", "id": subject, "simulated": False, "sex": "X", "age_years": None,
        "height_m": 1.70, "mass_kg": _mass_kg(source), "group": "able-bodied", "device_side": None,
        "notes": f"Real recording {name} ({lab}), shared/data/{folder_name}; see its README for provenance.",
        "settings": settings,
        "trials": [{"id": "walk", "study": "other_labs", "conditions": {"mode": mode, "lab": lab},
                    "files": {"c3d": f"c3d/{name}"}}],
    }
    if not settings:
        del manifest["settings"]
    (folder / "subject.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False))
    return folder


def build_other_labs(dest: Path, subjects=None) -> Path:
    """A work folder: the workflow, raw/ with the :data:`OTHER_LABS` subjects, a config with their study."""
    _copy_workflow(dest)
    for subject in subjects or OTHER_LABS:
        write_other_lab_subject(dest / "raw", subject)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"] = {"other_labs": {
        "title": "Real walking trials of other labs and systems, without model outputs",
        "within": "mode", "conditions": {"mode": {"type": "string"}, "lab": {"type": "string"}}}}
    config["impedance"]["reference"] = None
    config["events"]["source"] = "auto"
    path = dest / "config" / "config.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return dest
