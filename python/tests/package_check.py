"""The colony Python package against the command line and the run's own files (run by
crates/cli/tests/python_package.rs): python package_check.py RUN_DIR COLONY_BINARY WORK_DIR."""
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pandas as pd

import colony

run_dir, binary, work = sys.argv[1], sys.argv[2], sys.argv[3]
info = json.load(open(os.path.join(run_dir, "run.json")))
run = colony.open(run_dir)

# the run's frames, times and cells, as run.json and lineage.csv have them
assert len(run) == info["frames"], (len(run), info["frames"])
assert np.all(np.diff(run.times) > 0) and run.times[0] == 0.0, run.times[:5]
last = run.frame(-1)
assert len(last) == info["cells"], (len(last), info["cells"])
assert list(last.columns[:4]) == ["x", "y", "theta", "length"], list(last.columns)
alive = run.lineage[run.lineage["division_time"].isna()]["cell_id"]
assert sorted(last["id"]) == sorted(alive), "frame ids against lineage.csv"
assert last.attrs["time"] == run.times[-1] and run.params["max_cells"] == info["params"]["max_cells"]
assert run.frame(0).equals(run.frame(-len(run)))

# defects: the same numbers as `colony analyze defects rods.csv --diameter D --json`, bit for bit
csv = os.path.join(work, "rods.csv")
with open(csv, "w") as f:
    f.write("x,y,theta,length\n")
    for r in last[["x", "y", "theta", "length"]].itertuples(index=False):
        f.write(",".join(repr(float(v)) for v in r) + "\n")
cli = json.loads(subprocess.run([binary, "analyze", "defects", csv, "--diameter", repr(run.diameter), "--json", "-q"],
                                check=True, capture_output=True, text=True).stdout)
want = cli["defects"] if "defects" in cli else cli["frames"][0]["defects"]
got = colony.analysis.defects(last, run.diameter)
assert len(got) == len(want) and len(want) > 0, (len(got), len(want))
for k, w in enumerate(want):
    g = got.iloc[k]
    assert (g.x, g.y, g.charge, g.candidates) == (w["x"], w["y"], w["charge"], w["candidates"]), (k, g, w)
    h = w.get("heading")
    assert (np.isnan(g.heading_x) and h is None) or [g.heading_x, g.heading_y] == h, (k, g, h)
# order: `colony analyze order rods.csv --diameter D --json`, bit for bit
cli = json.loads(subprocess.run([binary, "analyze", "order", csv, "--diameter", repr(run.diameter), "--json", "-q"],
                                check=True, capture_output=True, text=True).stdout)
o = colony.analysis.order(last, run.diameter)
xi = np.nan if cli["correlation_length"] is None else cli["correlation_length"]
assert (o.S, o.director) == (cli["S"], cli["director"]), (o, cli["S"])
assert o.correlation_length == xi or (np.isnan(o.correlation_length) and np.isnan(xi)), (o, xi)
for col, key in (("g_N", "g_N"), ("cos2", "cos2")):
    want = [np.nan if v is None else v for v in cli[key]["value"]]
    assert np.array_equal(o.table[col].to_numpy(), np.array(want), equal_nan=True), col
assert o.table["r"].tolist() == cli["g_N"]["r"] and o.table["pairs"].tolist() == cli["g_N"]["pairs"]
# tau: `colony analyze tau RUN --json`, bit for bit, frame by frame
cli = json.loads(subprocess.run([binary, "analyze", "tau", run_dir, "--frames=::4", "--json", "-q"],
                                check=True, capture_output=True, text=True).stdout)["frames"]
t = colony.analysis.tau(run, frames="::4")
assert t["frame"].tolist() == [f["frame"] for f in cli] and len(cli) > 3
for col in ("time", "n_cells", "n_defined", "tau_mean", "tau_sd", "r_cut"):
    want = np.array([np.nan if f["summary"][col] is None else f["summary"][col] for f in cli], dtype=float)
    assert np.array_equal(t[col].to_numpy(dtype=float), want, equal_nan=True), col
