"""colony from Python: open a run and get its frames, lineage and parameters as numpy/pandas; find the defects of
any table of rods. Install: ``python -m pip install ./python`` (builds the Rust extension with maturin).

    import colony
    run = colony.run("runs/x", max_cells=2000, aspect_ratio=5)   # the engine in-process; returns colony.open(out)
    run = colony.open("runs/default")
    len(run), run.times, run.params["aspect_ratio"]
    df = run.frame(-1)            # DataFrame: x, y, theta, length, id, parent_id, generation, growth_rate, vx, vy, omega
    colony.analysis.defects(df, run.diameter)

The OVITO helpers are in ``colony.ovito``."""

import builtins
import json
import os

import numpy as np
import pandas as pd

from . import analysis  # noqa: F401  (colony.analysis)
from . import _colony
from ._colony import Trajectory

__all__ = ["open", "run", "resume", "extend", "Run", "analysis"]


class Run:
    """A `colony run` directory: trajectory.gsd, lineage.csv and run.json, read on demand."""

    def __init__(self, path):
        self.path = os.fspath(path)
        gsd = os.path.join(self.path, "trajectory.gsd")
        if not os.path.isfile(gsd):
            raise ValueError(f"{self.path}: not a colony run directory (no trajectory.gsd)")
        self._trajectory = Trajectory(gsd)
        self._lineage = None
        self._params = None

    def __len__(self):
        return len(self._trajectory)

    def __repr__(self):
        return f"colony.Run({self.path!r}, frames={len(self)})"

    @property
    def times(self):
        """The time of every frame (l0/g), a numpy array."""
        return np.asarray(self._trajectory.times())

    def frame(self, i):
        """Frame i (negative counts from the end) as a DataFrame, one row per rod (with a ``strain`` column of
        the strain names, categorical, in a run with a strain table); its time, step and diameter are in
        ``df.attrs``."""
        cols = self._trajectory.frame(int(i))
        attrs = {k: cols.pop(k) for k in ("time", "step", "diameter")}
        names = cols.pop("strain_names", None)
        df = pd.DataFrame(cols)
        if names is not None:
            # a run with a strain table: the strain as a categorical of the table's names
            df["strain"] = pd.Categorical.from_codes(df["strain"], categories=names)
        df.attrs.update(attrs)
        return df

    @property
    def diameter(self):
        """The rod diameter d0 (l0)."""
        return self._trajectory.frame(0)["diameter"]

    @property
    def lineage(self):
        """lineage.csv as a DataFrame (one row per cell that ever lived)."""
        if self._lineage is None:
            self._lineage = pd.read_csv(os.path.join(self.path, "lineage.csv"))
        return self._lineage

    @property
    def info(self):
        """run.json as a dict (status, stop reason, steps, wall time, the parameters)."""
        with builtins.open(os.path.join(self.path, "run.json")) as f:
            return json.load(f)

    @property
    def params(self):
        """The run's parameters (run.json's "params"), a dict."""
        if self._params is None:
            self._params = self.info["params"]
        return self._params


def open(path):  # noqa: A001  (colony.open, as gsd.hoomd.open)
    """Open a `colony run` directory."""
    return Run(path)


def _jsonable(v):
    """numpy scalars and arrays as the JSON numbers and lists the parameter table takes."""
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, os.PathLike):
        return os.fspath(v)
    raise ValueError(f"parameter value {v!r}: expected a number, string, bool, list or dict")


class _progress:
    """The engine's progress callback for `progress` (see `run`), as a context that closes the bar."""

    def __init__(self, progress, total, out):
        self.bar, self.callback, self.own = None, None, not callable(progress)
        if callable(progress):
            self.callback = progress
        elif progress:
            try:
                from tqdm.auto import tqdm

                try:
                    total = int(total)
                except (TypeError, ValueError):
                    total = None  # a bad max_cells: the engine's ValueError names it
                bar = self.bar = tqdm(total=total, unit="cells", desc=f"colony → {os.fspath(out)}")

                def callback(cells, max_cells, time, max_time):
                    bar.total = max_cells
                    bar.n = min(cells, max_cells)
                    bar.set_postfix_str(f"t = {time:.2f}", refresh=False)
                    bar.refresh()
            except ImportError:

                def callback(cells, max_cells, time, max_time):
                    print(f"\rcolony: {cells} / {max_cells} cells, t = {time:.2f}", end="", flush=True)
            self.callback = callback

    def __enter__(self):
        return self.callback

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.close()
        elif self.callback is not None and self.own:
            print()
        return False


def resume(out, progress=True):
    """Continue the run in `out` from its last checkpoint, as ``colony run --resume out`` does (bit for bit the
    uninterrupted run; a complete run is left as it is), and return ``colony.open(out)``. A directory without a
    run, or a checkpoint that is damaged or another run's, raises ValueError. `progress` as in `run`."""
    with _progress(progress, 0, out) as callback:
        _colony.resume(os.fspath(out), callback)
    return Run(out)


def extend(out, max_cells=None, max_time=None, progress=True):
    """Grow the run in `out` on from its last state to new limits, as ``colony run --extend out --max-cells N``
    does (docs/OUTPUT.md, "Extending a run": the frames written stay, run.json records the extension), and return
    ``colony.open(out)``. At least one of `max_cells`, `max_time` is given, beyond where the run stands; a refused
    extension raises ValueError naming the limit, and leaves `out` as it was. `progress` as in `run`."""
    for name, v, kind in (("max_cells", max_cells, int), ("max_time", max_time, float)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float, np.number))
                              or (kind is int and int(v) != v)):
            raise ValueError(f"{name} = {v!r}: expected {'an integer' if kind is int else 'a number'}")
    if max_cells is not None and max_cells < 1:
        raise ValueError(f"max_cells = {max_cells!r}: expected an integer ≥ 1")
    cells = None if max_cells is None else int(max_cells)
    with _progress(progress, cells or 0, out) as callback:
        _colony.extend(os.fspath(out), cells, None if max_time is None else float(max_time), callback)
    return Run(out)


def run(out="runs/default", force=False, progress=True, **params):
    """Grow a colony into the directory `out` in this process and return ``colony.open(out)``.

    The keyword parameters are those of ``colony run`` (``colony run --help``: the same names with underscores,
    units and defaults, e.g. ``aspect_ratio=5, max_cells=2000, seed=3, integrator="explicit"``), validated the
    same way: a bad value raises ValueError naming the field, before anything is written. `out` must be empty
    or new unless ``force=True``. `progress`: a progress bar (tqdm, in a terminal or in Jupyter; a line of text
    without tqdm), False for none, or a callable f(cells, max_cells, time, max_time). The files are those of
    ``colony run``, byte for byte; a run interrupted here is continued by ``colony run --resume out``."""
    try:
        text = json.dumps(params, default=_jsonable)
    except (TypeError, ValueError) as e:
        raise ValueError(str(e)) from None
    with _progress(progress, params.get("max_cells", 25000), out) as callback:
        _colony.run(os.fspath(out), text, bool(force), callback)
    return Run(out)
