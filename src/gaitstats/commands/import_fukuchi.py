"""``gaitstats import fukuchi FILE... --out DIR --left-belt 1|2 --height-m H --study S``: one subject folder.

Converts Fukuchi et al. (2018) treadmill force files (``WBDS04walkT05grf.txt``, one per trial;
:mod:`gaitstats.io.fukuchi`) into ``DIR/<SUBJECT>/`` in the raw-data format (docs/raw-data.md):
``subject.yaml`` and ``treadmill/<trial>.csv.gz``, one trial per file, each with ``rate_hz:
{treadmill: ...}`` and ``belt_sides`` from ``--left-belt`` (the files do not say which belt is left).
Without ``--mass-kg`` the body mass is the mean total vertical force / g (printed, and said in the
notes).  Nothing is written outside ``DIR``, and nothing when a file is refused.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import tempfile
import warnings
from pathlib import Path

from gaitstats.errors import GaitDataError, GaitDataWarning

__all__ = ["GROUP", "HELP", "NAME", "add_arguments", "run"]

GROUP = "import"
NAME = "fukuchi"
HELP = ("write one gaitstats subject folder from Fukuchi et al. (2018) treadmill force files "
        "(WBDS..walkT..grf.txt; doi:10.6084/m9.figshare.5722711)")

_CITATION = ("Fukuchi CA, Fukuchi RK, Duarte M (2018). A public data set of overground and treadmill walking "
             "kinematics and kinetics in healthy individuals. PeerJ 6:e4640. Data: doi:10.6084/m9.figshare.5722711, "
             "licence CC BY 4.0")
_ID = re.compile(r"^[A-Za-z0-9_]+$")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", type=Path, help="force files, one per trial (WBDS04walkT05grf.txt)")
    parser.add_argument("--out", type=Path, required=True,
                        help="folder to write the subject folder into (it must not hold that subject yet)")
    parser.add_argument("--left-belt", type=int, choices=(1, 2), required=True,
                        help="the belt under the left foot (the files do not say)")
    parser.add_argument("--height-m", type=float, required=True, help="standing height, m (the files do not say)")
    parser.add_argument("--study", required=True, help="study of every trial, as declared in config/config.yaml")
    parser.add_argument("--condition", action="append", default=[], metavar="LABEL=VALUE",
                        help="condition label of every trial (repeatable); {trial} in VALUE is the trial id, "
                             "e.g. --condition speed={trial}")
    parser.add_argument("--mass-kg", type=float, default=None,
                        help="body mass, kg (default: mean total vertical force / g, averaged over the files)")
    parser.add_argument("--subject", default=None, help="subject id (default: from the file names, WBDS04)")
    parser.add_argument("--sex", choices=("F", "M", "X"), default="X", help="F, M or X (not stated; default)")
    parser.add_argument("--age-years", type=float, default=None, help="age, years")
    parser.add_argument("--rate-hz", type=float, default=300.0,
                        help="sampling rate of the files, Hz (default 300, the data set's force rate)")
    parser.add_argument("--walking-axis", choices=("+x", "-x"), default="+x",
                        help="direction of walking along the files' X axis (default +x; checked against the "
                             "fore-aft forces)")


def _names(path: Path, subject: str | None) -> tuple[str, str]:
    from gaitstats.io.fukuchi import FILE_NAME

    match = FILE_NAME.match(path.name)
    if match:
        return subject or match["subject"], match["trial"]
    if subject is None or not _ID.match(path.stem):
        raise GaitDataError(f"{path}: file name {path.name!r} does not follow the data set's WBDS<nn>walk<Tnn>grf.txt; "
                            "expected that name, or --subject and a stem of letters, digits and _ (the trial id).")
    return subject, path.stem


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _conditions(options: list[str], trial: str) -> dict:
    conditions = {}
    for option in options:
        label, sep, value = option.partition("=")
        if not sep or not label:
            raise GaitDataError(f"--condition {option!r}: expected LABEL=VALUE (e.g. speed={{trial}}).")
        value = value.replace("{trial}", trial)
        try:
            number = float(value)
        except ValueError:
            conditions[label] = value
        else:
            conditions[label] = int(number) if number.is_integer() and "." not in value else number
    return conditions


def run(args: argparse.Namespace) -> int:
    import yaml

    from gaitstats.io import fukuchi
    from gaitstats.io.treadmill import read_treadmill_csv
    from gaitstats.manifest import subject_problems

    if not args.rate_hz > 0:
        raise GaitDataError(f"--rate-hz {args.rate_hz:g}: expected a rate > 0 Hz (the data set: 300).")
    sign = 1 if args.walking_axis == "+x" else -1
    named = [(path, *_names(path, args.subject)) for path in args.files]
    subjects = sorted({s for _, s, _ in named})
    if len(subjects) != 1 or not re.match(r"^[A-Za-z0-9]+$", subjects[0]):
        raise GaitDataError(f"{', '.join(map(str, args.files))}: expected the files of one subject (id of letters "
                            f"and digits); found {subjects}. Import one subject at a time, or pass --subject.")
    subject = subjects[0]
    trials = [t for _, _, t in named]
    repeated = sorted({t for t in trials if trials.count(t) > 1})
    if repeated:
        raise GaitDataError(f"trial id(s) {repeated} come from more than one file; expected one file per trial.")
    target = args.out / subject
    if target.exists():
        raise GaitDataError(f"{target}: already exists; expected a new subject folder. Remove it or choose "
                            "another --out.")
    sides = {"belt1": "left", "belt2": "right"} if args.left_belt == 1 else {"belt1": "right", "belt2": "left"}
    made_out = not args.out.exists()
    args.out.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=f".{subject}.", dir=args.out))   # hidden: not a subject folder
    scratch.chmod(0o777 & ~_umask())
    work = scratch / subject
    try:
        (work / "treadmill").mkdir(parents=True)
        entries, grfs = [], []
        for path, _, trial in named:
            grf = fukuchi.read_fukuchi_grf(path)
            direction = fukuchi.check_walking_direction(grf, rate_hz=args.rate_hz, walking_sign=sign)
            side = fukuchi.side_check(grf, left_belt=args.left_belt, walking_sign=sign)
            if side:
                warnings.warn(side, GaitDataWarning, stacklevel=1)
            rel = f"treadmill/{trial}.csv.gz"
            table = fukuchi.to_treadmill_table(grf, rate_hz=args.rate_hz, walking_sign=sign)
            table.to_csv(work / rel, index=False, float_format="%.10g",
                         compression={"method": "gzip", "mtime": 0})
            grfs.append(read_treadmill_csv(work / rel, rate_hz=args.rate_hz))
            print(f"{path}: trial {trial}, {len(table)} samples at {args.rate_hz:g} Hz, walking towards "
                  f"{args.walking_axis.upper()} in {direction['towards_plus_x' if sign == 1 else 'towards_minus_x']} "
                  f"of {direction['stances']} stances")
            entries.append({"id": trial, "study": args.study, "conditions": _conditions(args.condition, trial),
                            "files": {"treadmill": rel}, "rate_hz": {"treadmill": float(args.rate_hz)},
                            "belt_sides": dict(sides), "notes": f"from {path.name} ({_CITATION.split('.')[0]})"})
        notes = [f"Imported by `gaitstats import fukuchi` from {', '.join(p.name for p in args.files)}. {_CITATION}.",
                 f"Time = (sample - 1) / {args.rate_hz:g} Hz; belt frame x = {args.walking_axis.upper()} of the "
                 "files (checked: braking then propulsion in each stance), z = Y (up), y = z x x; moments about "
                 "the origin of the files' CoP coordinates.",
                 f"Belt {args.left_belt} declared left (--left-belt)."]
        if args.mass_kg is None:
            mass = round(fukuchi.body_mass_kg(grfs), 2)
            notes.append(f"mass_kg estimated as the mean total vertical force / g over the {len(grfs)} trial(s), "
                         "offsets removed (no mass given).")
            print(f"{subject}: mass_kg not given; estimated {mass:g} kg (mean total vertical force / g)")
        else:
            mass = float(args.mass_kg)
        meta = {"format": "gaitstats-raw/1", "id": subject, "simulated": False, "sex": args.sex,
                "age_years": args.age_years, "height_m": float(args.height_m), "mass_kg": mass,
                "group": "able-bodied", "device_side": None, "knee_width_m": None, "notes": " ".join(notes),
                "trials": entries}
        (work / "subject.yaml").write_text(yaml.safe_dump(meta, sort_keys=False, allow_unicode=True, width=110),
                                           encoding="utf-8")
        problems = subject_problems(work)
        if problems:   # the importer's own mistake: say so rather than write a folder validate refuses
            raise GaitDataError("\n".join(line.replace(str(work), str(target)) for line in problems))
        work.rename(target)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
        if made_out and not target.exists():
            args.out.rmdir()   # made for this import, which failed: leave nothing behind
    print(f"{target}: {len(entries)} trial(s) written; check with `gaitstats validate {target}`")
    return 0
