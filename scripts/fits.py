"""Model fits the study scripts share (scripts/reproduction-claims.py). Tested in scripts/tests/test_fits.py."""
import numpy as np


def broken_stick(a, y, lo=3.0, hi=15.0, step=0.05):
    """Least-squares fit of y = c + s·min(a, a*) with the onset a* on a grid lo, lo + step, … ≤ hi (profiled: for
    each a* the linear fit of c and s). Returns (a*, (c, s), the 95 % profile interval of a* as (min, max) of the
    grid points with ΔSSE/σ² ≤ 3.84, σ² = SSE/(n − 3) at the best a*)."""
    a, y = np.asarray(a, float), np.asarray(y, float)
    grid = np.arange(lo, hi + 1e-9, step)

    def fit(astar):
        X = np.column_stack([np.ones_like(a), np.minimum(a, astar)])
        coef, *_ = np.linalg.lstsq(X, y, rcond=None)
        return float(((X @ coef - y) ** 2).sum()), coef

    fits = [fit(g) for g in grid]
    k = min(range(len(grid)), key=lambda i: fits[i][0])
    sse, coef = fits[k]
    s2 = sse / (len(y) - 3)
    ok = [g for g, (e, _) in zip(grid, fits) if (e - sse) / s2 <= 3.84]
    return grid[k], coef, (min(ok), max(ok))
