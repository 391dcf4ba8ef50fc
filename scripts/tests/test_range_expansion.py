"""scripts/range-expansion.py's `measure` on synthetic colonies whose front and sector are known exactly: a disk of
cells on a square grid whose radius grows at a known speed, with a mutant sector whose share of the angle follows a
known log spiral share = s0 + (tan θ/π)·ln(R/R0). Run by crates/cli/tests/analysis_scripts.rs (pytest)."""
import importlib.util
import math
import os

import gsd.hoomd
import numpy as np
import pytest

HERE = os.path.dirname(__file__)
spec = importlib.util.spec_from_file_location("range_expansion", os.path.join(HERE, "..", "range-expansion.py"))
range_expansion = importlib.util.module_from_spec(spec)
spec.loader.exec_module(range_expansion)

R0, SPEED, SPACING = 6.0, 0.6, 0.15


def disk(radius):
    """Centres on a square grid of SPACING inside the disk, shifted off the origin so no centre is on a bin edge."""
    k = np.arange(-radius, radius + SPACING, SPACING) + 0.37 * SPACING
    x, y = np.meshgrid(k, k)
    inside = np.hypot(x, y) < radius
    return np.stack([x[inside], y[inside]], axis=1)


def write_colony(path, tan_theta, s0=0.1, frames=21, centre=(3.0, -2.0), strains=True):
    """One frame per unit of time, R = R0 + SPEED·t; the mutant (typeid 1) holds the angles [0, 2π·share(R))."""
    with gsd.hoomd.open(path, "w") as traj:
        for t in range(frames):
            radius = R0 + SPEED * t
            p = disk(radius)
            share = s0 + tan_theta / math.pi * math.log(radius / R0)
            ang = np.mod(np.arctan2(p[:, 1], p[:, 0]), 2 * math.pi)
            f = gsd.hoomd.Frame()
            f.configuration.step = t
            f.configuration.box = [200, 200, 0, 0, 0, 0]
            f.particles.N = len(p)
            f.particles.types = ["wild", "mutant"]
            f.particles.position = np.column_stack([p + centre, np.zeros(len(p))]).astype(np.float32)
            f.particles.typeid = ((ang < 2 * math.pi * share) if strains else np.zeros(len(p), bool)).astype(np.uint32)
            f.log["time"] = np.array([float(t)])
            traj.append(f)


@pytest.mark.parametrize("tan_theta", [0.0, 0.3, 0.6])
def test_the_log_spiral_slope_and_the_front_speed_come_back(tmp_path, tan_theta):
    write_colony(tmp_path / "trajectory.gsd", tan_theta)
    m = range_expansion.measure(str(tmp_path), speed_range=(8.0, 16.0))
    # the 99th percentile of a uniform disk's radii is R·√0.99, so R/R0 and the fit are unchanged
    assert m["speed"] == pytest.approx(SPEED * math.sqrt(0.99), rel=0.01)
    assert m["share0"] == pytest.approx(0.1, abs=1 / 180 + 1e-9)
    # shares are counted in 180 bins, so a slope error of a bin over ln(R/R0) ≈ 1.1
    assert m["tan_theta"] == pytest.approx(tan_theta, abs=0.03)


def test_a_fit_window_keeps_its_own_frames_and_too_few_give_nan(tmp_path):
    write_colony(tmp_path / "trajectory.gsd", 0.5)
    late = range_expansion.measure(str(tmp_path), speed_range=(8.0, 16.0), fit_from=12.0)
    early = range_expansion.measure(str(tmp_path), speed_range=(8.0, 16.0), fit_from=0.0, fit_to=12.0)
    assert late["fit_lo"] >= 12.0
    assert late["tan_theta"] == pytest.approx(0.5, abs=0.05)
    assert early["tan_theta"] == pytest.approx(0.5, abs=0.05)
    few = range_expansion.measure(str(tmp_path), speed_range=(8.0, 16.0), fit_from=17.0, fit_to=17.5)
    assert math.isnan(few["tan_theta"])


def test_a_pure_colony_reports_its_speed_only(tmp_path):
    write_colony(tmp_path / "trajectory.gsd", 0.0, strains=False)
    m = range_expansion.measure(str(tmp_path), speed_range=(8.0, 16.0))
    assert m["speed"] == pytest.approx(SPEED * math.sqrt(0.99), rel=0.01)
    assert "tan_theta" not in m
