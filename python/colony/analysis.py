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
    return tuple(cols)


def _diameter(d):
    try:
        return float(d)
    except (TypeError, ValueError):
        raise ValueError(f"diameter: expected a positive number, got {d!r}") from None


def defects(rods, diameter):
    """The ±1/2 defects of one frame: a DataFrame with x, y, charge, heading_x, heading_y (NaN for −1/2) and
    candidates (grid points in the defect's cluster). The same numbers as ``colony analyze defects rods.csv
    --diameter D``."""
    diameter = _diameter(diameter)
    return pd.DataFrame(_colony.defects(_columns(rods), diameter))


class Order:
    """Orientational order of one frame: ``table`` (DataFrame r, g_N, cos2, pairs per bin of r) and the frame's
    ``S``, ``director`` (radians) and ``correlation_length`` (NaN if none within r_max)."""

    def __init__(self, d):
        self.S, self.director, self.correlation_length = d.pop("S"), d.pop("director"), d.pop("correlation_length")
        self.table = pd.DataFrame(d)

    def __repr__(self):
        return f"Order(S={self.S:.3f}, correlation_length={self.correlation_length:.3f}, bins={len(self.table)})"


def order(rods, diameter):
    """g_N(r) = ⟨P2(cos Δθ)⟩ and ⟨cos 2Δθ⟩ over rod pairs at distance r, the global nematic order S and the
    correlation length: the numbers of ``colony analyze order``."""
    diameter = _diameter(diameter)
    return Order(_colony.order(_columns(rods), diameter))


def tau(run, frames="all"):
    """τ̄(t), the mean phylogenetic distance of each cell to its neighbours, per frame of a run (a `colony.Run` or
    its directory): a DataFrame with frame, time, n_cells, n_defined, tau_mean, tau_sd, r_cut — the numbers of
    ``colony analyze tau RUN``. `frames` as the command line's --frames (``"all"``, ``"-1"``, ``"::5"``)."""
    import os

    path = run.path if hasattr(run, "path") else os.fspath(run)
    return pd.DataFrame(_colony.tau_time(path, str(frames)))


class Fields:
    """Coarse-grained fields of one frame on a grid: attributes ``Qxx``, ``Qxy``, ``S``, ``angle`` (the director),
    ``vx``, ``vy``, ``vorticity``, ``density``, ``mask``, ``speed`` and the raw sums, each a (ny, nx) array whose
    row j, column i sits at ``origin + (i, j)·spacing``; ``x`` and ``y`` give the grid's coordinates."""

    def __init__(self, d):
        self.origin, self.spacing, self.sigma = d.pop("origin"), d.pop("spacing"), d.pop("sigma")
        self.names = list(d)
        for k, v in d.items():
            setattr(self, k, v)
        ny, nx = self.S.shape
        self.x = self.origin[0] + self.spacing * np.arange(nx)
        self.y = self.origin[1] + self.spacing * np.arange(ny)

    def __repr__(self):
        return f"Fields({self.S.shape[1]} × {self.S.shape[0]} points, spacing {self.spacing:g}, σ = {self.sigma:g})"


def fields(rods, diameter, spacing=None):
    """Q, S, the director, velocity and vorticity coarse-grained with the seed's kernel (σ = 2 d0) on a grid of
    `spacing` × d0 (default 1): the numbers of ``colony analyze fields``. Velocities come from the columns vx, vy
    when `rods` has them (a frame of a run does), else zero."""
    diameter = _diameter(diameter)
    v = {}
    for k in ("vx", "vy"):
        try:
            v[k] = np.ascontiguousarray(np.asarray(rods[k], dtype=np.float64)).ravel()
        except (KeyError, IndexError):
            pass
    return Fields(_colony.fields(_columns(rods), diameter, v.get("vx"), v.get("vy"),
                                 None if spacing is None else float(spacing)))


def mixing(rods, diameter):
    """Heterozygosity of a frame whose rods carry two labels — an ``allele`` column of 0/1, or a ``strain`` column
    with exactly two strains (the first is 0): a dict with H0 = C_BY/A_B (the interface length between the two per
    area of allele 0, 1/length), H0_pairs (the share of touching pairs with different labels), C_BY, A_B, A_Y,
    touching_pairs, different_pairs — the numbers of ``colony analyze mixing`` of a table with an allele column."""
    diameter = _diameter(diameter)
    if "allele" in rods:
        labels = np.asarray(rods["allele"])
    elif "strain" in rods:
        s = pd.Categorical(rods["strain"])
        if len(s.categories) != 2:
            raise ValueError(f"strain: mixing needs exactly two strains, got {len(s.categories)} ({list(s.categories)})")
        labels = s.codes
    else:
        raise ValueError("rods: mixing needs an 'allele' column (0/1) or a 'strain' column with two strains")
    try:
        labels = np.ascontiguousarray(labels, dtype=np.int64).ravel()
    except (TypeError, ValueError):
        raise ValueError("allele: expected integers 0 or 1") from None
    return _colony.mixing(_columns(rods), labels, diameter)
