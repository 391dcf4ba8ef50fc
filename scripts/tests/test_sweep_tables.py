"""scripts/sweep_tables.py against independent implementations: the standard error of the mean against
scipy.stats.sem, the Wilson score interval against scipy.stats.binomtest(...).proportion_ci(method="wilson")."""
import math
import os
import sys

import numpy as np
import pytest
from scipy import stats

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from sweep_tables import mean_se, wilson  # noqa: E402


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
