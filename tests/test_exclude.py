"""Excluding a trial in subject.yaml (issue #15): not read, not analysed, listed with its reason."""

import yaml
from conftest import TINY, copy_workflow, run_snakemake

from gaitstats.manifest import load_subject


def _exclude(folder, trial_id, reason):
    path = folder / "subject.yaml"
    data = yaml.safe_load(path.read_text())
    for trial in data["trials"]:
        if trial["id"] == trial_id:
            trial["exclude"] = reason
    path.write_text(yaml.safe_dump(data, sort_keys=False))


def test_an_excluded_trial_is_kept_apart_with_its_reason(tmp_path):
    work = copy_workflow(tmp_path / "w", TINY)
    _exclude(work / "raw" / "AMP01", "disc_01", "socket refitted mid-trial")
    subject = load_subject(work / "raw", "AMP01")
    assert [t.id for t in subject.trials] == ["cont_01"]
    assert [(t.id, t.exclude) for t in subject.excluded] == [("disc_01", "socket refitted mid-trial")]


def test_the_workflow_plans_nothing_for_an_excluded_trial_and_lists_it(tmp_path):
    work = copy_workflow(tmp_path / "w", TINY)
    _exclude(work / "raw" / "AMP01", "disc_01", "socket refitted mid-trial")
    planned = run_snakemake(work, "--summary").stdout     # every file the run would make
    assert "results/report/excluded.csv" in planned
    assert "results/cycles/AMP01/cont_01.csv.gz" in planned
    assert "disc_01" not in planned


def test_excluded_cycles_are_left_out_of_the_analysis_and_keep_their_reason():
    import pandas as pd

    from gaitstats.metrics.gait import analysed_cycles
    from gaitstats.workflow.steps import _mark_excluded_cycles

    table = pd.DataFrame({"side": "right", "cycle": range(6), "outlier": [False] * 6, "stance_pct": [60.0] * 6,
                          "excluded": ""})
    report = {"excluded_cycles": [[2, "heel marker lost", None], [9, "typo", None]], "warnings": [],
              "sides": ["right"]}
    marked = _mark_excluded_cycles(table, report, "S1/t1")
    assert marked.loc[marked["cycle"] == 2, "excluded"].item() == "heel marker lost"
    assert (marked.loc[marked["cycle"] != 2, "excluded"] == "").all()
    assert report["warnings"] == ["S1/t1: exclude_cycles names cycle(s) [9], which the trial does not have "
                                  "(cycles 0..5); ignored."]
    chosen = analysed_cycles(marked, first=0, count=4)
    assert list(chosen["cycle"]) == [0, 1, 3, 4]      # the next usable cycle takes its place
