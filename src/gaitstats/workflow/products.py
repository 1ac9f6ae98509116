"""Writing result tables: deterministic bytes, so two runs give identical files."""

from __future__ import annotations

import gzip
import io
import json
import math
from pathlib import Path
from typing import Any

import pandas as pd

__all__ = ["read_product", "read_table", "write_json", "write_product", "write_table"]

_FLOAT_FORMAT = "%.10g"


def write_table(table: pd.DataFrame, path: Path) -> None:
    """Write a table as CSV (or gzip-compressed CSV for ``.csv.gz``) with fixed float formatting.

    Gzip output carries no time stamp or file name, so identical tables give identical bytes.
    """
    path = Path(path)
    text = table.to_csv(index=False, float_format=_FLOAT_FORMAT, lineterminator="\n")
    data = text.encode("utf-8")
    if path.name.endswith(".gz"):
        buffer = io.BytesIO()
        # level 1: intermediate tables are written and read once per job; speed matters more than size
        with gzip.GzipFile(filename="", mode="wb", fileobj=buffer, mtime=0, compresslevel=1) as gz:
            gz.write(data)
        data = buffer.getvalue()
    path.write_bytes(data)


def read_table(path: Path) -> pd.DataFrame:
    """Read a table written by :func:`write_table` or :func:`write_product` (CSV or Parquet)."""
    if str(path).endswith(".parquet"):
        return pd.read_parquet(path)
    return pd.read_csv(path)


def write_parquet(table: pd.DataFrame, path: Path) -> None:
    """Write a signal table as Parquet (zstd), without the index; same table, same bytes."""
    table.to_parquet(path, index=False, compression="zstd")


def write_product(product: Any, path: Path) -> None:
    """Write one product of a job by the file's extension: JSON, Parquet or CSV (``.csv.gz`` gzipped)."""
    name = str(path)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if name.endswith(".json"):
        write_json(product, path)
    elif name.endswith(".parquet"):
        write_parquet(product, path)
    elif name.endswith((".csv", ".csv.gz")):
        write_table(product, path)
    else:
        raise ValueError(f"{path}: no writer for this extension (expected .json, .parquet, .csv or .csv.gz).")


def read_product(path: Path) -> Any:
    """Read a file written by :func:`write_product`."""
    if str(path).endswith(".json"):
        return json.loads(Path(path).read_text(encoding="utf-8"))
    return read_table(path)


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    return value


def write_json(data: Any, path: Path) -> None:
    """Write strict JSON (NaN becomes null), sorted keys, 2-space indent, trailing newline."""
    Path(path).write_text(json.dumps(_plain(data), indent=2, sort_keys=True, allow_nan=False) + "\n", encoding="utf-8")