assert t["tau_mean"].dropna().is_monotonic_increasing  # claim 10 of the study, on this run too
# fields: the grids `colony analyze fields rods.csv --diameter D` writes, bit for bit (velocities included)
vcsv = os.path.join(work, "rods_v.csv")
with open(vcsv, "w") as f:
    f.write("x,y,theta,length,vx,vy\n")
    for r in last[["x", "y", "theta", "length", "vx", "vy"]].itertuples(index=False):
        f.write(",".join(repr(float(v)) for v in r) + "\n")
subprocess.run([binary, "analyze", "fields", vcsv, "--diameter", repr(run.diameter), "--out", os.path.join(work, "fields"),
                "-q"], check=True, capture_output=True)
grids = [os.path.join(dp, f) for dp, _, fs in os.walk(os.path.join(work, "fields")) for f in fs if f.endswith(".npy")]
fl = colony.analysis.fields(last, run.diameter)
assert len(grids) == len(fl.names) == 14, (len(grids), fl.names)
for g in grids:
    name = os.path.basename(g)[: -len(".npy")]
    want_grid, got_grid = np.load(g), getattr(fl, name)
    assert got_grid.shape == want_grid.shape and np.array_equal(got_grid, want_grid, equal_nan=True), name
assert np.isfinite(fl.vorticity[fl.mask.astype(bool)]).all() and np.nanmax(np.abs(fl.vx)) > 0
# mixing: `colony analyze mixing rods.csv --diameter D --json` of the same rods with an allele column, bit for bit
acsv = os.path.join(work, "rods_allele.csv")
labelled = last.assign(allele=(last["x"] > last["x"].median()).astype(int))
with open(acsv, "w") as f:
    f.write("x,y,theta,length,allele\n")
    for r in labelled[["x", "y", "theta", "length", "allele"]].itertuples(index=False):
        f.write(",".join([repr(float(v)) for v in r[:4]] + [str(int(r[4]))]) + "\n")
cli = json.loads(subprocess.run([binary, "analyze", "mixing", acsv, "--diameter", repr(run.diameter), "--json", "-q"],
                                check=True, capture_output=True, text=True).stdout)
mx = colony.analysis.mixing(labelled, run.diameter)
assert mx == cli, (mx, cli)
assert 0 < mx["H0"] and mx["different_pairs"] > 0
# a dict of arrays works as a DataFrame does
same = colony.analysis.defects({k: last[k].to_numpy() for k in ("x", "y", "theta", "length")}, run.diameter)
assert same.equals(got)

# bad input is a ValueError naming what is wrong
for call, words in [
    (lambda: colony.analysis.defects({"x": [0.0]}, 0.1), ["missing column", "'y'"]),
    (lambda: colony.analysis.defects(last, 0), ["diameter"]),
    (lambda: colony.analysis.defects(last.assign(length=-1.0), 0.1), ["length", "positive"]),
    (lambda: colony.analysis.defects(last.assign(x=np.nan), 0.1), ["column x", "finite"]),
    (lambda: run.frame(len(run)), ["frame", "out of range"]),
    (lambda: colony.analysis.mixing(last, 0.1), ["allele", "strain"]),
    (lambda: colony.analysis.mixing(last.assign(allele=2), 0.1), ["allele", "0 or 1"]),
    (lambda: colony.open(work), ["not a colony run directory"]),
]:
    try:
        call()
    except ValueError as e:
        assert all(w in str(e) for w in words), (str(e), words)
    else:
        raise AssertionError(f"no ValueError for {words}")

# colony.run: the engine in-process gives the command line's files byte for byte (the Rust test ran
# `colony run --max-cells 2000 --frame-interval 0.1`)
again = colony.run(os.path.join(work, "again"), progress=False, max_cells=2000, frame_interval=0.1)
for name in ("trajectory.gsd", "lineage.csv"):
    a, b = (open(os.path.join(d, name), "rb").read() for d in (run_dir, again.path))
    assert a == b, f"colony.run's {name} differs from colony run's"
