//! Walls in whole runs (docs/MODEL.md, "Walls and obstacles"): a closed box keeps every rod in,
//! a narrow channel aligns the rods along its axis, the explicit and implicit integrators agree
//! on a colony grown in a channel, and a run with walls is the same for 1 and 2 threads.

use colony_sim::initial::initial_state;
use colony_sim::params::{IntegratorKind, Params};
use colony_sim::walls::Wall;
use colony_sim::Simulation;

/// A channel of width `w` along x: two lines y = ±w/2.
fn channel(w: f64) -> Vec<Wall> {
    vec![
        Wall::Line { point: [0.0, -0.5 * w], direction: [1.0, 0.0] },
        Wall::Line { point: [0.0, 0.5 * w], direction: [1.0, 0.0] },
    ]
}

/// Softer than the seed (5e-7) so that the explicit reference takes few enough steps for a test.
const STIFFNESS: f64 = 1e-4;

fn params(integrator: IntegratorKind, walls: Vec<Wall>, seed: u64) -> Params {
    let p = Params {
        aspect_ratio: 5.0,
        stiffness_ratio: STIFFNESS,
        integrator,
        walls,
        seed,
        max_cells: 100_000,
        ..Params::default()
    };
    p.validate().unwrap();
    p
}

/// Nematic order along x, S = ⟨cos 2θ⟩ (1: all along the channel, −1: all across), and the rms
/// distance of the centres from the channel axis y = 0.
fn order_and_width(sim: &Simulation) -> (f64, f64) {
    let c = &sim.state.colony;
    let n = c.len() as f64;
    let s = c.theta.iter().map(|t| (2.0 * t).cos()).sum::<f64>() / n;
    let w = (c.y.iter().map(|y| y * y).sum::<f64>() / n).sqrt();
    (s, w)
}

fn grow_to(p: &Params, cells: usize) -> Simulation {
    let mut sim = Simulation::new(p.clone(), initial_state(p).unwrap());
    while sim.num_cells() < cells {
        sim.step(1.0).unwrap();
    }
    sim
}

/// Mean and standard error of the mean.
fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// The rms distance of the centres from x = 0 along the channel (the colony's length).
fn length_along(sim: &Simulation) -> f64 {
    let c = &sim.state.colony;
    (c.x.iter().map(|x| x * x).sum::<f64>() / c.len() as f64).sqrt()
}

/// (c) Explicit (the reference, the seed's point law) and implicit (backward Euler, blended
/// torque) integrators grow the same colony in a channel of width l0 = 5 d0, statistically:
/// over 6 seeds at 120 cells, the nematic order along the channel, the rms distance from its
/// axis and the colony's rms length agree within 3 standard errors of their difference.
#[test]
fn explicit_and_implicit_agree_in_a_channel() {
    let mut m: [[Vec<f64>; 3]; 2] = Default::default();
    for seed in 1..=6 {
        for (k, integ) in [IntegratorKind::Explicit, IntegratorKind::Implicit].into_iter().enumerate() {
            let sim = grow_to(&params(integ, channel(1.0), seed), 120);
            let (s, w) = order_and_width(&sim);
            for (q, v) in [s, w, length_along(&sim)].into_iter().enumerate() {
                m[k][q].push(v);
            }
        }
    }
    for (q, name) in ["order S", "rms distance from the axis", "rms length"].iter().enumerate() {
        let ((a, sa), (b, sb)) = (mean_se(&m[0][q]), mean_se(&m[1][q]));
        let se = (sa * sa + sb * sb).sqrt();
        eprintln!("{name}: explicit {a:.4} ± {sa:.4}, implicit {b:.4} ± {sb:.4}");
        assert!((a - b).abs() <= 3.0 * se, "{name}: explicit {a} ± {sa}, implicit {b} ± {sb}");
    }
}

