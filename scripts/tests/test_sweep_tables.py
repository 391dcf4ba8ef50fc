"""scripts/sweep_tables.py against independent implementations: the standard error of the mean against
scipy.stats.sem, the Wilson score interval against scipy.stats.binomtest(...).proportion_ci(method="wilson"),
Fisher's exact test against scipy.stats.fisher_exact; the mutant at the front by expansion on a hand-made
strain_front.csv."""
import math
import os
import sys

import numpy as np
import pytest
from scipy import stats

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from sweep_tables import at_front_by_expansion, fisher_exact, last_at_front, mean_se, wilson  # noqa: E402


@pytest.mark.parametrize("x", [[1.0, 2.0], [0.62, 0.77, 1.03, 0.5, 0.9], list(np.random.default_rng(3).normal(2, 1, 30))])
def test_mean_and_standard_error(x):
    m, se = mean_se(x)
    assert m == pytest.approx(np.mean(x), rel=1e-12)
    assert se == pytest.approx(stats.sem(x), rel=1e-12)


def test_one_value_has_no_error():
    m, se = mean_se([4.0])
    assert m == 4.0 and math.isnan(se)


@pytest.mark.parametrize("k, n", [(0, 30), (27, 30), (30, 30), (1, 2), (13, 40)])
def test_wilson_interval(k, n):
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    lo, hi = wilson(k, n, z=stats.norm.ppf(0.975))
    assert lo == pytest.approx(ci.low, abs=1e-12)
    assert hi == pytest.approx(ci.high, abs=1e-12)


@pytest.mark.parametrize("k1, n1, k2, n2", [(27, 30, 60, 60), (30, 30, 27, 30), (3, 3, 1, 2), (12, 30, 20, 30),
                                            (0, 30, 0, 30), (5, 7, 2, 9), (15, 30, 15, 30)])
def test_fisher_exact(k1, n1, k2, n2):
    _, p = stats.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]], alternative="two-sided")
    assert fisher_exact(k1, n1, k2, n2) == pytest.approx(p, rel=1e-9)


def test_at_front_by_expansion():
    # the mutant is at the front until the edge passes 1.5·R0 (R0 = 10 at the first frame of ≥ 1,000 cells), gone from
    # 1.6·R0 on; the colony ends at 2.2·R0
    radius = [4.0, 10.0, 12.0, 15.0, 16.0, 20.0, 22.0]
    mutant = [0, 1, 2, 3, 0, 0, 0]
    cells = [100, 1000, 1500, 2300, 2600, 4000, 4800]
    front = [{"n_cells": str(n), "edge_radius": str(r), "front_mutant": str(m)} for n, r, m in zip(cells, radius, mutant)]
    r0, at = at_front_by_expansion(front, "mutant", 1000, [1.0, 1.2, 1.5, 1.55, 2.0, 2.5])
    assert r0 == 10.0
    assert at == [True, True, True, False, False, None]


def test_last_at_front():
    # R0 = 10 as above; the mutant leaves the front at 1.5·R0, is back at 1.6·R0 and gone from 2.0·R0, so it was last
    # there at 1.6·R0 though absent at 1.5·R0; the colony ends at 2.2·R0. A frame before the assignment with the
    # label set must not count, and a strain never at the front gives None
    radius = [4.0, 10.0, 12.0, 15.0, 16.0, 20.0, 22.0]
    mutant = [0, 1, 2, 0, 3, 0, 0]
    cells = [100, 1000, 1500, 2300, 2600, 4000, 4800]
    front = [{"n_cells": str(n), "edge_radius": str(r), "front_mutant": str(m), "front_other": str(int(n == 100))}
             for n, r, m in zip(cells, radius, mutant)]
    assert at_front_by_expansion(front, "mutant", 1000, [1.5])[1] == [False]
    assert last_at_front(front, "mutant", 1000) == (1.6, 2.2)
    assert last_at_front(front, "other", 1000) == (None, 2.2)
