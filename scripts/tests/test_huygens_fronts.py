"""scripts/huygens_fronts.py's CSV of the colonies' fronts (what docs/genetics/huygens/fronts.csv holds, from which
huygens-table.py prints GENETICS.md's Huygens tables) and scripts/plot-huygens.py's binned mean. Run by
crates/cli/tests/analysis_scripts.rs (pytest)."""
import importlib.util
import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(HERE, ".."))
import huygens_fronts  # noqa: E402
from test_range_expansion import write_colony  # noqa: E402

spec = importlib.util.spec_from_file_location("plot_huygens", os.path.join(HERE, "..", "plot-huygens.py"))
plot_huygens = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot_huygens)


def test_the_fronts_csv_reads_back_every_number_and_so_every_measure(tmp_path):
    for kind, seed, tan in [("sector", 1, 0.4), ("sector", 2, 0.2), ("pure-wild", 1, 0.0)]:
        run = tmp_path / f"a10-{kind}-s{seed}"
        run.mkdir()
        write_colony(run / "trajectory.gsd", tan, strains=kind == "sector")
        (run / "run.json").write_text('{"status": "complete"}')
    (tmp_path / "a10-sector-s3").mkdir()
    (tmp_path / "a10-sector-s3" / "run.json").write_text('{"status": "running"}')
    fronts = huygens_fronts.fronts_from_runs(str(tmp_path), ["10"])
    # the running colony (seed 3) is left out
    assert sorted(fronts) == [("10", "pure-wild", 1), ("10", "sector", 1), ("10", "sector", 2)]
    path = tmp_path / "fronts.csv"
    huygens_fronts.write_fronts(path, fronts)
    back = huygens_fronts.read_fronts(path)
    assert sorted(back) == sorted(fronts)
    for k, rows in fronts.items():
        assert np.array_equal(rows, back[k], equal_nan=True), k
        a, b = (huygens_fronts.range_expansion.measure_rows(r, (8.0, 16.0), 10.0) for r in (rows, back[k]))
        assert a.keys() == b.keys() and all(a[x] == b[x] or (math.isnan(a[x]) and math.isnan(b[x])) for x in a), k
    (tmp_path / "other.csv").write_text("a,b\n1,2\n")
    with pytest.raises(SystemExit, match="expected the columns"):
        huygens_fronts.read_fronts(tmp_path / "other.csv")


def test_the_binned_mean_averages_each_curve_in_a_bin_first():
    # curve 1 has two points in bin 0 (mean 2) and one in bin 1; curve 2 one point in bin 0
    curves = [(np.array([0.01, 0.02, 0.07]), np.array([1.0, 3.0, 5.0])), (np.array([0.03]), np.array([4.0]))]
    m = plot_huygens.binned_mean(curves, 0.05)
    assert m[:, 0] == pytest.approx([0.025, 0.075])
    assert m[:, 1] == pytest.approx([3.0, 5.0])
    assert m[0, 2] == pytest.approx(np.std([2.0, 4.0], ddof=1) / math.sqrt(2)) and m[1, 2] == 0.0
    # bin 1 is reached by one curve of two: below a share of 0.8, left out
    assert plot_huygens.binned_mean(curves, 0.05, min_share=0.8)[:, 0] == pytest.approx([0.025])
