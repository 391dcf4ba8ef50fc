//! Contact line and heterozygosity against exact geometry, the half-blue
//! disk, hand-counted pair cases and statistics of random assignments.

use colony_analysis::alleles::{
    allele_draw, heterozygosity_ensemble, inherit, mixing_from_alleles, write_mixing_csv, MixingError, MixingParams,
};
use colony_analysis::interface::{contact_line, InterfaceError};
use colony_analysis::lineage::{Lineage, LineageRecord, MissingParents};
use colony_analysis::{Rod, Snapshot};
use std::f64::consts::{FRAC_PI_2, PI};

/// Rotates a configuration about the origin by `a`.
fn rotated(rods: &[Rod], a: f64) -> Vec<Rod> {
    let (c, s) = (a.cos(), a.sin());
    rods.iter().map(|r| Rod { x: c * r.x - s * r.y, y: s * r.x + c * r.y, theta: r.theta + a, ..r.clone() }).collect()
}

#[test]
fn straight_contact_matches_exact_geometry_at_any_angle() {
    // Two parallel spherocylinders (length l, diameter d) whose axes are s apart.
    // Contact line: their midline inside the union, length (l − d) + √(d² − s²).
    // Blue area: the rod minus half the overlap; overlap = (l − d)(d − s) + lens,
    // lens of two discs of radius d/2 at distance s = 2ρ² acos(s/2ρ) − (s/2)√(4ρ² − s²).
    let (l, d, s): (f64, f64, f64) = (2.0, 0.1, 0.08);
    let rho = d / 2.0;
    let lens = 2.0 * rho * rho * (s / (2.0 * rho)).acos() - 0.5 * s * (4.0 * rho * rho - s * s).sqrt();
    let c_exact = (l - d) + (d * d - s * s).sqrt();
    let a_exact = (l - d) * d + PI * d * d / 4.0 - 0.5 * ((l - d) * (d - s) + lens);
    let base = [Rod::new(0.0, -s / 2.0, 0.0, l), Rod::new(0.0, s / 2.0, 0.0, l)];
    for a in [0.0, 0.3, PI / 4.0, 1.1, FRAC_PI_2] {
        let snap = Snapshot::new(rotated(&base, a), d, 0.0);
        for h in [d / 10.0, d / 20.0] {
            let c = contact_line(&snap, &[0, 1], h).unwrap();
            // Up to ~h lost at each end where the line meets the colony edge.
            assert!((c.c_by - c_exact).abs() < 3.0 * h, "angle {a} h {h}: C {} vs {c_exact}", c.c_by);
            assert!((c.a_b - a_exact).abs() < 0.01 * a_exact, "angle {a} h {h}: A_B {} vs {a_exact}", c.a_b);
            assert!((c.a_y - c.a_b).abs() < 0.02 * a_exact, "angle {a} h {h}: A_Y {} A_B {}", c.a_y, c.a_b);
        }
    }
}

/// A disk of radius R filled with vertical rods in columns 0.95 d apart, one
/// rod per column spanning the chord; columns left of x = 0 blue.
fn half_blue_disk(radius: f64, d: f64) -> (Vec<Rod>, Vec<u32>) {
    let sp = 0.95 * d;
    let m = (radius / sp) as i64;
    let (mut rods, mut labels) = (Vec::new(), Vec::new());
    for c in -m..m {
        let x = (c as f64 + 0.5) * sp;
        let chord = 2.0 * (radius * radius - x * x).max(0.0).sqrt();
        if chord < d {
            continue;
        }
        rods.push(Rod::new(x, 0.0, FRAC_PI_2, chord));
        labels.push(if x < 0.0 { 0 } else { 1 });
    }
    (rods, labels)
}

#[test]
fn half_blue_disk_gives_4_over_pi_r() {
    // C_BY = diameter 2R, A_B = πR²/2, so H0 = 4/(πR); discretisation of the disk
    // by columns of width ~d changes both by O(d/R).
    let (radius, d) = (5.0, 0.1);
    let (rods, labels) = half_blue_disk(radius, d);
    let expect = 4.0 / (PI * radius);
    for a in [0.0, 0.3, PI / 4.0] {
        let snap = Snapshot::new(rotated(&rods, a), d, 0.0);
        let c = contact_line(&snap, &labels, d / 5.0).unwrap();
        let h0 = c.c_by / c.a_b;
        assert!((c.c_by - 2.0 * radius).abs() < 0.01 * 2.0 * radius, "angle {a}: C {}", c.c_by);
        assert!(
            (c.a_b - PI * radius * radius / 2.0).abs() < 0.02 * PI * radius * radius / 2.0,
            "angle {a}: A_B {}",
            c.a_b
        );
        assert!((h0 - expect).abs() < 0.02 * expect, "angle {a}: H0 {h0} vs {expect}");
    }
}

