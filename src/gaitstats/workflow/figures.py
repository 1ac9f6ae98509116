"""Render one figure module to PDF, PNG and the CSV of the data behind it.

Used by ``workflow/scripts/render_figures.py``; kept here so the script holds no logic.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Mapping

import pandas as pd

from gaitstats.figures._style import save_figure
from gaitstats.workflow.products import write_table

__all__ = ["render_figure"]


def render_figure(module: str, inputs: Mapping[str, str | Path], *, pdf_path: Path, png_path: Path,
                  data_path: Path, params: Mapping | None = None) -> None:
    """Build figure ``gaitstats.figures.<module>`` from tables and save it.

    Parameters
    ----------
    module : str
        Module name under :mod:`gaitstats.figures`.
    inputs : mapping of str to path
        Named CSV tables the figure's ``figure_data`` takes (empty for figures made
        from the published coefficients).
    pdf_path, png_path, data_path : Path
        Outputs: vector PDF, 200-dpi PNG, and the tidy data behind the plot (CSV).
    params : mapping, optional
        Keyword arguments for ``figure_data``.
    """
    mod = importlib.import_module(f"gaitstats.figures.{module}")
    tables = {name: pd.read_csv(path) for name, path in inputs.items()}
    data = mod.figure_data(tables or None, **dict(params or {}))
    fig = mod.build(data)
    save_figure(fig, Path(pdf_path), Path(png_path))
    write_table(data, Path(data_path))
