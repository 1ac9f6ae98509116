"""Cross-checks of gaitstats.workflow.checks that judge one source against another (issue #34)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np

from gaitstats.config import apply_defaults
from gaitstats.workflow.checks import migration_problem, one_line_per_cause, strap_order_problem

CONFIG = apply_defaults({"studies": {"brace": {"title": "b", "within": "brace", "baseline": "Control",
                                               "conditions": {"brace": {"type": "string"}}}}})


def _log(top_N, bottom_N):
    t = np.arange(0.0, 10.0, 1 / 90)
    return SimpleNamespace(path=Path("BR01/brace/b.csv"), time_s=t, strap_top_N=np.full(t.size, top_N),
                           strap_bottom_N=np.full(t.size, bottom_N))


def _trial(tid="sa", brace="SA", **measurements):
    return SimpleNamespace(id=tid, study="brace", conditions={"brace": brace}, measurements=measurements)


def test_strap_columns_reading_each_others_fit_force_are_swapped():
    trial = _trial(brace_f0_top_N=37.3, brace_f0_bottom_N=26.6)
    message = strap_order_problem(_log(26.6, 37.3), trial, match_tolerance=0.05)
    assert "columns strap_top_N and strap_bottom_N are swapped" in message
    assert strap_order_problem(_log(37.3, 26.6), trial, match_tolerance=0.05) is None


def test_straps_with_nearly_equal_fit_forces_are_not_judged():
    trial = _trial(brace_f0_top_N=30.0, brace_f0_bottom_N=31.0)   # 3 % apart: cannot tell the straps apart
    assert strap_order_problem(_log(31.0, 30.0), trial, match_tolerance=0.05) is None


def test_migration_in_cm_beside_the_control_brace_is_named():
    control = _trial("control", "Control", migration_mm=8.3)
    subject = SimpleNamespace(trials=(control, _trial(migration_mm=1.0)))
    message = migration_problem(subject, subject.trials[1], CONFIG, source="s.yaml")
    assert "1 mm is 0.12 times the Control brace's migration (8.3 mm" in message and "in cm, not mm" in message
    assert migration_problem(subject, _trial(migration_mm=10.0), CONFIG, source="s.yaml") is None
    assert migration_problem(subject, control, CONFIG, source="s.yaml") is None   # the baseline itself


def test_one_subject_level_cause_is_reported_once_and_independent_problems_all():
    lines = ["a.csv: ratio 0.45. Likely cause: mass_kg is in pounds.", "b.csv: ratio 0.45. Likely cause: mass_kg is "
             "in pounds.", "b.csv: stuck. Likely cause: the sensor is stuck.", "c.csv: stuck. Likely cause: the sensor "
             "is stuck."]
    assert one_line_per_cause(lines) == [lines[0], lines[2], lines[3]]