assert again.params == run.params
for kwargs, words in [
    (dict(aspect_ratio=0.5), ["aspect_ratio"]),
    (dict(max_cells="many"), ["max_cells"]),
    (dict(no_such_parameter=1), ["no_such_parameter"]),
    (dict(seed=None), ["seed", "None"]),
]:
    target = os.path.join(work, "refused")
    try:
        colony.run(target, progress=False, **kwargs)
    except ValueError as e:
        assert all(w in str(e) for w in words), (str(e), words)
    else:
        raise AssertionError(f"no ValueError for {kwargs}")
    assert not os.path.exists(target), "a refused run wrote its directory"
try:
    colony.run(again.path, progress=False, max_cells=10)
except ValueError as e:
    assert "not empty" in str(e) and "force=True" in str(e), str(e)
else:
    raise AssertionError("colony.run replaced a run without force=True")

# colony.extend: the command line's extension byte for byte; colony.resume of a complete run changes nothing
base = colony.run(os.path.join(work, "base"), progress=False, max_cells=150, seed=2)
frames_before = len(base)
cli_copy = os.path.join(work, "base-cli")
shutil.copytree(base.path, cli_copy)
subprocess.run([binary, "run", "-q", "--extend", cli_copy, "--max-cells", "400"], check=True)
ext = colony.extend(base.path, max_cells=400, progress=False)
for name in ("trajectory.gsd", "lineage.csv"):
    a, b = (open(os.path.join(d, name), "rb").read() for d in (cli_copy, ext.path))
    assert a == b, f"colony.extend's {name} differs from colony run --extend's"
assert ext.params["max_cells"] == 400 and len(ext) > frames_before and len(ext.frame(-1)) >= 400
files = {n: open(os.path.join(ext.path, n), "rb").read() for n in ("trajectory.gsd", "lineage.csv", "run.json")}
assert len(colony.resume(ext.path, progress=False)) == len(ext)
assert files == {n: open(os.path.join(ext.path, n), "rb").read() for n in files}, "resume changed a complete run"
for kwargs, words in [
    (dict(max_cells=100), ["max_cells", "already has"]),
    (dict(), ["max_cells or max_time"]),
    (dict(max_time=-1.0), ["max_time"]),
    (dict(max_cells=2.5), ["max_cells", "integer"]),
    (dict(max_cells=0), ["max_cells", "≥ 1"]),
]:
    try:
        colony.extend(ext.path, progress=False, **kwargs)
    except ValueError as e:
        assert all(w in str(e) for w in words), (str(e), words)
    else:
        raise AssertionError(f"no ValueError for extend({kwargs})")
    assert files == {n: open(os.path.join(ext.path, n), "rb").read() for n in files}, f"extend({kwargs}) wrote"
for call in (lambda: colony.resume(work, progress=False), lambda: colony.extend(work, max_cells=5, progress=False)):
    try:
        call()
    except ValueError as e:
        assert "not a colony run directory" in str(e), str(e)
    else:
        raise AssertionError("no ValueError for a directory without a run")

# strains: colony.run takes the strain table as config keys; frames carry the strain, as lineage.csv does
mixed = colony.run(os.path.join(work, "mixed"), progress=False, max_cells=300,
                   strains=[{"name": "slow"}, {"name": "fast", "growth_factor": 1.5}],
                   assign_strains={"mode": "fractions", "fractions": [0.5, 0.5]})
f = mixed.frame(-1)
assert list(f["strain"].cat.categories) == ["slow", "fast"] and "strain" not in last.columns
lin = mixed.lineage.set_index("cell_id")
assert (f["strain"].cat.codes.to_numpy() == lin.loc[f["id"], "strain"].to_numpy()).all(), "strain against lineage.csv"
assert (f["strain"] == "fast").sum() > (f["strain"] == "slow").sum(), "the faster strain outgrows the other"
mixed_h0 = colony.analysis.mixing(f, mixed.diameter)
assert mixed_h0["touching_pairs"] > 0 and 0 <= mixed_h0["H0_pairs"] <= 1

t0 = time.perf_counter()
run.frame(-1)
print(f"ok: {len(run)} frames, {len(last)} rods, {len(got)} defects; frame to DataFrame {1e3 * (time.perf_counter() - t0):.1f} ms")