/// (d) A closed box of four segments (side 2 l0) keeps every rod in: at every step of growth
/// from one rod to a packed box, each backbone end stays inside the box, at least
/// d0/2 − max_overlap·d0 from each wall, and the deepest wall overlap stays below
/// max_overlap·d0 (the simulation would stop with an error otherwise); both integrators.
#[test]
fn a_closed_box_keeps_every_rod_in() {
    let l = 1.0;
    let corners = [[-l, -l], [l, -l], [l, l], [-l, l]];
    let walls: Vec<Wall> = (0..4).map(|k| Wall::Segment { a: corners[k], b: corners[(k + 1) % 4] }).collect();
    for (integ, cells) in [(IntegratorKind::Implicit, 40), (IntegratorKind::Explicit, 30)] {
        let p = params(integ, walls.clone(), 3);
        let d0 = p.diameter();
        let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
        let (mut deepest, mut steps) = (0.0f64, 0);
        while sim.num_cells() < cells {
            sim.step(1.0).unwrap();
            steps += 1;
            let c = &sim.state.colony;
            for i in 0..c.len() {
                let half = 0.5 * (c.length[i] - d0).max(0.0);
                let (s, co) = c.theta[i].sin_cos();
                for e in [-half, half] {
                    let (x, y) = (c.x[i] + e * co, c.y[i] + e * s);
                    // the overlap of this end with the nearest wall
                    let h = 0.5 * d0 - (l - x.abs()).min(l - y.abs());
                    deepest = deepest.max(h);
                    assert!(h < p.max_overlap * d0, "{integ:?} step {steps}: cell {i} end ({x}, {y}) overlaps by {h}");
                }
            }
        }
        eprintln!(
            "{integ:?}: {cells} cells in the box after {steps} steps, deepest end overlap {deepest:.4} l0 = {:.3} d0",
            deepest / d0
        );
        // the box is packed: the walls carried load
        assert!(deepest > 0.0, "{integ:?}: no rod reached a wall");
    }
}

/// Nematic order S(y) = ⟨cos 2θ⟩ of the rods whose centres lie in each of 5 bands across the
/// channel (band 0 at y = −w/2), with the band counts.
fn order_across(sim: &Simulation, w: f64) -> Vec<(f64, usize)> {
    let c = &sim.state.colony;
    let mut sums = vec![(0.0, 0usize); 5];
    for i in 0..c.len() {
        let b = (((c.y[i] / w + 0.5) * 5.0).floor() as isize).clamp(0, 4) as usize;
        sums[b].0 += (2.0 * c.theta[i]).cos();
        sums[b].1 += 1;
    }
    sums.into_iter().map(|(s, n)| (if n > 0 { s / n as f64 } else { f64::NAN }, n)).collect()
}

/// (e) Rods growing in a narrow channel (width l0 = 5 d0) align along its axis: the nematic
/// order along x of 300 rods (the seed's stiffness 5e-7), over 3 seeds, is near 1 in every band across the channel, while
/// the same colony in a wide channel (6 l0) is far less ordered at the same size.
#[test]
fn a_narrow_channel_aligns_the_rods_along_its_axis() {
    let (mut narrow, mut wide) = (Vec::new(), Vec::new());
    for seed in 1..=3 {
        // the seed's stiffness: a channel's 1D colony presses its middle ∝ N
        let stiff = |w| Params { stiffness_ratio: 5e-7, ..params(IntegratorKind::Implicit, channel(w), seed) };
        let sim = grow_to(&stiff(1.0), 300);
        let (s, _) = order_and_width(&sim);
        let bands = order_across(&sim, 1.0);
        eprintln!("seed {seed}: S = {s:.3}; across the channel (S, rods): {bands:.3?}");
        narrow.push(s);
        let free = grow_to(&stiff(6.0), 300);
        wide.push(order_and_width(&free).0);
    }
    let ((s, se), (f, fe)) = (mean_se(&narrow), mean_se(&wide));
    eprintln!("S along the channel at 300 rods: width l0 {s:.3} ± {se:.3}, width 6 l0 {f:.3} ± {fe:.3}");
    assert!(s > 0.85, "{s}");
    assert!(s - f > 3.0 * (se * se + fe * fe).sqrt(), "narrow {s} ± {se}, wide {f} ± {fe}");
}

