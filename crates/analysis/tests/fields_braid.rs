//! Validation of the braid measures (docs/ANALYSIS.md, "Braiding"): the exact entropy of
//! σ1σ2⁻¹, the Burau representation as an independent check, a stirring protocol read from its
//! trajectories, non-braiding motions, and the independence of the projection axis.
mod fields_common;

use colony_analysis::braid::entropy::{log_stretch, periodic_entropy};
use colony_analysis::braid::generators::braid_word;
use colony_analysis::braid::loop_coords::LoopCoords;
use colony_analysis::braid::{burau, measure_braid, BraidParams, Trajectory};
use fields_common::Rng;
use std::f64::consts::PI;

/// ln((3 + √5)/2): the entropy of σ1σ2⁻¹ (Thiffeault 2010, §V; Boyland, Aref & Stremler 2000).
fn golden() -> f64 {
    ((3.0 + 5f64.sqrt()) / 2.0).ln()
}

fn repeat(word: &[i32], k: usize) -> Vec<i32> {
    word.iter().copied().cycle().take(word.len() * k).collect()
}

#[test]
fn golden_braid_growth_rate() {
    // (1/n) ln(L(βⁿu)/L(u)) = h + O(1/n): 10⁶ periods (2·10⁶ generators, lengths ~10^418000,
    // carried by the power-of-two rescaling) give h to 10⁻⁶.
    let n = 1_000_000;
    let rate = log_stretch(&repeat(&[1, -2], n), 3) / n as f64;
    assert!((rate - golden()).abs() < 1e-6, "rate {rate} vs {}", golden());
    // The per-period growth converges geometrically (ratio φ⁻⁴): to 10⁻¹².
    let h = periodic_entropy(&[1, -2], 3, 1e-13, 1000);
    assert!(h.converged && (h.entropy - golden()).abs() < 1e-12, "{h:?}");
    // The inverse and the mirror braid have the same entropy.
    for w in [[2, -1], [-1, 2], [-2, 1]] {
        assert!((periodic_entropy(&w, 3, 1e-13, 1000).entropy - golden()).abs() < 1e-12, "{w:?}");
    }
}

/// A random word of `len` letters on `strands` strands.
fn random_word(rng: &mut Rng, strands: usize, len: usize) -> Vec<i32> {
    (0..len)
        .map(|_| {
            let i = 1 + (rng.uniform() * (strands - 1) as f64) as i32;
            if rng.uniform() < 0.5 {
                i
            } else {
                -i
            }
        })
        .collect()
}

#[test]
fn three_strand_entropy_is_the_burau_spectral_radius() {
    // For 3-braids ln ρ(B₋₁) is the entropy (Band & Boyland 2007). B₋₁ is 2×2 with det 1, so
    // ρ = (|tr| + √(tr² − 4))/2 when |tr| > 2 (pseudo-Anosov) and 1 otherwise (zero entropy).
    let mut rng = Rng(17);
    let (mut positive, mut zero) = (0, 0);
    for _ in 0..60 {
        let len = 2 + (rng.uniform() * 9.0) as usize;
        let w = random_word(&mut rng, 3, len);
        let m = burau::matrix(&w, 3);
        let tr = m.at(0, 0) + m.at(1, 1);
        let rho = if tr.abs() > 2.0 { (tr.abs() + (tr * tr - 4.0).sqrt()) / 2.0 } else { 1.0 };
        // Gelfand's formula: to 10⁻⁹ for a simple top eigenvalue; a Jordan block at the top
        // (reducible braids, tr = ±2) costs accuracy, up to ~10⁻⁵ above ρ.
        let tol = if rho > 1.0 { 1e-9 * rho } else { 1e-5 };
        assert!((burau::spectral_radius(&w, 3) - rho).abs() < tol, "{w:?}: Gelfand vs trace");
        if rho > 1.0 {
            positive += 1;
            let h = periodic_entropy(&w, 3, 1e-12, 20_000);
            assert!(h.converged, "{w:?}: {h:?}");
            assert!((h.entropy - rho.ln()).abs() < 1e-6, "{w:?}: loop {} vs Burau {}", h.entropy, rho.ln());
        } else {
            // Zero entropy: the loops grow at most polynomially, the mean rate over K periods is
            // O(ln K / K).
            zero += 1;
            let k = 4000;
            let rate = log_stretch(&repeat(&w, k), 3) / k as f64;
            assert!(rate.abs() < 5e-3, "{w:?}: rate {rate} for a zero-entropy braid");
        }
    }
    assert!(positive >= 15 && zero >= 5, "both kinds sampled: {positive} pA, {zero} zero");
}