/// Vertical rods (length 4 d) on an nc × nr grid: column spacing 0.95 d, row
/// spacing 3.95 d. Touching pairs: vertical nc(nr − 1) and lateral (nc − 1)nr.
fn grid(nc: usize, nr: usize, d: f64, allele: impl Fn(usize, usize) -> u32) -> Snapshot {
    let mut rods = Vec::new();
    for c in 0..nc {
        for r in 0..nr {
            let rod = Rod::new(c as f64 * 0.95 * d, r as f64 * 3.95 * d, FRAC_PI_2, 4.0 * d);
            rods.push(Rod { allele: Some(allele(c, r)), id: Some((c * nr + r) as u64), ..rod });
        }
    }
    Snapshot::new(rods, d, 0.0)
}

#[test]
fn pair_form_on_stripes_and_checkerboard() {
    let (nc, nr) = (9, 6);
    let p = MixingParams { touch_tolerance: 0.01, ..MixingParams::default() };
    let total = nc * (nr - 1) + (nc - 1) * nr;
    let stripes = mixing_from_alleles(&grid(nc, nr, 0.1, |c, _| (c % 2) as u32), &p).unwrap();
    assert_eq!((stripes.touching_pairs, stripes.different_pairs), (total, (nc - 1) * nr));
    assert!((stripes.h0_pairs.unwrap() - ((nc - 1) * nr) as f64 / total as f64).abs() < 1e-12);
    let checker = mixing_from_alleles(&grid(nc, nr, 0.1, |c, r| ((c + r) % 2) as u32), &p).unwrap();
    assert_eq!(checker.h0_pairs, Some(1.0));
    let uniform = mixing_from_alleles(&grid(nc, nr, 0.1, |_, _| 0), &p).unwrap();
    assert_eq!((uniform.h0_pairs, uniform.h0, uniform.c_by), (Some(0.0), Some(0.0), 0.0));
    let all_yellow = mixing_from_alleles(&grid(nc, nr, 0.1, |_, _| 1), &p).unwrap();
    assert_eq!(all_yellow.h0, None);
    // Stripes: each of the (nc − 1)·nr laterally touching pairs shares a midline of
    // length (backbone 3d) + √(d² − s²), s = 0.95 d the axis separation (see the
    // straight-contact test); the joints between rods of a column are pinched off.
    let d = 0.1f64;
    let c_expect = ((nc - 1) * nr) as f64 * (3.0 * d + (d * d - (0.95 * d).powi(2)).sqrt());
    assert!((stripes.c_by - c_expect).abs() < 0.02 * c_expect, "{} vs {c_expect}", stripes.c_by);
}

#[test]
fn allele_errors() {
    let p = MixingParams::default();
    let mut s = grid(3, 3, 0.1, |_, _| 0);
    s.rods[4].allele = None;
    assert_eq!(mixing_from_alleles(&s, &p), Err(MixingError::NoAllele { rod: 4, time: 0.0 }));
    s.rods[4].allele = Some(2);
    assert_eq!(mixing_from_alleles(&s, &p), Err(MixingError::BadAllele { rod: 4, time: 0.0, allele: 2 }));
    assert_eq!(contact_line(&s, &[0, 1], 0.01), Err(InterfaceError::LabelCount { given: 2, rods: 9 }));
    assert_eq!(contact_line(&s, &[0; 9], 0.0), Err(InterfaceError::BadSpacing(0.0)));
    let huge = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0), Rod::new(1e6, 1e6, 0.0, 1.0)], 0.1, 0.0);
    assert!(matches!(contact_line(&huge, &[0, 1], 0.02), Err(InterfaceError::TooLarge { .. })));
}

