"""Tests for gaitstats.signals.gaps: runs of missing samples."""

import numpy as np

from gaitstats.signals.gaps import nan_runs


def test_nan_runs_give_first_index_and_length_of_each_run_in_order():
    assert nan_runs(np.array([np.nan, 1.0, np.nan, np.nan])) == [(0, 1), (2, 2)]


def test_nan_runs_of_a_complete_an_empty_and_an_all_missing_signal():
    assert nan_runs(np.array([0.0, 1.0])) == []
    assert nan_runs(np.array([])) == []
    assert nan_runs(np.full(3, np.nan)) == [(0, 3)]