#[test]
fn loop_entropy_is_at_least_the_burau_bound() {
    // On n strands ln ρ(B₋₁) ≤ h (Fried 1986; Kolev 1989): the loop result may exceed it.
    // Where the per-period growth has not settled after 2·10⁴ periods (zero-entropy or reducible
    // braids, whose polynomial growth converges like 1/k), the rate over the second half of
    // them stands in (for polynomial growth it is O(1/k) and positive). The bound comes from
    // Gelfand's formula at k = 2⁴⁰, never below ρ but by rounding.
    let mut rng = Rng(5);
    let (mut settled, mut above) = (0, 0);
    for strands in 4..=6 {
        for _ in 0..25 {
            let len = 3 + (rng.uniform() * 12.0) as usize;
            let w = random_word(&mut rng, strands, len);
            let bound = burau::entropy_bound(&w, strands);
            let h = periodic_entropy(&w, strands, 1e-10, 20_000);
            let h = if h.converged {
                settled += 1;
                h.entropy
            } else {
                let k = 20_000;
                (log_stretch(&repeat(&w, k), strands) - log_stretch(&repeat(&w, k / 2), strands)) / (k / 2) as f64
            };
            assert!(h >= bound - 1e-6, "{w:?} on {strands}: loop {h} < Burau {bound}");
            if h > bound + 1e-2 {
                above += 1;
            }
        }
    }
    assert!(settled >= 40, "most converge: {settled}");
    // The bound is not the answer in general (a test that equality would not pass).
    assert!(above >= 1, "Burau strictly below the entropy for some 4–6-braids");
}

/// Three points in slots x = −1, 0, 1 stirred by half-turns about the midpoint of two slots:
/// slots 1–2 clockwise then slots 2–3 counter-clockwise, `periods` times (each half-turn takes
/// time 1, `m` samples): the protocol of Boyland, Aref & Stremler (2000), σ1σ2⁻¹ per period.
fn taffy(periods: usize, m: usize) -> Vec<Trajectory> {
    let mut slot_of = [0usize, 1, 2]; // point → slot
    let slot_x = |s: usize| s as f64 - 1.0;
    let mut trs: Vec<Trajectory> =
        (0..3).map(|i| Trajectory { id: i as u64, t: vec![0.0], xy: vec![[slot_x(i), 0.0]] }).collect();
    for turn in 0..2 * periods {
        let (left, clockwise) = if turn % 2 == 0 { (0, true) } else { (1, false) };
        let mid = slot_x(left) + 0.5;
        let dir = if clockwise { -1.0 } else { 1.0 };
        for k in 1..=m {
            let t = turn as f64 + k as f64 / m as f64;
            let a = dir * PI * k as f64 / m as f64;
            for p in 0..3 {
                let s = slot_of[p];
                let xy = if s == left || s == left + 1 {
                    let start = if s == left { PI } else { 0.0 };
                    [mid + 0.5 * (start + a).cos(), 0.5 * (start + a).sin()]
                } else {
                    [slot_x(s), 0.0]
                };
                trs[p].t.push(t);
                trs[p].xy.push(xy);
            }
        }
        for s in slot_of.iter_mut() {
            if *s == left {
                *s = left + 1;
            } else if *s == left + 1 {
                *s = left;
            }
        }
    }
    trs
}

/// The whole span as one window.
fn one_window(trs: &[Trajectory], axis: f64) -> colony_analysis::braid::WindowResult {
    let span = trs[0].t[trs[0].t.len() - 1] - trs[0].t[0];
    let mut r = measure_braid(trs, &BraidParams { window: Some(span), axis }).unwrap();
    assert_eq!(r.windows.len(), 1);
    r.windows.remove(0)
}

#[test]
fn stirring_protocol_gives_its_word_and_entropy() {
    let k = 200;
    let w = one_window(&taffy(k, 16), 0.0);
    assert_eq!(w.strands, 3);
    assert_eq!(w.word, repeat(&[1, -2], k), "generators read from the trajectories");
    assert_eq!(w.collisions, 0);
    // FTBE × period = (1/k) ln(L_k/L_0) = h + c/k, c = 0.64 (measured, the same for any k).
    let per_period = w.ftbe.unwrap() * 2.0;
    assert!((per_period - golden()).abs() < 1.0 / k as f64, "{per_period} vs {}", golden());
}

#[test]
fn entropy_does_not_depend_on_the_projection_axis() {
    // Another axis sees other crossings (the fixed point meets the turning pair), but the
    // braid differs only by conjugation and by how the open ends close, so the FTBE per period
    // agrees with ln φ² within c/k (c = 0.64 at every axis but 90°, 0.48 there). 90° projects on y, where all three points tie at every
    // half-turn's end (p equal to 10⁻¹⁶): the tie rule has to get those right.
    let k = 200;
    let trs = taffy(k, 16);
    for deg in [0.0, 17.0, 45.0, 60.0, 90.0, 123.0, 150.0, 180.0, 271.0] {
        let w = one_window(&trs, f64::to_radians(deg));
        let per_period = w.ftbe.unwrap() * 2.0;
        assert!((per_period - golden()).abs() < 1.0 / k as f64, "axis {deg}°: {per_period} vs {}", golden());
        assert_eq!(w.collisions, 0, "axis {deg}°");
    }
}

