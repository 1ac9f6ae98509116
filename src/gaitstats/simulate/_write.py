"""Deterministic writers for simulated files: gzip CSV, YAML and JSON with stable bytes."""

from __future__ import annotations

import gzip
import io
import json
from pathlib import Path

import numpy as np
import yaml

__all__ = ["write_csv_gz", "write_json", "write_yaml"]


def write_csv_gz(path: Path, columns: dict, *, formats: dict) -> None:
    """Write columns to ``path`` as gzip CSV whose bytes depend only on the values.

    Parameters
    ----------
    path : Path
        Output file (``.csv.gz``); parent folders are created.
    columns : dict of str to ndarray, each shape (n_rows,)
        Column name to values, in output order.
    formats : dict of str to str
        printf-style format per column (e.g. ``'%.4f'``); missing columns use ``'%.6g'``.

    Notes
    -----
    The gzip header carries no file name and mtime 0, so two runs give identical bytes.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    n = len(next(iter(columns.values())))
    fmt = ",".join(formats.get(name, "%.6g") for name in names)
    buf = io.StringIO()
    buf.write(",".join(names) + "\n")
    table = np.column_stack([np.asarray(columns[name], dtype=float) for name in names])
    np.savetxt(buf, table, fmt=fmt.split(","), delimiter=",")
    text = buf.getvalue()
    if len(text.splitlines()) != n + 1:  # pragma: no cover - guards np.savetxt behaviour
        raise RuntimeError(f"{path}: wrote a wrong number of rows")
    raw = io.BytesIO()
    with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0, compresslevel=9) as gz:
        gz.write(text.encode("ascii"))
    path.write_bytes(raw.getvalue())


def write_yaml(path: Path, data, *, header: str = "") -> None:
    """Write ``data`` as YAML with keys in insertion order and a fixed layout.

    Parameters
    ----------
    path : Path
        Output file; parent folders are created.
    data : dict
        Plain Python data (str, int, float, bool, None, list, dict).
    header : str
        Comment lines written first (each line gets ``# ``).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    body = yaml.safe_dump(data, sort_keys=False, default_flow_style=False, allow_unicode=True, width=100)
    path.write_text(lines + body, encoding="utf-8", newline="\n")


def write_json(path: Path, data) -> None:
    """Write ``data`` as indented JSON (keys in insertion order), ending in a newline.

    Parameters
    ----------
    path : Path
        Output file; parent folders are created.
    data : dict
        JSON-serialisable data; NumPy scalars and arrays are converted.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_plain(data), indent=1) + "\n", encoding="utf-8", newline="\n")


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, float):
        return float(f"{value:.10g}")
    return value
