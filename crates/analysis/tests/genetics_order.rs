//! Orientational order against analytic cases and an O(N²) reference.

use colony_analysis::alleles::unit_f64;
use colony_analysis::order::{
    correlation_length, nematic_order, orientational_order, pair_sums_brute_force, Curve, OrderError, OrderParams,
};
use colony_analysis::{Rod, Snapshot};
use std::f64::consts::PI;

fn cloud(n: usize, side: f64, seed: u64, angle: impl Fn(u64, f64, f64) -> f64) -> Snapshot {
    let rods = (0..n as u64)
        .map(|i| {
            let (x, y) = (side * unit_f64(seed ^ (3 * i)), side * unit_f64(seed ^ (3 * i + 1)));
            Rod::new(x, y, angle(i, x, y), 1.0)
        })
        .collect();
    Snapshot::new(rods, 0.1, 0.0)
}

#[test]
fn aligned_rods_give_one() {
    // Aligned up to head-tail flips (θ and θ + π are the same rod).
    let s = cloud(800, 10.0, 1, |i, _, _| 0.4 + PI * (i % 2) as f64);
    let res = orientational_order(&s, &OrderParams { bin_width: 0.5, r_max: 4.0 }).unwrap();
    assert!((res.s - 1.0).abs() < 1e-12 && (res.director - 0.4).abs() < 1e-12);
    for (g, c) in res.g_n.value.iter().zip(&res.cos2.value) {
        assert!((g.unwrap() - 1.0).abs() < 1e-12 && (c.unwrap() - 1.0).abs() < 1e-12);
    }
    assert_eq!(res.correlation_length, None);
    assert_eq!(res.g_n.r.len(), 8);
    assert_eq!(res.g_n.edges.last(), Some(&4.0));
}

#[test]
fn random_orientations_give_quarter_and_zero() {
    // For independent uniform θ, cos 2(θi − θj) has mean 0 and variance 1/2, and
    // the terms of different pairs are uncorrelated (E[cos2(θi−θj) cos2(θi−θk)] = 0),
    // so a bin mean over n pairs has standard deviation 1/√(2n); P2 = 1/4 + (3/4) cos2,
    // so g_N's is (3/4)/√(2n). Allow 5 standard deviations.
    let s = cloud(3000, 20.0, 2, |i, _, _| 2.0 * PI * unit_f64(0xabc ^ i));
    let res = orientational_order(&s, &OrderParams { bin_width: 0.25, r_max: 3.0 }).unwrap();
    for k in 0..res.g_n.r.len() {
        let n = res.g_n.pairs[k] as f64;
        assert!(n > 100.0);
        let sd = 1.0 / (2.0 * n).sqrt();
        let (g, c) = (res.g_n.value[k].unwrap(), res.cos2.value[k].unwrap());
        assert!(c.abs() < 5.0 * sd, "bin {k}: cos2 {c}, sd {sd}");
        assert!((g - 0.25).abs() < 5.0 * 0.75 * sd, "bin {k}: g_N {g}");
    }
    // S for N random rods: ⟨S²⟩ = 1/N, so S ~ 1/√N.
    assert!(res.s < 5.0 / (3000f64).sqrt(), "S = {}", res.s);
}

#[test]
fn cell_list_equals_brute_force_and_identity_holds() {
    // Smoothly varying director with noise: correlated at short range.
    let s = cloud(1500, 12.0, 3, |i, x, y| 0.3 * x + 0.2 * y * y + 0.5 * unit_f64(77 ^ i));
    let p = OrderParams { bin_width: 0.1, r_max: 2.5 };
    let res = orientational_order(&s, &p).unwrap();
    let (sp2, sc2, cnt) = pair_sums_brute_force(&s, &p).unwrap();
    assert_eq!(res.g_n.pairs, cnt);
    for k in 0..cnt.len() {
        if cnt[k] == 0 {
            assert_eq!(res.g_n.value[k], None);
            continue;
        }
        let n = cnt[k] as f64;
        assert!((res.g_n.value[k].unwrap() - sp2[k] / n).abs() < 1e-10);
        assert!((res.cos2.value[k].unwrap() - sc2[k] / n).abs() < 1e-10);
        // 2D identity P2(cos Δθ) = 1/4 + (3/4) cos 2Δθ, bin by bin.
        assert!((res.g_n.value[k].unwrap() - 0.25 - 0.75 * res.cos2.value[k].unwrap()).abs() < 1e-10);
    }
}

#[test]
fn nematic_order_of_two_populations() {
    // Fraction f at θ = 0 and 1 − f at θ = π/2: ⟨cos 2θ⟩ = 2f − 1, ⟨sin 2θ⟩ = 0, S = |2f − 1|.
    let mut rods: Vec<Rod> = (0..30).map(|i| Rod::new(i as f64, 0.0, 0.0, 1.0)).collect();
    rods.extend((0..10).map(|i| Rod::new(i as f64, 5.0, PI / 2.0, 1.0)));
    let (s, dir) = nematic_order(&Snapshot::new(rods, 0.1, 0.0));
    assert!((s - 0.5).abs() < 1e-12 && dir.abs() < 1e-12);
}

#[test]
fn correlation_length_of_an_exponential() {
    // cos2(r) = exp(−r/ξ) sampled on fine bins: the 1/e crossing is ξ (to interpolation error).
    let xi = 1.7;
    let w = 0.01;
    let r: Vec<f64> = (0..500).map(|k| (k as f64 + 0.5) * w).collect();
    let c = Curve {
        edges: (0..=500).map(|k| k as f64 * w).collect(),
        value: r.iter().map(|&r| Some((-r / xi).exp())).collect(),
        pairs: vec![1; 500],
        r,
    };
    let got = correlation_length(&c).unwrap();
    assert!((got - xi).abs() < 1e-4, "{got}");
    // Falls below at once: interpolate from (0, 1).
    let c2 = Curve { r: vec![1.0], edges: vec![0.5, 1.5], value: vec![Some(0.0)], pairs: vec![1] };
    assert!((correlation_length(&c2).unwrap() - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
}

#[test]
fn correlated_cloud_has_finite_length_and_bad_params_fail() {
    let s = cloud(1500, 12.0, 4, |_, x, _| 2.0 * x);
    let res = orientational_order(&s, &OrderParams::default()).unwrap();
    // θ = 2x: for pairs at distance r in random directions, ⟨cos 4Δx⟩ = J0(4r); J0 crosses 1/e at 4r ≈ 1.7525
    // (binning over r-weighted bins and finite-cloud edges shift it slightly).
    let xi = res.correlation_length.unwrap();
    assert!((xi - 1.7525 / 4.0).abs() < 0.015, "{xi}");
    assert!(matches!(
        orientational_order(&s, &OrderParams { bin_width: 0.0, r_max: 1.0 }),
        Err(OrderError::BadBins { .. })
    ));
    assert!(matches!(
        orientational_order(&s, &OrderParams { bin_width: 2.0, r_max: 1.0 }),
        Err(OrderError::BadBins { .. })
    ));
    let mut bad = s.clone();
    bad.rods[3].theta = f64::NAN;
    assert_eq!(orientational_order(&bad, &OrderParams::default()), Err(OrderError::NonFiniteAngle(3)));
    let json = serde_json::to_value(&res).unwrap();
    assert!(json.get("g_N").is_some() && json.get("S").is_some() && json.get("cos2").is_some());
}
