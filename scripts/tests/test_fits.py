"""scripts/fits.py's broken-stick fit on data drawn from a known broken stick, and against an exhaustive
least-squares search done here independently."""
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fits import broken_stick  # noqa: E402

A = np.repeat([2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.5, 15.0], 10)


def test_an_exact_broken_stick_comes_back_with_a_tight_interval():
    y = 19.0 + 1.2 * np.minimum(A, 6.5)
    astar, (c, s), (lo, hi) = broken_stick(A, y + 1e-9 * np.sin(np.arange(len(A))))
    assert astar == pytest.approx(6.5, abs=0.051)
    assert c == pytest.approx(19.0, abs=1e-3) and s == pytest.approx(1.2, abs=1e-3)
    assert lo - 1e-9 <= 6.5 <= hi + 1e-9 and hi - lo < 0.2


def test_with_noise_the_interval_covers_the_true_onset_and_shrinks_with_less_noise():
    rng = np.random.default_rng(7)
    widths = []
    for sd in [0.3, 0.1]:
        y = 19.0 + 1.2 * np.minimum(A, 5.5) + rng.normal(0, sd, len(A))
        astar, _, (lo, hi) = broken_stick(A, y)
        assert lo <= 5.5 <= hi, (sd, astar, lo, hi)
        widths.append(hi - lo)
    assert widths[1] < widths[0]


def test_the_onset_is_the_least_squares_one():
    rng = np.random.default_rng(3)
    y = 20.0 + 0.9 * np.minimum(A, 7.0) + rng.normal(0, 0.2, len(A))
    astar, _, _ = broken_stick(A, y)
    grid = 3.0 + 0.05 * np.arange(241)
    sse = []
    for g in grid:
        x = np.minimum(A, g)
        # the two-parameter least squares by its normal equations
        xm, ym = x.mean(), y.mean()
        sxx = ((x - xm) ** 2).sum()
        s = ((x - xm) * (y - ym)).sum() / sxx if sxx > 0 else 0.0
        sse.append(((y - ym - s * (x - xm)) ** 2).sum())
    assert astar == pytest.approx(grid[int(np.argmin(sse))], abs=1e-9)
