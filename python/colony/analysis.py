"""Measures on any table of rods, with the command line's defaults (`colony analyze ...`), numpy in, pandas out.

``rods`` is a DataFrame or a dict of arrays with columns x, y, theta, length (lengths tip to tip, caps included)."""

import numpy as np
import pandas as pd

from . import _colony


def _columns(rods):
    try:
        cols = [np.ascontiguousarray(np.asarray(rods[k], dtype=np.float64)).ravel() for k in ("x", "y", "theta", "length")]
    except KeyError as e:
        raise ValueError(f"rods: missing column {e.args[0]!r} (expected x, y, theta, length)") from None
    except (TypeError, ValueError) as e:
        raise ValueError(f"rods: columns x, y, theta, length must be numbers ({e})") from None
    return cols


def defects(rods, diameter):
    """The ±1/2 defects of one frame: a DataFrame with x, y, charge, heading_x, heading_y (NaN for −1/2) and
    candidates (grid points in the defect's cluster). The same numbers as ``colony analyze defects rods.csv
    --diameter D``."""
    try:
        diameter = float(diameter)
    except (TypeError, ValueError):
        raise ValueError(f"diameter: expected a positive number, got {diameter!r}") from None
    return pd.DataFrame(_colony.defects(*_columns(rods), diameter))
