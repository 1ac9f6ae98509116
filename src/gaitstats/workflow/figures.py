"""Render figure modules to PDF, PNG and the CSV of the data behind each.

Used by the job functions ``analyse_study`` (a study's figures, drawn in the study's job from
the tables it has just written) and ``render_figures`` (the figures drawn from the published
coefficients) of :mod:`gaitstats.workflow.entrypoints`.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Mapping

import pandas as pd

from gaitstats.figures import save_figure
from gaitstats.workflow.products import write_table

__all__ = ["render_figure", "render_figures", "render_spm_figures"]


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


def render_figures(names) -> list[str]:
    """Draw the figures of :data:`gaitstats.figures.catalog.FIGURES` named ``names``, in that order.

    Each figure reads its tables from the files :func:`~gaitstats.figures.catalog.figure_inputs`
    names (so a figure drawn in its study's job is drawn from exactly the bytes a separate
    job would read) and writes the three files of :func:`~gaitstats.figures.catalog.figure_files`.

    Returns
    -------
    list of str
        The files written, PDF, PNG and CSV of each figure.
    """
    from gaitstats.figures import catalog

    specs = {spec.name: spec for spec in catalog.FIGURES}
    written = []
    for name in names:
        spec, files = specs[name], catalog.figure_files(specs[name])
        render_figure(spec.module, catalog.figure_inputs(spec), pdf_path=files["pdf"], png_path=files["png"],
                      data_path=files["data"])
        written += [files["pdf"], files["png"], files["data"]]
    return written


def render_spm_figures(study: str, config: Mapping) -> list[str]:
    """Draw the SPM figure of each signal of a study (:func:`gaitstats.workflow.jobs.spm_figure_files`).

    Each is drawn by :mod:`gaitstats.figures.spm_curves` from the study's SPM tables, read back
    from the files the study's job has just written.

    Returns
    -------
    list of str
        The files written, PDF, PNG and CSV of each figure.
    """
    from gaitstats.workflow import jobs

    tables = {name: f"{jobs.RESULTS}/stats/{study}/spm_{name}.csv" for name in jobs.SPM_TABLES}
    written = []
    for signal, files in jobs.spm_figure_files(study, config).items():
        render_figure("spm_curves", tables, pdf_path=files["pdf"], png_path=files["png"], data_path=files["data"],
                      params={"signal": signal})
        written += [files["pdf"], files["png"], files["data"]]
    return written
