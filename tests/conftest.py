"""Shared fixtures: a copy of the workflow on the tiny simulated dataset, run once per session."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "raw"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
NOT_COMPARED = ("logs", "benchmarks")   # under results/: they hold times, hosts and job ids


def load_script(path: Path, name: str):
    """Import a script of the repository (a corpus or data generator) by its path, as module ``name``."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(name, module)   # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def copy_workflow(dest: Path, raw: Path = TINY) -> Path:
    """What a user's clone holds: Snakefile, workflow/, profiles/, config/, schemas, and `raw` as raw/.

    The config asks for all usable cycles of the continuous-vs-discrete trials, since the
    tiny trials hold 12 cycles, not the thesis's 30.
    """
    dest.mkdir(parents=True, exist_ok=True)
    ignore = shutil.ignore_patterns("__pycache__", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    shutil.copytree(ROOT / "workflow", dest / "workflow", symlinks=True, ignore=ignore)
    shutil.copytree(ROOT / "profiles", dest / "profiles", ignore=ignore)
    shutil.copytree(ROOT / "src" / "gaitstats" / "schemas", dest / "src" / "gaitstats" / "schemas")
    shutil.copytree(raw, dest / "raw", ignore=ignore)
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    config["studies"]["continuous_vs_discrete"]["cycles"] = {"first": 0, "count": None}
    config["impedance"]["uncertainty"]["resamples"] = 4   # the bands' files and figure, not their statistics (#35)
    (dest / "config").mkdir()
    (dest / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    return dest


#: Two damages to BR01's brace logs (file stem, text, replacement): a renamed column, a bad number on line 3.
BRACE_DAMAGE = (("brace_sa", "strap_top_N", "strap_tip_N"), ("brace_ppc", "0.0111,", "0.0111x,"))


def damage_brace_logs(subject_folder: Path) -> None:
    """Apply :data:`BRACE_DAMAGE` to the gzipped brace logs of a copy of tests/data/raw/BR01."""
    import gzip

    for name, old, new in BRACE_DAMAGE:
        path = subject_folder / "brace" / f"{name}.csv.gz"
        text = gzip.decompress(path.read_bytes()).decode()
        path.write_bytes(gzip.compress(text.replace(old, new, 1).encode()))


def run_snakemake(workdir: Path, *args: str, check: bool = True, env: dict | None = None,
                  timeout_s: float = 900) -> subprocess.CompletedProcess:
    """Run snakemake in ``workdir``; on failure show the end of its output."""
    env = dict(os.environ if env is None else env, MPLBACKEND="Agg")
    proc = subprocess.run(["timeout", "-k", "30", str(int(timeout_s)), str(SNAKEMAKE), *args], cwd=workdir,
                          env=env, capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} exited {proc.returncode}:\n"
                             f"{proc.stdout[-3000:]}\n{proc.stderr[-6000:]}")
    return proc


def result_files(results: Path) -> dict[str, bytes]:
    """Every file under results/ but logs and benchmarks, by relative path."""
    return {
        path.relative_to(results).as_posix(): path.read_bytes()
        for path in sorted(results.rglob("*"))
        if path.is_file() and path.relative_to(results).parts[0] not in NOT_COMPARED
    }


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """The whole workflow, run once with --cores 2 on a copy of tests/data/raw.

    Returns the work folder and the checksums of its raw/ before the run.
    """
    import hashlib

    if not TINY.is_dir():
        pytest.skip("tests/data/raw is missing (regenerate with gaitstats simulate --preset tiny)")
    work = copy_workflow(tmp_path_factory.mktemp("tiny_run"))
    before = {p.relative_to(work / "raw").as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
              for p in sorted((work / "raw").rglob("*")) if p.is_file()}
    run_snakemake(work, "--cores", "2")
    return work, before


#: Simulated raw folders and their ground truth (tiny test set and the bundled demo).
SIMULATED = [(ROOT / "tests" / "data" / "raw", ROOT / "tests" / "data" / "truth_tiny"),
             (ROOT / "raw", ROOT / "tests" / "data" / "truth")]


def simulated_c3d_trials():
    """pytest params (subject folder, manifest entry, truth) of every simulated trial with C3D + controller log."""
    import json

    out = []
    for raw, truth_dir in SIMULATED:
        for path in sorted(truth_dir.glob("*/*.json")) if truth_dir.is_dir() else ():
            truth = json.loads(path.read_text())
            manifest = raw / truth.get("subject", "") / "subject.yaml"
            if not manifest.exists():
                continue
            entry = next((t for t in yaml.safe_load(manifest.read_text())["trials"] if t["id"] == truth["trial"]),
                         None)
            if entry and {"c3d", "controller_log"} <= set(entry["files"]):
                out.append(pytest.param(manifest.parent, entry, truth, id=f"{raw.parent.name}-{path.stem}"))
    return out or [pytest.param(None, None, None, marks=pytest.mark.skip(reason="no simulated C3D trials"))]
