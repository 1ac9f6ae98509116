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

__all__ = ["config_hash", "file_checksums", "file_sha256", "methods_text", "provenance", "software_versions",
           "with_outputs"]

_PACKAGES = ("gaitstats", "numpy", "pandas", "pyarrow", "scipy", "statsmodels", "nolds", "ezc3d", "matplotlib", "snakemake")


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


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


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

    f = config.get("filter", {})
    ev = config.get("events", {})
    cyc = config.get("cycles", {})
    ly = config.get("lyapunov", {})

    def lp(kind, default):
        spec = f.get(kind, {})
        return f"{spec.get('cutoff_hz', default):g} Hz (order {spec.get('order', 2)})"

    studies = []
    for name, s in config.get("studies", {}).items():
        c = s.get("cycles") or {}
        count = c.get("count")
        which = f"{count} consecutive usable cycles from cycle {c.get('first', 0)}" if count else "all usable cycles"
        studies.append(f"{s['title']}: {which}")
    return "\n\n".join([
        "Signals were low-pass filtered with zero-lag Butterworth filters (second-order sections applied "
        "forwards and backwards, so the phase lag cancels, the effective order doubles and the gain at the "
        f"stated cut-off is 0.5): joint angles and velocities at {lp('kinematics', 20)}, joint moments at "
        f"{lp('kinetics', 20)}, ground reaction forces at {lp('grf', 20)} and brace strap forces at "
        f"{lp('brace_force', 10)}. Joint power was computed as moment times angular velocity, positive when "
        "the joint generates energy.",
        "Heel strike was taken at the onset of load on the belt under the foot (or from the prosthesis heel "
        "sensor when no force data were recorded) and toe-off when that belt's vertical force fell below "
        f"{100 * ev.get('toe_off_fraction_of_body_weight', 0.1):g} % of body weight, ignoring contacts shorter "
        f"than {ev.get('min_contact_s', 0.2):g} s and swings shorter than {ev.get('min_swing_s', 0.1):g} s. "
        "The controller log was put on the motion-capture clock with its recorded sync pulse when there was "
        "one, otherwise by matching its heel-strike detections to the load onsets of the belts; the belt whose "
        "onsets matched was taken as the prosthetic side.",
        f"Gait cycles ran from heel strike to the next heel strike of the prosthetic foot and were resampled "
        f"to {cyc.get('n_points', 101)} points (0-100 %) by linear interpolation; a cycle whose duration lay "
        f"more than {cyc.get('outlier_max_robust_z', 3.5):g} robust standard deviations from the median was "
        "flagged and not analysed. " + "; ".join(studies) + ".",
        "The rate of convergence to the limit cycle was estimated from the toe-off states (ankle angle and "
        "angular velocity) of the analysed cycles: the first and second halves were treated as two "
        "trajectories, each axis was "
        + ("scaled by the standard deviation of its continuous signal over the analysed cycles"
           if ly.get("scale", "sd") == "sd" else "left in rad and rad/s")
        + ", and the exponent is the least-squares slope of the log distance between paired toe-off points "
        "against cycle number (per gait cycle), with its standard error and 95 % confidence interval.",
        methods_paragraph(config.get("stats", {})),
    ])
