"""scripts/sweep_tables.py against independent implementations: the standard error of the mean against
scipy.stats.sem, the Wilson score interval against scipy.stats.binomtest(...).proportion_ci(method="wilson"),
Fisher's exact test against scipy.stats.fisher_exact."""
import math
import os
import sys

import numpy as np
import pytest
from scipy import stats

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from sweep_tables import fisher_exact, mean_se, wilson  # noqa: E402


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