#[test]
fn draws_are_fair_independent_and_order_free() {
    // 20,000 draws: blue count ~ Binomial(n, ½), sd √n/2; allow 5 sd.
    let n = 20_000u64;
    let blue = (0..n).filter(|&id| allele_draw(7, 3, id) == 0).count() as f64;
    assert!((blue - n as f64 / 2.0).abs() < 5.0 * (n as f64).sqrt() / 2.0, "{blue}");
    // Two assignments agree on half the cells.
    let same = (0..n).filter(|&id| allele_draw(7, 3, id) == allele_draw(7, 4, id)).count() as f64;
    assert!((same - n as f64 / 2.0).abs() < 5.0 * (n as f64).sqrt() / 2.0, "{same}");
    assert_eq!(allele_draw(7, 3, 12345), allele_draw(7, 3, 12345));
}

/// Frame 0: 60 founders. Frame 1: 120 daughters on a 12 × 10 grid. Frame 2:
/// each frame-1 cell divided into two daughters stacked along its axis.
fn three_frames() -> (Vec<Snapshot>, Lineage) {
    let d = 0.1;
    let mut recs: Vec<LineageRecord> = (0..60).map(|k| LineageRecord::new(k, None)).collect();
    recs.extend((0..120).map(|q| LineageRecord::new(100 + q, Some(q / 2))));
    recs.extend((0..240).map(|q| LineageRecord::new(300 + q, Some(100 + q / 2))));
    let lin = Lineage::from_records(recs, MissingParents::Error, "test", None).unwrap();
    let f0 = Snapshot::new(
        (0..60).map(|k| Rod { id: Some(k), ..Rod::new(k as f64 * 0.2, 0.0, 0.0, 0.5) }).collect(),
        d,
        0.0,
    );
    let (nc, nr) = (12, 10);
    let mut f1 = Vec::new();
    let mut f2 = Vec::new();
    for c in 0..nc {
        for r in 0..nr {
            let q = (c * nr + r) as u64;
            let x = c as f64 * 0.95 * d;
            f1.push(Rod { id: Some(100 + q), ..Rod::new(x, r as f64 * 3.95 * d, FRAC_PI_2, 4.0 * d) });
            // Daughters (backbone d) with a 0.95 d gap between them; rows 4.1 d apart
            // leave 1.15 d between rows, so only sisters and lateral neighbours touch.
            let y = r as f64 * 4.1 * d;
            f2.push(Rod { id: Some(300 + 2 * q), ..Rod::new(x, y - 0.975 * d, FRAC_PI_2, 2.0 * d) });
            f2.push(Rod { id: Some(301 + 2 * q), ..Rod::new(x, y + 0.975 * d, FRAC_PI_2, 2.0 * d) });
        }
    }
    (vec![f0, Snapshot::new(f1, d, 1.0), Snapshot::new(f2, d, 2.0)], lin)
}

#[test]
fn inheritance_follows_the_lineage() {
    let (_, lin) = three_frames();
    let given: Vec<(usize, u32)> = (0..120u64).map(|q| (lin.node(100 + q).unwrap(), (q % 3 == 0) as u32)).collect();
    let lab = inherit(&lin, &given);
    for q in 0..240u64 {
        let mother = q / 2;
        assert_eq!(lab[lin.node(300 + q).unwrap()], Some(mother.is_multiple_of(3) as u32));
    }
    assert_eq!(lab[lin.node(5).unwrap()], None); // ancestors stay unlabelled
}

