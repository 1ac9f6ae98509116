"""The impedance job: results/impedance/ for the configured reference (issue #20, orchestration only).

:func:`impedance_outputs` names every file the job writes (the rule in
``workflow/rules/impedance.smk`` declares the same), :func:`derive_impedance` calls the fits of
:mod:`gaitstats.impedance.reference` and labels their results, :func:`write_impedance` writes the
tables and draws the figures from them.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Mapping

import pandas as pd

from gaitstats.impedance import reference as ref
from gaitstats.impedance.family import weight_value
from gaitstats.workflow.figures import render_figure
from gaitstats.workflow.products import write_table

__all__ = ["FIGURE_MODULES", "TABLES", "derive_impedance", "impedance_outputs", "reference_file", "write_impedance"]

FOLDER = "results/impedance"
#: Tables of the job (name -> what).
TABLES = {
    "continuous_fits": "continuous fit per condition and joint (table A.2 form, per kg), iterations, error",
    "discrete_fits": "discrete fits of the table 3.1 sets to one condition (table A.1 form, per kg)",
    "family_weights": "PCA weights of K and D per condition and their weight functions (table 4.2 form)",
    "family_basis": "PCA basis functions of K and D over normalised stance (table A.3 form, per kg)",
    "torque_fits": "data and fitted torque per sample (fig. A.1)",
    "continuous_bands": "per condition and stance sample: K, D, theta_ref with bootstrap bands, widths, "
                        "'not determined' flags and the bound each sits on",
    "continuous_identifiability": "per condition: condition number, least-resolved direction, active constraints, "
                                  "band widths and undetermined shares",
}
#: Figure modules drawn from the tables (gaitstats.figures.<module>).
FIGURE_MODULES = ("ankle_impedance_by_set_rederived", "continuous_parameter_functions_rederived",
                  "slope_basis_and_weights_rederived", "impedance_fit_torque")
_JOINTS = ("ankle", "knee")


def _figure_name(module: str) -> str:
    import importlib

    return importlib.import_module(f"gaitstats.figures.{module}").NAME


def impedance_outputs(config: Mapping) -> dict[str, str]:
    """Every file the impedance job writes, by name; empty when ``impedance.reference`` is null."""
    if config["impedance"]["reference"] is None:
        return {}
    out = {name: f"{FOLDER}/{name}.csv" for name in TABLES}
    for module in FIGURE_MODULES:
        stem = f"{FOLDER}/{_figure_name(module)}"
        out |= {f"{module}.pdf": f"{stem}.pdf", f"{module}.png": f"{stem}.png", f"{module}.data": f"{stem}.csv"}
    return out


def reference_file(config: Mapping) -> list[str]:
    """The reference table the job reads (the bundled file's path for a bundled name); [] when off."""
    name = config["impedance"]["reference"]
    if name is None:
        return []
    if name in ref.BUNDLED:
        return [str(resources.files("gaitstats").joinpath(ref.BUNDLED[name][0]))]
    return [str(name)]


def _label(name: str) -> str:
    return name if name in ref.BUNDLED else Path(name).stem


def derive_impedance(config: Mapping) -> dict[str, pd.DataFrame]:
    """Fit the configured reference: continuous fits and family of both joints, discrete sets of one condition.

    Returns
    -------
    dict of str to DataFrame
        The tables of :data:`TABLES`.
    """
    import numpy as np

    cfg = config["impedance"]
    table = ref.read_reference(cfg["reference"])
    label = _label(cfg["reference"])
    fit_cfg, unc = cfg["fit"], cfg["uncertainty"]
    bounds_Nm = {"K_Nm_per_rad": fit_cfg["K_bounds_Nm_per_rad"], "D_Nms_per_rad": fit_cfg["D_bounds_Nms_per_rad"]}
    options = {"end_constraints": fit_cfg["end_constraints"], "slope_c_rad": fit_cfg["slope_c_rad"]}
    if fit_cfg["smoothness"] != "none":
        options["smoothness"] = float(fit_cfg["smoothness"])
    rng = np.random.default_rng(unc["seed"])
    fits, weights, basis, torques, bands, ident = [], [], [], [], [], []
    for joint in _JOINTS:
        common = {"mass_kg": cfg["mass_kg"], "theta_ref_deg": cfg["theta_ref_bounds_deg"][joint],
                  "bounds_Nm": bounds_Nm, "fit_options": options, "label": label}
        fit_table, family, results = ref.family_map(table, joint, n_components=cfg["components"],
                                                    weight_form=cfg["weight_form"], **common)
        fits.append(fit_table)
        band_table, summary = ref.condition_uncertainty(table, joint, results, rng=rng, resamples=unc["resamples"],
                                                        level=unc["level"], fraction=unc["undetermined_fraction"],
                                                        **common)
        summary.insert(4, "smoothness", str(fit_cfg["smoothness"]))
        summary.insert(5, "end_constraints", bool(fit_cfg["end_constraints"]))
        bands.append(band_table)
        ident.append(summary)
        for param, w, e, coeffs in (("K", family.weights_K, family.explained_K, family.weight_coeffs_K),
                                    ("D", family.weights_D, family.explained_D, family.weight_coeffs_D)):
            for j in range(w.shape[1]):
                fitted = weight_value(coeffs[j], family.conditions, form=family.weight_forms[j])
                weights.append(pd.DataFrame({
                    "reference": label, "joint": joint, "parameter": param, "component": j + 1,
                    "variance_explained": e[j], "condition": fit_table["condition"],
                    "condition_value": family.conditions, "weight": w[:, j], "weight_function": fitted,
                    "weight_form": family.weight_forms[j],
                    "weight_coeffs": " ".join(f"{c:.8g}" for c in coeffs[j])}))
                values = (family.basis_K if param == "K" else family.basis_D)[j]
                basis.append(pd.DataFrame({"reference": label, "joint": joint, "parameter": param, "component": j + 1,
                                           "stance_u": family.u_grid, "value_per_kg": values}))
        for condition, fit in zip(fit_table["condition"], results):
            torques.append(_torques(label, joint, condition, "continuous", "", fit))
    condition = cfg["discrete_condition"]
    if condition is None:
        names = ref.conditions(table)
        condition = names[(len(names) - 1) // 2]
    discrete, sets = ref.discrete_set_fits(table, condition, "ankle", sets=cfg["discrete_sets"], label=label)
    for name, fit in sets.items():
        torques.append(_torques(label, "ankle", condition, "discrete", name, fit))
    return {"continuous_fits": pd.concat(fits, ignore_index=True), "discrete_fits": discrete,
            "family_weights": pd.concat(weights, ignore_index=True), "family_basis": pd.concat(basis, ignore_index=True),
            "torque_fits": pd.concat(torques, ignore_index=True),
            "continuous_bands": pd.concat(bands, ignore_index=True),
            "continuous_identifiability": pd.concat(ident, ignore_index=True)}


def _torques(label, joint, condition, scheme, set_name, fit) -> pd.DataFrame:
    return pd.DataFrame({"reference": label, "joint": joint, "condition": condition, "scheme": scheme, "set": set_name,
                         "cycle_pct": 100.0 * fit.phase, "torque_data_Nm_per_kg": fit.torque_data_Nm,
                         "torque_fit_Nm_per_kg": fit.torque_fit_Nm})


def write_impedance(config: Mapping, outputs: Mapping[str, str]) -> list[str]:
    """Write the tables of :func:`derive_impedance` and the figures drawn from them; return the paths written."""
    tables = derive_impedance(config)
    for path in outputs.values():
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    for name, table in tables.items():
        write_table(table, Path(outputs[name]))
    inputs = {name: outputs[name] for name in TABLES}
    for module in FIGURE_MODULES:
        render_figure(module, inputs, pdf_path=outputs[f"{module}.pdf"], png_path=outputs[f"{module}.png"],
                      data_path=outputs[f"{module}.data"], params={"mass_kg": config["impedance"]["mass_kg"]})
    return list(outputs.values())
