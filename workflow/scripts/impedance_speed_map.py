"""Write results/impedance/: continuous fits and the speed map of K and D of the Schwartz 2008 groups (children).

Run directly (``.venv/bin/python workflow/scripts/impedance_speed_map.py REFERENCE_DIR OUT_DIR``) or from
Snakemake; it only reads the three tables, calls gaitstats.impedance.reference and writes the results.
"""

import sys
from pathlib import Path

import pandas as pd

from gaitstats.impedance.reference import speed_map


def main(reference_dir, out_dir):
    ref, out = Path(reference_dir), Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tables = [pd.read_csv(ref / f"schwartz2008_{name}.csv") for name in ("curves", "cycle_events", "group_descriptives")]
    fits, weights = [], []
    for joint in ("ankle", "knee"):
        table, family, _ = speed_map(*tables, joint)
        fits.append(table)
        for param, w, e in (("K", family.weights_K, family.explained_K), ("D", family.weights_D, family.explained_D)):
            for j in range(w.shape[1]):
                weights.append(pd.DataFrame({"joint": joint, "parameter": param, "component": j + 1,
                                             "variance_explained": e[j], "dimensionless_speed": family.conditions,
                                             "weight": w[:, j]}))
        basis = pd.DataFrame({"stance_u": family.u_grid, **{f"K_comp{j + 1}": b for j, b in enumerate(family.basis_K)},
                              **{f"D_comp{j + 1}": b for j, b in enumerate(family.basis_D)}})
        basis.to_csv(out / f"basis_{joint}.csv", index=False, float_format="%.8g")
    pd.concat(fits).to_csv(out / "fits_schwartz2008_children.csv", index=False, float_format="%.8g")
    pd.concat(weights).to_csv(out / "speed_map_schwartz2008_children.csv", index=False, float_format="%.8g")
    _figure(pd.concat(weights), out / "speed_map_schwartz2008_children.pdf")


def _figure(weights, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True)
    for ax, ((joint, param), part) in zip(axes.ravel(), weights.groupby(["joint", "parameter"])):
        for comp, sub in part.groupby("component"):
            ax.plot(sub["dimensionless_speed"], sub["weight"], "o-",
                    label=f"comp {comp} ({100 * sub['variance_explained'].iloc[0]:.1f} %)")
        ax.set_title(f"{joint} {param} weights (children, Schwartz 2008)")
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("Dimensionless speed [-]")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


if __name__ == "__main__":
    if "snakemake" in globals():
        main(snakemake.params.reference_dir, Path(snakemake.output[0]).parent)  # noqa: F821
    else:
        main(*sys.argv[1:3])
