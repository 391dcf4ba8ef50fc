"""The colony Python package against answers known in closed form (pytest; run by
crates/cli/tests/python_package.rs). The comparison with the command line is python/tests/package_check.py."""
import numpy as np
import pandas as pd
import pytest

import colony

D0 = 0.1


def lattice(radius, spacing, theta, length=0.3, square=False):
    """Rods on a square lattice inside a disk (or square) of `radius`, with angles theta(x, y)."""
    g = np.arange(-radius, radius + 1e-9, spacing)
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    keep = np.ones_like(x, bool) if square else x**2 + y**2 <= radius**2
    x, y = x[keep], y[keep]
    return pd.DataFrame({"x": x, "y": y, "theta": theta(x, y), "length": np.full(len(x), length)})


def test_aligned_rods_have_full_order_and_correlation():
    rods = lattice(2.0, 0.15, lambda x, y: np.full_like(x, 0.3))
    o = colony.analysis.order(rods, D0)
    assert o.S == pytest.approx(1.0, abs=1e-12)
    assert o.director == pytest.approx(0.3, abs=1e-12)
    populated = o.table[o.table.pairs > 0]
    assert len(populated) > 10 and np.allclose(populated.g_N, 1.0) and np.allclose(populated.cos2, 1.0)
    assert np.isnan(o.correlation_length)  # cos 2Δθ never falls below 1/e


def test_isotropic_rods_have_no_correlation_beyond_contact():
    rng = np.random.default_rng(1)
    rods = lattice(3.0, 0.15, lambda x, y: rng.uniform(0, np.pi, len(x)))
    o = colony.analysis.order(rods, D0)
    far = o.table[(o.table.r > 0.5) & (o.table.pairs > 1000)]
    assert o.S < 0.1 and np.abs(far.cos2).max() < 0.1  # ⟨cos 2Δθ⟩ = 0 for independent angles


@pytest.mark.parametrize("k", [0.5, -0.5])
def test_a_director_winding_by_k_has_one_defect_of_charge_k_at_the_centre(k):
    rods = lattice(3.0, 0.12, lambda x, y: k * np.arctan2(y, x))
    d = colony.analysis.defects(rods, D0)
    assert len(d) == 1, d
    assert d.charge.iloc[0] == k
    assert np.hypot(d.x.iloc[0], d.y.iloc[0]) < 2 * D0
    if k > 0:
        # θ = φ/2: the comet's head is along −x (rods radial at φ = 0, tangential at φ = π: the heading −∇·Q points to −x)
        assert np.hypot(d.heading_x.iloc[0], d.heading_y.iloc[0]) == pytest.approx(1.0)
        assert abs(d.heading_x.iloc[0]) > 0.95
    else:
        assert np.isnan(d.heading_x.iloc[0])


def test_a_uniform_velocity_is_recovered_with_no_vorticity():
    rods = lattice(2.0, 0.1, lambda x, y: np.full_like(x, 1.0)).assign(vx=1.5, vy=-0.5)
    f = colony.analysis.fields(rods, D0)
    inside = f.mask.astype(bool)
    assert inside.sum() > 100
    assert np.allclose(f.vx[inside], 1.5) and np.allclose(f.vy[inside], -0.5)
    assert np.abs(f.vorticity[inside]).max() < 1e-9
    assert np.allclose(f.S[inside], 1.0) and np.allclose(f.angle[inside], 1.0)


def test_two_half_planes_have_the_heterozygosity_of_one_straight_interface():
    # Rods of length l = 0.2 on a square lattice of spacing s = 0.08 (overlapping, so the colony is solid) filling
    # |x|, |y| ≤ L/2; allele 1 for x > 0. The colony spans L + l in x and L + d0 in y, the interface lies at
    # x = s/2, so C_BY = L + d0 and A_B = (L/2 + l/2 + s/2)(L + d0): H0 = 1/(L/2 + l/2 + s/2).
    L, s, l = 4.0, 0.08, 0.2
    rods = lattice(L / 2, s, lambda x, y: np.zeros_like(x), length=l, square=True)
    rods["allele"] = (rods.x > 1e-9).astype(int)
    m = colony.analysis.mixing(rods, D0)
    assert m["C_BY"] == pytest.approx(L + D0, rel=0.02)
    assert m["A_B"] == pytest.approx((L / 2 + l / 2 + s / 2) * (L + D0), rel=0.02)
    assert m["H0"] == pytest.approx(1 / (L / 2 + l / 2 + s / 2), rel=0.02)


def test_bad_input_is_a_value_error_naming_the_field():
    rods = lattice(1.0, 0.2, lambda x, y: np.zeros_like(x))
    with pytest.raises(ValueError, match="diameter"):
        colony.analysis.order(rods, "thin")
    with pytest.raises(ValueError, match="length"):
        colony.analysis.fields(rods.assign(length=0.0), D0)
    with pytest.raises(ValueError, match="spacing"):
        colony.analysis.fields(rods, D0, spacing=-1)
    with pytest.raises(ValueError, match="aspect_ratio"):
        colony.run("unused", progress=False, aspect_ratio="ten")
