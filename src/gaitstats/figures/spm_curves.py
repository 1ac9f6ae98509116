"""SPM figure of one signal of a study: mean ± SD curves above, the SPM trace below.

Not a figure of the dissertation (it compares curves by eye): the whole-curve test of issue
#33.  One column per group of :func:`gaitstats.stats.spm.spm_tables` (the study's subjects, or
one subject and side, per ``by`` condition); above, each condition's mean curve with a ±1 SD
band over the observations the test used; below, the omnibus SPM{t} or SPM{F} over the cycle,
its critical threshold (dashed; ± for a two-tailed t) and the supra-threshold clusters shaded,
each labelled with its p-value.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from gaitstats.errors import GaitDataError
from gaitstats.figures._curves import SIGNAL_LABELS
from gaitstats.figures._style import COLORS, figure_style, mean_sd_band, new_figure

__all__ = ["build", "figure_data"]

_COLUMNS = ("panel", "group", "series", "cycle_pct", "mean", "sd", "n", "statistic", "threshold", "test_design",
            "test_method", "cluster", "start_pct", "end_pct", "p")


def figure_data(inputs, *, signal: str) -> pd.DataFrame:
    """The rows of one signal from the study's SPM tables, one long table.

    Parameters
    ----------
    inputs : dict of pandas.DataFrame
        ``means``, ``curves``, ``clusters`` and ``tests`` (``results/stats/<study>/spm_*.csv``).
    signal : str
        The signal to draw.

    Returns
    -------
    pandas.DataFrame
        ``panel`` ``mean`` rows (a condition's mean and SD per node), ``spm`` rows (the omnibus
        statistic and threshold per node) and ``cluster`` rows (start, end, p).
    """
    if not inputs or any(k not in inputs for k in ("means", "curves", "clusters", "tests")):
        raise GaitDataError(f"SPM figure of {signal}: needs the means, curves, clusters and tests tables.")
    means = inputs["means"][inputs["means"]["signal"] == signal]
    if means.empty:
        raise GaitDataError(f"SPM figure: no {signal!r} rows in the SPM tables (was it tested? see spm_tests.csv).")
    curves = inputs["curves"]
    curves = curves[(curves["signal"] == signal) & (curves["test"] == "omnibus")]
    clusters = inputs["clusters"]
    clusters = clusters[(clusters["signal"] == signal) & (clusters["test"] == "omnibus")]
    tests = inputs["tests"]
    tests = tests[(tests["signal"] == signal) & (tests["test"] == "omnibus")].set_index("group")
    rows = [pd.DataFrame({"panel": "mean", "group": means["group"], "series": means["condition"].astype(str),
                          "cycle_pct": means["cycle_pct"], "mean": means["mean"], "sd": means["sd"], "n": means["n"]}),
            pd.DataFrame({"panel": "spm", "group": curves["group"], "series": curves["statistic"],
                          "cycle_pct": curves["cycle_pct"], "statistic": curves["value"],
                          "threshold": curves["threshold"]}),
            pd.DataFrame({"panel": "cluster", "group": clusters["group"], "series": clusters["statistic"],
                          "cluster": clusters["cluster"], "start_pct": clusters["start_pct"],
                          "end_pct": clusters["end_pct"], "p": clusters["p"]})]
    out = pd.concat([r for r in rows if not r.empty], ignore_index=True).reindex(columns=list(_COLUMNS))
    out["test_design"] = out["group"].map(tests["design"])
    out["test_method"] = out["group"].map(tests["method"])
    out.insert(0, "signal", signal)
    return out


def _p_text(p: float) -> str:
    return "p < 0.001" if p < 0.001 else f"p = {p:.3f}"


def build(data: pd.DataFrame):
    """Draw the figure: one column per group, mean ± SD above, the SPM trace below."""
    signal = str(data["signal"].iloc[0])
    groups = list(dict.fromkeys(data["group"]))
    fig, axes = new_figure(2, len(groups), width_in=max(3.2, 2.6 * len(groups)), height_in=4.2, sharex=True,
                           gridspec_kw={"height_ratios": [3, 2]})
    with figure_style():
        for j, group in enumerate(groups):
            top, bottom = axes[0][j], axes[1][j]
            rows = data[data["group"] == group]
            mean_rows = rows[rows["panel"] == "mean"]
            for i, (series, r) in enumerate(mean_rows.groupby("series", sort=False)):
                mean_sd_band(top, r["cycle_pct"].to_numpy(), r["mean"].to_numpy(), r["sd"].to_numpy(),
                             color=COLORS[i % len(COLORS)], label=f"{series} (n = {int(r['n'].iloc[0])})")
            top.set_title(group)
            top.legend(frameon=False, loc="best")
            if j == 0:
                top.set_ylabel(SIGNAL_LABELS.get(signal, signal))
            spm_rows = rows[rows["panel"] == "spm"]
            if spm_rows.empty:
                bottom.text(0.5, 0.5, "not tested", ha="center", va="center", transform=bottom.transAxes)
                continue
            x, z = spm_rows["cycle_pct"].to_numpy(), spm_rows["statistic"].to_numpy()
            u, stat = float(spm_rows["threshold"].iloc[0]), str(spm_rows["series"].iloc[0])
            bottom.plot(x, z, color="k")
            bottom.axhline(u, color="#D55E00", linestyle="--", linewidth=0.8)
            if stat == "t":
                bottom.axhline(-u, color="#D55E00", linestyle="--", linewidth=0.8)
                bottom.axhline(0.0, color="0.6", linewidth=0.5)
            for _, c in rows[rows["panel"] == "cluster"].iterrows():
                inside = (x >= c["start_pct"]) & (x <= c["end_pct"])
                edge = np.where(z[inside] >= 0, u, -u) if stat == "t" else u
                bottom.fill_between(x[inside], edge, z[inside], color="0.5", alpha=0.5, linewidth=0)
                peak = z[inside][np.argmax(np.abs(z[inside]))] if inside.any() else u
                bottom.annotate(_p_text(float(c["p"])), ((c["start_pct"] + c["end_pct"]) / 2, peak), fontsize=6,
                                ha="center", va="bottom" if peak >= 0 else "top")
            method = rows["test_method"].dropna()
            design = rows["test_design"].dropna()
            bottom.set_title(f"{design.iloc[0].replace('_', ' ') if len(design) else ''}, "
                             f"{method.iloc[0] if len(method) else ''}", fontsize=7)
            bottom.set_xlabel("Gait cycle [%]")
            bottom.set_xlim(0, 100)
            if j == 0:
                bottom.set_ylabel(f"SPM{{{stat}}}")
    return fig
