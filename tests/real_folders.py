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


def build(dest: Path, **events) -> Path:
    """A work folder: the workflow, raw/ with the five real subjects, and config/config.yaml."""
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake")
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    shutil.copytree(ROOT / "workflow", dest / "workflow", symlinks=True, ignore=ignore)
    shutil.copytree(ROOT / "profiles", dest / "profiles", ignore=ignore)
    shutil.copytree(ROOT / "src" / "gaitstats" / "schemas", dest / "src" / "gaitstats" / "schemas")
    raw = dest / "raw"
    raw.mkdir()
    for subject in VICON:
        write_vicon_subject(raw, subject)
    import_fukuchi(raw)
    write_config(dest, **events)
    return dest
