"""Tests for ``gaitstats stats`` (gaitstats/commands/stats.py)."""

from __future__ import annotations

import json
import warnings

import pandas as pd
import pytest
from numpy.testing import assert_allclose

from gaitstats import cli, stats

WIDE = {
    "P1": [1.0, 1.2, 2.1],
    "P2": [1.4, 1.3, 2.6],
    "P3": [0.9, 1.1, 1.7],
    "P4": [1.2, 1.6, 2.4],
    "P5": [1.1, 1.0, 2.0],
}
BRACES = ["SA", "PPC", "PSC"]


@pytest.fixture
def table_csv(tmp_path, monkeypatch):
    monkeypatch.setattr(warnings, "showwarning", warnings.showwarning)  # cli.main replaces it
    rows = [{"id": s, "brace": b, "migration": v} for s, vs in WIDE.items() for b, v in zip(BRACES, vs)]
    path = tmp_path / "migration.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def test_json_output_holds_the_anova_of_the_table(table_csv, capsys):
    code = cli.main(
        ["stats", str(table_csv), "--subject", "id", "--within", "brace", "--dv", "migration", "--json"]
    )
    doc = json.loads(capsys.readouterr().out)
    expected = stats.rm_anova(
        stats.prepare_repeated_measures(pd.read_csv(table_csv), subject="id", within="brace", dv="migration")
    )
    assert code == 0
    assert doc["conditions"] == BRACES and doc["subjects_used"] == list(WIDE)
    assert_allclose(doc["anova"]["f"], expected.f, rtol=1e-12)  # same computation, through JSON
    assert doc["posthoc"]["definition"] == "paired"


def test_lsd_and_alpha_options_reach_the_result(table_csv, capsys):
    args = ["stats", str(table_csv), "--subject", "id", "--within", "brace", "--dv", "migration"]
    cli.main([*args, "--lsd", "pooled", "--alpha", "0.01", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert doc["settings"] == {"alpha": 0.01, "lsd": "pooled", "correction": "none"}
    assert {row["df"] for row in doc["posthoc"]["contrasts"]} == {8}  # ANOVA error df (5 - 1)(3 - 1)


def test_text_output_lists_the_contrasts_and_the_lsd_definition(table_csv, capsys):
    code = cli.main(["stats", str(table_csv), "--subject", "id", "--within", "brace", "--dv", "migration"])
    out = capsys.readouterr().out
    assert code == 0
    assert "SA - PPC" in out and "PPC - PSC" in out
    assert stats.LSD_DEFINITIONS["paired"] in out


def test_missing_column_exits_1_naming_the_file_and_the_columns_found(table_csv, capsys):
    code = cli.main(
        ["stats", str(table_csv), "--subject", "subject", "--within", "brace", "--dv", "migration"]
    )
    err = capsys.readouterr().err
    assert code == 1
    assert f"{table_csv}: no column ['subject']" in err
    assert "found ['id', 'brace', 'migration']" in err
