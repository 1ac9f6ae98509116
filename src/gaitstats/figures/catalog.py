"""The thesis figures the workflow draws: file name, module, study and the tables each is made from.

One place for what used to be spread over the rules: from this list, ``workflow/rules/studies.smk``
declares a study's figures as outputs of the study's job
(:func:`gaitstats.workflow.entrypoints.analyse_study` draws them after the study's tables) and
``workflow/rules/figures.smk`` makes one job for the figures drawn from the published coefficients
(:func:`gaitstats.workflow.entrypoints.render_figures`); both draw
with :func:`gaitstats.workflow.figures.render_figures`.  Each figure keeps its own module, PDF,
200-dpi PNG and data CSV.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

__all__ = ["COEFFICIENTS", "FIGURES", "FigureSpec", "figure_files", "figure_inputs", "figure_sets"]

#: Set name of the figures drawn from the published coefficients only (no study data).
COEFFICIENTS = "coefficient"


@dataclass(frozen=True)
class FigureSpec:
    """One thesis figure.

    Attributes
    ----------
    name : str
        File stem under ``results/figures/`` (``fig<chapter>_<n>_<what>``).
    module : str
        Module under :mod:`gaitstats.figures` with ``figure_data`` and ``build``.
    study : str or None
        The study whose tables it shows; None for the coefficient figures.
    inputs : mapping of str to str
        Input name -> path template with ``{study}``.
    chapter : str
        Report subcategory.
    """

    name: str
    module: str
    study: str | None
    chapter: str
    inputs: Mapping[str, str] = field(default_factory=dict)


_CURVES = {"curves": "results/curves/{study}.csv", "metrics": "results/metrics/{study}.csv"}

FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec("fig3_1_ankle_impedance_by_set", "ankle_impedance_by_set", None, "Chapter 3"),
    FigureSpec("fig3_3_ankle_curves_by_set", "ankle_curves_by_set", "reference_angle_sets", "Chapter 3", _CURVES),
    FigureSpec("fig3_5_continuous_parameter_functions", "continuous_parameter_functions", None, "Chapter 3"),
    FigureSpec("fig3_7_discrete_vs_continuous_curves", "discrete_vs_continuous_curves", "continuous_vs_discrete",
               "Chapter 3", _CURVES),
    FigureSpec("fig3_8_normalized_peaks_by_scheme", "normalized_peaks_by_scheme", "continuous_vs_discrete",
               "Chapter 3", {"metrics": "results/metrics/{study}.csv"}),
    FigureSpec("fig3_9_ankle_phase_portrait", "ankle_phase_portrait", "continuous_vs_discrete", "Chapter 3",
               {"portrait": "results/portrait/{study}.csv", "lyapunov": "results/lyapunov/{study}.csv"}),
    FigureSpec("fig4_2_slope_basis_and_weights", "slope_basis_and_weights", None, "Chapter 4"),
    FigureSpec("fig4_5_level_walking_speeds", "level_walking_speeds", "slopes", "Chapter 4", _CURVES),
    FigureSpec("fig4_6_amputee_slopes", "amputee_slopes", "slopes", "Chapter 4", _CURVES),
    FigureSpec("fig4_7_able_bodied_slopes", "able_bodied_slopes", "slopes", "Chapter 4", _CURVES),
    FigureSpec("fig4_8_peak_push_off_power_by_slope", "peak_push_off_power_by_slope", "slopes", "Chapter 4",
               {"metrics": "results/metrics/{study}.csv"}),
    FigureSpec("fig5_8_brace_forces_and_migration", "brace_forces_and_migration", "brace", "Chapter 5",
               {"metrics": "results/metrics/{study}.csv",
                **{f"posthoc_{m}": f"results/stats/{{study}}/{m}.posthoc.csv"
                   for m in ("migration_norm", "force_top_norm", "force_bottom_norm")}}),
    FigureSpec("figA_2_joint_parameters_across_slopes", "joint_parameters_across_slopes", None, "Appendix"),
)


def figure_sets(studies) -> dict[str, list[FigureSpec]]:
    """Figures by job: one set per study present in ``studies``, and the coefficient figures."""
    sets: dict[str, list[FigureSpec]] = {}
    for spec in FIGURES:
        if spec.study is None or spec.study in studies:
            sets.setdefault(spec.study or COEFFICIENTS, []).append(spec)
    return sets


def figure_inputs(spec: FigureSpec) -> dict[str, str]:
    """Input name -> path of one figure."""
    return {name: template.format(study=spec.study) for name, template in spec.inputs.items()}


def figure_files(spec: FigureSpec) -> dict[str, str]:
    """The three files of one figure: ``pdf``, ``png`` (shown in the report) and ``data`` (its CSV)."""
    stem = f"results/figures/{spec.name}"
    return {"pdf": f"{stem}.pdf", "png": f"{stem}.png", "data": f"{stem}.csv"}