#[test]
fn radial_expansion_does_not_braid() {
    // Eight points moving outward along fixed rays at their own constant speeds (an expanding
    // colony): x_i − x_j is linear in t, so each pair exchanges at most once and the word has at
    // most 8·7/2 letters; once the last exchange is past, L stops changing, so the FTBE falls
    // like 1/T: FTBE·T is the same at T = 100 and 200 and FTBE(200) < 0.02.
    let mut rng = Rng(3);
    let rays: Vec<(f64, f64, f64)> = (0..8)
        .map(|i| (2.0 * PI * (i as f64 + 0.8 * rng.uniform()) / 8.0, 1.0 + rng.uniform(), 0.2 + rng.uniform()))
        .collect();
    let make = |t_end: f64| -> Vec<Trajectory> {
        rays.iter()
            .enumerate()
            .map(|(i, &(phi, r0, v))| {
                let t: Vec<f64> = (0..=(t_end as usize * 4)).map(|k| k as f64 * 0.25).collect();
                let xy = t.iter().map(|&s| [(r0 + v * s) * phi.cos(), (r0 + v * s) * phi.sin()]).collect();
                Trajectory { id: i as u64, t, xy }
            })
            .collect()
    };
    let (a, b) = (one_window(&make(100.0), 0.0), one_window(&make(200.0), 0.0));
    assert!(!a.word.is_empty() && a.word.len() <= 28, "{:?}", a.word);
    assert_eq!(a.word, b.word, "no exchange after the last crossing");
    assert!((a.log_stretch.unwrap() - b.log_stretch.unwrap()).abs() < 1e-12);
    assert!(b.ftbe.unwrap() < 0.02, "FTBE {}", b.ftbe.unwrap());
}

#[test]
fn walkers_that_keep_their_order_do_not_braid() {
    // Random walkers in lanes x ∈ [10i − 1, 10i + 1] wandering far in y: along x they never
    // exchange, so the word is empty and the FTBE exactly 0 — while along y they do braid
    // their way past each other (the same data, another axis, a nonempty word).
    let mut rng = Rng(11);
    let trs: Vec<Trajectory> = (0..6)
        .map(|i| {
            let (mut x, mut y) = (10.0 * i as f64, 0.0);
            let mut tr = Trajectory { id: i, t: Vec::new(), xy: Vec::new() };
            for k in 0..2000 {
                tr.t.push(k as f64 * 0.1);
                tr.xy.push([x, y]);
                x = (x + 0.1 * rng.normal()).clamp(10.0 * i as f64 - 1.0, 10.0 * i as f64 + 1.0);
                y += 2.0 * rng.normal();
            }
            tr
        })
        .collect();
    let w = one_window(&trs, 0.0);
    assert!(w.word.is_empty());
    assert_eq!(w.ftbe, Some(0.0));
    assert!(!one_window(&trs, PI / 2.0).word.is_empty());
}

#[test]
fn rigid_rotation_is_a_full_twist() {
    // Three points rotating rigidly: each turn is the full twist Δ² = (σ1σ2)³, central, of zero
    // entropy. The word read from the trajectories is that braid (same action on loops, exactly,
    // as integers), and the loop length grows only linearly — a Dehn twist about the strands'
    // boundary, seen by the basepoint loops: L_k = L_0 + ck exactly, so FTBE = ln(1 + ck/L_0)/T
    // decays like ln T/T (c = 8 per turn here: FTBE 0.106 over 50 turns, 0.08 over 100).
    let rotate = |turns: usize| -> Vec<Trajectory> {
        (0..3)
            .map(|i| {
                let t: Vec<f64> = (0..=turns * 60).map(|k| k as f64 / 60.0).collect();
                let xy = t.iter().map(|&s| {
                    let a = 2.0 * PI * (s + i as f64 / 3.0) + 0.3;
                    [a.cos(), a.sin()]
                });
                Trajectory { id: i, t: t.clone(), xy: xy.collect() }
            })
            .collect()
    };
    let w = one_window(&rotate(50), 0.0);
    assert_eq!(w.word.len(), 50 * 6);
    let mut from_data = LoopCoords::generating_set(3);
    from_data.apply_word(&w.word);
    let mut twist = LoopCoords::generating_set(3);
    // A counter-clockwise rotation exchanges counter-clockwise: negative generators.
    twist.apply_word(&repeat(&[-1, -2], 3 * 50));
    assert_eq!(from_data.coords(), twist.coords());
    let l0 = 2.0; // L of the generating set on 3 strands
    let grown = |turns: usize| l0 * one_window(&rotate(turns), 0.0).log_stretch.unwrap().exp() - l0;
    let (g25, g50, g100) = (grown(25), grown(50), grown(100));
    assert!((g50 - 2.0 * g25).abs() < 1e-9 * g50 && (g100 - 4.0 * g25).abs() < 1e-9 * g100, "{g25} {g50} {g100}");
    assert!((g25 / 25.0 - 8.0).abs() < 1e-9, "c = {}", g25 / 25.0);
    let f100 = one_window(&rotate(100), 0.0).ftbe.unwrap();
    assert!(f100 < w.ftbe.unwrap() && f100 < 0.09, "FTBE {} over 50 turns, {f100} over 100", w.ftbe.unwrap());
}