#[test]
fn ensemble_statistics() {
    let (frames, lin) = three_frames();
    let e = 20;
    let p = MixingParams { ensemble: e, touch_tolerance: 0.01, ..MixingParams::default() };
    let res = heterozygosity_ensemble(&frames, &lin, &p).unwrap();
    assert_eq!((res.assignment_frame, res.assignment_time, res.n_assigned), (1, 1.0, 120));
    assert_eq!(res.frames.len(), 2);
    let (f1, f2) = (&res.frames[0], &res.frames[1]);
    assert_eq!((f1.n_labelled, f2.n_labelled, f1.members.len()), (120, 240, e));
    // Frame 1: 218 touching pairs, each differing with probability ½; indicators of
    // distinct pairs are pairwise independent, so sd of the ensemble mean is 1/√(4·218·E).
    assert_eq!(f1.members[0].touching_pairs, 12 * 9 + 11 * 10);
    let sd1 = 1.0 / (4.0 * 218.0 * e as f64).sqrt();
    assert!((f1.h0_pairs_mean.unwrap() - 0.5).abs() < 5.0 * sd1, "{:?}", f1.h0_pairs_mean);
    // Frame 2: 120 sister pairs (never differ) + 220 lateral pairs, which come in
    // twos sharing the same two mothers: fraction = 2X/340, X ~ 110 pairwise-independent
    // fair indicators, so mean 0.5·220/340 and sd √110/340/√E.
    assert_eq!(f2.members[0].touching_pairs, 120 + 220);
    let sd2 = (110f64).sqrt() / 340.0 / (e as f64).sqrt();
    assert!((f2.h0_pairs_mean.unwrap() - 110.0 / 340.0).abs() < 5.0 * sd2, "{:?}", f2.h0_pairs_mean);
    // Blue fraction ~ ½ with sd √(¼/(120 E)) (daughters copy mothers).
    assert!((f1.blue_fraction - 0.5).abs() < 5.0 * (0.25 / (120.0 * e as f64)).sqrt());
    assert!((f2.blue_fraction - f1.blue_fraction).abs() < 1e-12);
    assert!(f1.h0_mean.unwrap() > 0.0 && f1.h0_sd.unwrap() > 0.0);
    // Same seed, rods listed in another order: identical results.
    let mut shuffled = frames.clone();
    for f in &mut shuffled {
        f.rods.reverse();
    }
    let again = heterozygosity_ensemble(&shuffled, &lin, &p).unwrap();
    for (a, b) in res.frames.iter().zip(&again.frames) {
        for (x, y) in a.members.iter().zip(&b.members) {
            assert!((x.h0.unwrap() - y.h0.unwrap()).abs() < 1e-9 && x.h0_pairs == y.h0_pairs);
        }
    }
    let mut csv = Vec::new();
    write_mixing_csv(&res, &mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    assert!(
        csv.starts_with("time,n_cells,n_labelled,H0,H0_sd,H0_pairs,H0_pairs_sd,blue_fraction\n1,120,120,"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 3);
    // Errors.
    let few = MixingParams { n_min: 1000, ..p.clone() };
    assert_eq!(
        heterozygosity_ensemble(&frames, &lin, &few),
        Err(MixingError::TooFewCells { n_min: 1000, largest: 240 })
    );
    let mut bad = frames.clone();
    bad[2].rods[7].id = Some(9999);
    assert!(matches!(heterozygosity_ensemble(&bad, &lin, &p), Err(MixingError::UnknownCell { id: 9999, .. })));
}

/// Timing for the report: `cargo test --release -p colony-analysis --test genetics_alleles -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing_25k_rods() {
    use colony_analysis::alleles::{mixing_with_labels, unit_f64};
    use colony_analysis::order::{orientational_order, OrderParams};
    // 25,000 rods of length 0.5–1 (d0 = 0.1) at ~13 per unit area in a disk, random orientations.
    let n = 25_000u64;
    let radius = (n as f64 / 13.0 / PI).sqrt();
    let rods: Vec<Rod> = (0..n)
        .map(|i| {
            let (r, a) = (radius * unit_f64(4 * i).sqrt(), 2.0 * PI * unit_f64(4 * i + 1));
            Rod {
                id: Some(i),
                ..Rod::new(r * a.cos(), r * a.sin(), PI * unit_f64(4 * i + 2), 0.5 + 0.5 * unit_f64(4 * i + 3))
            }
        })
        .collect();
    let snap = Snapshot::new(rods, 0.1, 0.0);
    let labels: Vec<u32> = (0..n).map(|i| allele_draw(1, 0, i)).collect();
    let t = std::time::Instant::now();
    let m = mixing_with_labels(&snap, &labels, &MixingParams::default()).unwrap();
    let t_mix = t.elapsed();
    let t = std::time::Instant::now();
    let o = orientational_order(&snap, &OrderParams::default()).unwrap();
    let t_order = t.elapsed();
    eprintln!(
        "25k rods: one H0 + H0_pairs (h = d0/5) {t_mix:?} (H0 {:?}, pairs {}), order r_max 5 {t_order:?} ({} pairs)",
        m.h0,
        m.touching_pairs,
        o.g_n.pairs.iter().sum::<u64>()
    );
}
