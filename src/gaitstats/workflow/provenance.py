"""A methods paragraph and a provenance record, generated from the settings actually used.

The report (``snakemake --report``) shows both, so what it says about filters,
thresholds, cycles, Lyapunov and statistics is what the run did, not a copy of a text.
"""

from __future__ import annotations

import hashlib
import json
import platform
from importlib import metadata
from pathlib import Path
from typing import Iterable, Mapping

__all__ = ["config_hash", "excluded_table", "file_checksums", "file_sha256", "methods_text", "provenance", "software_versions",
           "with_outputs"]

_PACKAGES = ("gaitstats", "numpy", "pandas", "pyarrow", "scipy", "statsmodels", "nolds", "ezc3d", "matplotlib", "snakemake", "spm1d")


def software_versions() -> dict[str, str]:
    """Versions of Python and of the packages the results depend on."""
    versions = {"python": platform.python_version()}
    for name in _PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def config_hash(config: Mapping) -> str:
    """SHA-256 of the config as canonical JSON (key order does not matter)."""
    return hashlib.sha256(json.dumps(config, sort_keys=True, default=str).encode()).hexdigest()


_SHA256: dict[tuple[str, int, int], str] = {}


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes (hashed once per process while its size and mtime stay the same)."""
    stat = Path(path).stat()
    key = (str(path), stat.st_size, stat.st_mtime_ns)
    if key not in _SHA256:
        h = hashlib.sha256()
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        _SHA256[key] = h.hexdigest()
    return _SHA256[key]


def provenance(config: Mapping, inputs: Iterable[Path], *, root: Path | None = None,
               outputs: Iterable[Path] = ()) -> dict:
    """Version, config hash, software, the checksum of every input file (and of the outputs listed).

    Parameters
    ----------
    config : mapping
        The run's config (hashed).
    inputs : iterable of path
        Raw files the results come from.
    root : Path, optional
        Paths are recorded relative to it.
    outputs : iterable of path
        Result files to checksum too (a results folder's provenance lists its own files).
    """
    versions = software_versions()
    record = {"gaitstats_version": versions["gaitstats"], "config_sha256": config_hash(config),
              "software": versions, "inputs_sha256": file_checksums(inputs, root=root)}
    return with_outputs(record, outputs, root=root)


def file_checksums(paths: Iterable[Path], *, root: Path | None = None) -> dict[str, str]:
    """SHA-256 of each file, keyed by its path (relative to ``root`` when under it), sorted."""
    root = Path(root) if root is not None else None
    files = {}
    for path in sorted(Path(p) for p in paths):
        key = str(path.relative_to(root)) if root is not None and path.is_relative_to(root) else str(path)
        files[key] = file_sha256(path)
    return files


def with_outputs(record: Mapping, outputs: Iterable[Path], *, root: Path | None = None) -> dict:
    """A copy of a provenance record that also lists the checksums of ``outputs`` (none: unchanged)."""
    record = dict(record)
    outputs = list(outputs)
    if outputs:
        record["outputs_sha256"] = file_checksums(outputs, root=root)
    return record


def methods_text(config: Mapping) -> str:
    """Describe the processing in the words of the settings in ``config``."""
    from gaitstats.stats import methods_paragraph

    f, ev, cyc, ly = config["filter"], config["events"], config["cycles"], config["lyapunov"]

    def lp(kind):
        return f"{f[kind]['cutoff_hz']:g} Hz (order {f[kind]['order']})"

    studies = []
    for s in config["studies"].values():
        c = s["cycles"]
        count = c["count"]
        which = f"{count} consecutive usable cycles from cycle {c['first']}" if count else "all usable cycles"
        studies.append(f"{s['title']}: {which}")
    return "\n\n".join([
        "Signals were low-pass filtered with zero-lag Butterworth filters (second-order sections applied "
        "forwards and backwards, so the phase lag cancels, the effective order doubles and the gain at the "
        f"stated cut-off is 0.5): joint angles and velocities at {lp('kinematics')}, joint moments at "
        f"{lp('kinetics')}, ground reaction forces at {lp('grf')} and brace strap forces at "
        f"{lp('brace_force')}. Joint power was computed as moment times angular velocity, positive when "
        "the joint generates energy.",
        "Heel strike was taken at the onset of load on the belt under the foot (or from the prosthesis heel "
        "sensor when no force data were recorded) and toe-off when that belt's vertical force fell below "
        f"{100 * ev['toe_off_fraction_of_body_weight']:g} % of body weight, ignoring contacts shorter "
        f"than {ev['min_contact_s']:g} s and swings shorter than {ev['min_swing_s']:g} s. "
        "The controller log was put on the motion-capture clock with its recorded sync pulse when there was "
        "one, otherwise by matching its heel-strike detections to the load onsets of the belts; the belt whose "
        "onsets matched was taken as the prosthetic side.",
        f"Gait cycles ran from heel strike to the next heel strike of the prosthetic foot (both feet of a "
        f"subject without a device) and were resampled to {cyc['n_points']} points (0-100 %) by linear "
        f"interpolation; a cycle whose duration lay more than {cyc['outlier_max_robust_z']:g} robust standard "
        f"deviations from the median, or whose toe-off fell outside {cyc['stance_pct_band'][0]:g}-"
        f"{cyc['stance_pct_band'][1]:g} % of the cycle, was flagged and not analysed; kinetics and ground "
        "reaction forces were used only from cycles whose stance was one clean strike of that foot alone on a "
        "force plate. " + "; ".join(studies) + ".",
        "The rate of convergence to the limit cycle was estimated from the toe-off states (ankle angle and "
        "angular velocity) of the analysed cycles: the first and second halves were treated as two "
        "trajectories, each axis was "
        + ("scaled by the standard deviation of its continuous signal over the analysed cycles"
           if ly["scale"] == "sd" else "left in rad and rad/s")
        + ", and the exponent is the least-squares slope of the log distance between paired toe-off points "
        "against cycle number (per gait cycle), with its standard error and 95 % confidence interval.",
        methods_paragraph(config["stats"]),
        *_spm_methods(config),
    ])


def _spm_methods(config: Mapping) -> list[str]:
    """The SPM paragraph when config ``spm`` tests any study (none otherwise: the text is as before)."""
    scfg = config["spm"]
    if not scfg["enabled"] or not scfg["studies"]:
        return []
    from gaitstats.stats.spm import SpmSettings, methods_paragraph as spm_paragraph

    settings = SpmSettings(alpha=config["stats"]["alpha"], min_subjects=scfg["min_subjects"],
                           nonparametric=scfg["nonparametric"], min_sample=scfg["min_sample"],
                           iterations=scfg["iterations"], seed=scfg["seed"])
    return [spm_paragraph(settings, [config["studies"][s]["title"] for s in scfg["studies"]])]


def excluded_table(rows):
    """The trials ``subject.yaml`` excludes: ``subject, trial, study, reason`` (no rows when none is).

    >>> excluded_table([{"subject": "S1", "trial": "t2", "study": "slopes", "reason": "marker dropout"}]).shape
    (1, 4)
    """
    import pandas as pd

    return pd.DataFrame(list(rows), columns=["subject", "trial", "study", "reason"])