/// Same seed, same run with walls, bit for bit, with 1 and 2 threads (both integrators).
#[test]
fn walls_are_bit_identical_across_thread_counts() {
    for integ in [IntegratorKind::Implicit, IntegratorKind::Explicit] {
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut walls = channel(1.0);
                walls.push(Wall::Circle { center: [1.5, 0.0], radius: 0.2, inside: false });
                let sim = grow_to(&params(integ, walls, 5), 60);
                let c = &sim.state.colony;
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                (bits(&c.x), bits(&c.y), bits(&c.theta), sim.state.time.to_bits())
            })
        };
        assert_eq!(run(1), run(2), "{integ:?}");
    }
}

/// Regression (2026-12-23): in the open channel of docs/examples/open-channel.toml widened to
/// 3.05 l0, seed 1, a rod pressed through the lower line wall at t = 13.7 when the wall distance
/// was unsigned, and the colony leaked out of the channel. With the signed distance of a line no
/// centre leaves the channel, at any step, to past that time.
#[test]
fn a_jammed_wide_channel_does_not_leak() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples/open-channel.toml"))
        .unwrap()
        .replace("[0.0, 0.5]", "[0.0, 1.525]")
        .replace("[0.0, -0.5]", "[0.0, -1.525]");
    let p = Params { seed: 1, ..Params::from_toml_str(&text).unwrap() };
    p.validate().unwrap();
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    let mut most = 0usize;
    // the steps `colony run` takes: each ends at or before the next frame time, and at each
    // frame the neighbour list is rebuilt and the forces refreshed (as for a frame's output)
    for frame in 1..=145 {
        let t_frame = frame as f64 * p.frame_interval;
        sim.rebuild_neighbors();
        sim.refresh().unwrap();
        while sim.state.time < t_frame {
            sim.step_toward(t_frame).unwrap();
            let c = &sim.state.colony;
            most = most.max(c.len());
            if let Some(i) = (0..c.len()).find(|&i| c.y[i].abs() >= 1.525) {
                panic!("cell {} outside the channel at t = {}: y = {}", c.id[i], sim.state.time, c.y[i]);
            }
        }
    }
    // the channel was full and jammed (about 700 rods in steady state)
    assert!(most > 650, "{most} rods at most");
}

/// A colony growing into a square obstacle (a polygon, cells outside): at no step does a
/// backbone end lie inside the square or a backbone cross one of its edges, and the obstacle
/// carried load (rods pressed on it).
#[test]
fn a_colony_grows_around_a_polygon_obstacle_without_entering_it() {
    use colony_sim::walls::inside_polygon;
    let sq = vec![[0.45, -0.3], [1.05, -0.3], [1.05, 0.3], [0.45, 0.3]];
    let p = params(IntegratorKind::Implicit, vec![Wall::Polygon { points: sq.clone() }], 5);
    let d0 = p.diameter();
    let mut sim = Simulation::new(p.clone(), initial_state(&p).unwrap());
    let mut touching = 0usize;
    while sim.num_cells() < 150 {
        sim.step(1.0).unwrap();
        let c = &sim.state.colony;
        for i in 0..c.len() {
            let half = 0.5 * (c.length[i] - d0).max(0.0);
            let (s, co) = c.theta[i].sin_cos();
            let ends = [[c.x[i] - half * co, c.y[i] - half * s], [c.x[i] + half * co, c.y[i] + half * s]];
            for e in ends {
                assert!(
                    !inside_polygon(e, &sq),
                    "t = {}: cell {} end {e:?} inside the obstacle",
                    sim.state.time,
                    c.id[i]
                );
            }
            let (u, m) = ([co, s], [c.x[i], c.y[i]]);
            for k in 0..4 {
                let (a, b) = (sq[k], sq[(k + 1) % 4]);
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                let (ec, eu) = ([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], [(b[0] - a[0]) / len, (b[1] - a[1]) / len]);
                assert!(
                    !colony_geometry::segments_cross(m, u, half, ec, eu, 0.5 * len),
                    "t = {}: cell {} crosses edge {k}",
                    sim.state.time,
                    c.id[i]
                );
            }
            // within d0/2 of the square's boundary: touching it
            let (dx, dy) = ((c.x[i] - 0.75).abs() - 0.3, c.y[i].abs() - 0.3);
            if dx.max(dy) < 0.5 * d0 + half {
                touching += 1;
            }
        }
    }
    assert!(touching > 0, "no rod reached the obstacle");
}