#[test]
fn tracks_are_born_and_die() {
    // The stirred triple plus a point that appears half-way and one with a gap: windows before
    // the newcomer's birth have 3 strands, after it 4; the gap is bridged, and the braid of the
    // three stirred points with an idle far-away fourth is still σ1σ2⁻¹ per period.
    let mut trs = taffy(40, 16);
    let late: Vec<f64> = (0..=160).map(|k| 40.0 + k as f64 * 0.25).collect();
    trs.push(Trajectory { id: 9, xy: late.iter().map(|_| [5.0, 3.0]).collect(), t: late });
    // Remove a run of observations of point 0 in the first period (a gap).
    let keep: Vec<usize> = (0..trs[0].t.len()).filter(|&k| !(3..6).contains(&k)).collect();
    trs[0].t = keep.iter().map(|&k| trs[0].t[k]).collect();
    trs[0].xy = keep.iter().map(|&k| trs[0].xy[k]).collect();
    let r = measure_braid(&trs, &BraidParams { window: Some(20.0), axis: 0.0 }).unwrap();
    assert_eq!(r.windows.iter().map(|w| w.strands).collect::<Vec<_>>(), vec![3, 3, 4, 4]);
    assert_eq!(r.windows[2].ids, vec![0, 1, 2, 9]);
    for w in &r.windows {
        assert_eq!(w.word, repeat(&[1, -2], 10), "window {}", w.index);
        assert!((w.ftbe.unwrap() * 2.0 - golden()).abs() < 0.1);
    }
    assert_eq!(r.measured, 4);
    assert!(r.ftbe_std.unwrap() < 0.1 && (r.ftbe_mean.unwrap() * 2.0 - golden()).abs() < 0.1);
}

#[test]
fn words_from_trajectories_match_their_generators() {
    // Directly through braid_word: two points exchanging clockwise, seen along x.
    let times: Vec<f64> = (0..=8).map(|k| k as f64 / 8.0).collect();
    let pos = |start: f64| times.iter().map(|&t| [(start - PI * t).cos(), (start - PI * t).sin()]).collect();
    let w = braid_word(&times, &[pos(PI), pos(0.0), vec![[5.0, 0.0]; 9]], 0.0);
    assert_eq!(w.generators, vec![1]);
}

#[test]
fn repeated_pair_exchanges_tell_braiding_windows_apart() {
    // Radial expansion (several draws of 10 rays): each pair exchanges at most once — a signed
    // permutation braid, bounded stretch — in every window, though there are exchanges.
    for seed in 1..=8 {
        let mut rng = Rng(seed);
        let trs: Vec<Trajectory> = (0..10)
            .map(|i| {
                let (phi, r0, v) = (2.0 * PI * rng.uniform(), 0.5 + rng.uniform(), 0.1 + rng.uniform());
                let t: Vec<f64> = (0..=400).map(|k| k as f64 * 0.25).collect();
                let xy = t.iter().map(|&s| [(r0 + v * s) * phi.cos(), (r0 + v * s) * phi.sin()]).collect();
                Trajectory { id: i, t, xy }
            })
            .collect();
        let whole = one_window(&trs, 0.0);
        assert!(!whole.word.is_empty() && whole.max_pair_exchanges == 1, "seed {seed}: {:?}", whole.word);
        let r = measure_braid(&trs, &BraidParams { window: Some(10.0), axis: 0.0 }).unwrap();
        assert_eq!(r.windows_repeated, 0, "seed {seed}");
    }
    // Stirring: each pair is exchanged once every 1.5 periods, so k periods give ~2k/3.
    let w = one_window(&taffy(30, 16), 0.0);
    assert_eq!(w.max_pair_exchanges, 20);
    let r = measure_braid(&taffy(20, 16), &BraidParams { window: Some(10.0), axis: 0.0 }).unwrap();
    assert_eq!(r.windows_repeated, 4);
}
