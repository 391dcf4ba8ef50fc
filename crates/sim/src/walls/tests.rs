//! The wall law against independent answers: the cell–cell law of a ghost cell, the Hertz
//! formula, finite differences of the energy (force) and of the force (Gauss–Newton block).

use super::*;
use crate::contact::hertz_contact;

const D0: f64 = 0.1;

fn law(phi_c: f64) -> ContactLaw {
    ContactLaw { d0: D0, f0_sqrt_d0: 2e6 * D0.sqrt(), phi_c }
}

fn set(w: Wall) -> WallSet {
    WallSet::new(&[w])
}

fn hertz(h: f64) -> f64 {
    law(0.0).f0_sqrt_d0 * h.powf(1.5)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// A line wall is exactly the cell–cell law against a ghost cell whose backbone lies d0/2
/// behind the wall (so the pair's overlap d0 − δ_ghost is the wall overlap d0/2 − δ): force,
/// torque and energy, for tip contacts, tilted side contacts and near-parallel rods (where the
/// blend acts), with and without the blend.
#[test]
fn a_line_wall_is_the_cell_law_of_a_ghost_cell_behind_it() {
    let walls = set(Wall::Line { point: [-3.0, 0.0], direction: [2.0, 0.0] });
    let mut checked = 0;
    for phi_c in [0.0, 0.02] {
        for (k, theta) in
            [std::f64::consts::FRAC_PI_2, 1.2, 0.6, 0.2, 0.03, 0.01, 0.0, -0.005, -0.4].into_iter().enumerate()
        {
            let (l, x) = (0.6 + 0.05 * k as f64, 0.37 - 0.1 * k as f64);
            let half = 0.5 * (l - D0);
            // the lowest backbone point at height 0.05 − 0.004·k: overlap 0.004·k (k = 0: touching exactly)
            let y = 0.05 - 0.004 * k as f64 + half * theta.sin().abs();
            let rod = RodGeom::new(x, y, theta, l, D0);
            let t = walls.cell_term(&rod, law(phi_c));
            let ghost = RodGeom { center: [x, -0.5 * D0], axis: [1.0, 0.0], half_backbone: half + 2.0 };
            let pc = smoothed_contact(&rod, &ghost, law(phi_c).f0_sqrt_d0, D0, phi_c);
            if pc.overlap <= 0.0 {
                assert!(!t.touching(), "theta {theta}");
                continue;
            }
            assert_eq!(t.contacts, 1);
            assert!(close(t.overlap, pc.overlap, 1e-9), "{} vs {}", t.overlap, pc.overlap);
            for q in 0..3 {
                assert!(
                    close(t.f[q], pc.f[q], 1e-8) || (t.f[q] - pc.f[q]).abs() < 1e-9 * pc.f[1].abs(),
                    "theta {theta} coord {q}: {:?} vs {:?}",
                    t.f,
                    pc.f
                );
            }
            assert!(close(t.energy, pc.energy, 1e-8));
            checked += 1;
        }
    }
    assert!(checked >= 14, "{checked}");
}

/// A rod pressed on a wall at overlap h gets exactly the Hertz force F0·√d0·h^{3/2} of two
/// cells at overlap h (hertz_contact of two rods at that overlap), along the wall normal, for
/// every straight kind: line, segment, polygon edge.
#[test]
fn a_rod_pressed_on_a_wall_gets_the_force_of_two_cells_at_the_same_overlap() {
    let h = 0.013;
    // two cells at overlap h: a T-junction, b's tip over a's side
    let a = RodGeom::new(0.0, 0.0, 0.0, 1.0, D0);
    let b = RodGeom::new(0.1, 0.5 - 0.05 + D0 - h, std::f64::consts::FRAC_PI_2, 1.0, D0);
    let cells = hertz_contact(&a, &b, law(0.0).f0_sqrt_d0, D0);
    assert!(close(cells.overlap, h, 1e-12));
    let want = cells.force[1].abs();
    assert!(close(want, hertz(h), 1e-12));
    // the same rod b, standing on walls along y = 0 at the same overlap: its tip (backbone end)
    // at height d0/2 − h
    let rod = RodGeom::new(0.1, 0.45 + 0.5 * D0 - h, std::f64::consts::FRAC_PI_2, 1.0, D0);
    for w in [
        Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] },
        Wall::Segment { a: [-1.0, 0.0], b: [2.0, 0.0] },
        Wall::Polygon { points: vec![[-1.0, -1.0], [2.0, -1.0], [2.0, 0.0], [-1.0, 0.0]] },
    ] {
        let t = set(w.clone()).cell_term(&rod, law(0.0));
        assert_eq!(t.contacts, 1, "{w:?}");
        assert!(close(t.overlap, h, 1e-12), "{w:?}: {}", t.overlap);
        assert!(close(t.f[1], want, 1e-9) && t.f[0].abs() < 1e-9 * want, "{w:?}: {:?} vs {want}", t.f);
        assert!(t.f[2].abs() < 1e-9 * want, "{w:?}: the force points at the centre: {}", t.f[2]);
    }
    // tilted: the torque is the lever arm from the centre to the contact (the lower tip)
    let theta = 1.0f64;
    let (s, c) = theta.sin_cos();
    let half = 0.45;
    let rod = RodGeom::new(0.0, half * s + 0.5 * D0 - h, theta, 1.0, D0);
    let t = set(Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] }).cell_term(&rod, law(0.0));
    assert!(close(t.f[1], hertz(h), 1e-9), "{:?}", t.f);
    assert!(close(t.f[2], cross([-half * c, -half * s], [0.0, hertz(h)]), 1e-9), "{:?}", t.f);
}

/// A circle obstacle of radius d0/2 is a fixed disk-shaped cell (backbone a point) of
/// diameter d0: the same overlap d0 − δ, so exactly the cell–cell contact with it.
#[test]
fn a_circle_of_radius_half_d0_is_a_fixed_disk_cell() {
    let walls = set(Wall::Circle { center: [0.2, 0.1], radius: 0.5 * D0, inside: false });
    let disk = RodGeom::new(0.2, 0.1, 0.0, D0, D0);
    for (x, y, theta) in [(0.2, 0.17, 0.0), (0.5, 0.16, 0.3), (0.25, 0.35, 1.3), (-0.12, 0.12, -0.05)] {
        let rod = RodGeom::new(x, y, theta, 0.7, D0);
        let t = walls.cell_term(&rod, law(0.0));
        let c = hertz_contact(&rod, &disk, law(0.0).f0_sqrt_d0, D0);
        assert!(c.overlap > 0.0 && t.touching(), "{x} {y}: {}", c.overlap);
        assert!(close(t.overlap, c.overlap, 1e-12));
        for (got, want) in [(t.f[0], c.force[0]), (t.f[1], c.force[1]), (t.f[2], c.torque_i)] {
            assert!(close(got, want, 1e-9) || (got - want).abs() < 1e-9 * hertz(c.overlap), "{got} vs {want}");
        }
    }
}

/// Inside a circle a straight rod touches at its ends: each end overlapping by h_e = d0/2 −
/// (R − |e − o|) gets F0·√d0·h_e^{3/2} towards the centre, at the end.
#[test]
fn a_confined_rod_touches_at_its_ends() {
    let (r, o) = (1.0, [0.0, 0.0]);
    let walls = set(Wall::Circle { center: o, radius: r, inside: true });
    // a chord near the rim: both ends overlap by the same amount
    let (l, half) = (1.0, 0.45);
    let y = ((r - 0.5 * D0 + 0.01).powi(2) - half * half).sqrt();
    let t = walls.cell_term(&RodGeom::new(0.0, y, 0.0, l, D0), law(0.0));
    assert_eq!(t.contacts, 2);
    let h = 0.01;
    let e = [half, y];
    let len = e[0].hypot(e[1]);
    assert!(close(t.overlap, h, 1e-9), "{}", t.overlap);
    assert!(close(t.f[1], -2.0 * hertz(h) * y / len, 1e-8) && t.f[0].abs() < 1e-6 * hertz(h), "{:?}", t.f);
    assert!(t.f[2].abs() < 1e-6 * hertz(h));
    // one end out by more: its force alone, with its torque
    let rod = RodGeom::new(0.51, 0.0, 0.0, 1.0, D0);
    let t = walls.cell_term(&rod, law(0.0));
    let h = 0.5 * D0 - (r - (0.51 + half));
    assert_eq!(t.contacts, 1);
    assert!(close(t.f[0], -hertz(h), 1e-12) && t.f[1].abs() < 1e-12 && t.f[2].abs() < 1e-12, "{:?}", t.f);
    // nothing touches a rod well inside
    assert!(!walls.cell_term(&RodGeom::new(0.0, 0.0, 0.4, 1.0, D0), law(0.0)).touching());
}

/// A convex polygon corner is one contact (the vertex's), not one per edge, with the force of
/// the distance to the corner; along an edge the polygon is the line through it.
#[test]
fn a_polygon_corner_is_one_contact() {
    let square = Wall::Polygon { points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] };
    let walls = set(square.clone());
    // a rod pointing at the corner (1, 1) along the diagonal, its tip at distance d0/2 − h
    let h = 0.01;
    let dir = std::f64::consts::FRAC_1_SQRT_2;
    let tip = 1.0 + (0.5 * D0 - h) * dir;
    let rod = RodGeom::new(tip + 0.45 * dir, tip + 0.45 * dir, std::f64::consts::FRAC_PI_4, 1.0, D0);
    let t = walls.cell_term(&rod, law(0.0));
    assert_eq!(t.contacts, 1);
    assert!(close(t.overlap, h, 1e-9));
    assert!(close(t.f[0], hertz(h) * dir, 1e-8) && close(t.f[1], hertz(h) * dir, 1e-8), "{:?}", t.f);
    // the same corner, reversed orientation of the points: the same
    let rev = set(Wall::Polygon { points: vec![[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]] });
    assert_eq!(rev.cell_term(&rod, law(0.0)).f, t.f);
    // beside the middle of the top edge, tilted: the line y = 1
    let rod = RodGeom::new(0.5, 1.0 + 0.3 * 0.4f64.sin() + 0.04, 0.4, 0.7, D0);
    let line = set(Wall::Line { point: [0.0, 1.0], direction: [1.0, 0.0] });
    for phi_c in [0.0, 0.02] {
        let (a, b) = (walls.cell_term(&rod, law(phi_c)), line.cell_term(&rod, law(phi_c)));
        assert!(a.touching());
        for q in 0..3 {
            assert!(close(a.f[q], b.f[q], 1e-9), "{:?} vs {:?}", a.f, b.f);
        }
    }
    assert!(inside_polygon([0.5, 0.5], &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
    assert!(!inside_polygon([1.5, 0.5], &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
}

/// Configurations touching each kind of wall (with the blend where it applies).
fn touching_cases() -> Vec<(WallSet, RodGeom, f64)> {
    vec![
        // line: a tilted tip contact and a near-parallel side contact (blend active)
        (set(Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] }), RodGeom::new(0.1, 0.3, 1.0, 0.8, D0), 0.02),
        (set(Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] }), RodGeom::new(0.1, 0.043, 0.012, 0.8, D0), 0.02),
        (set(Wall::Segment { a: [-1.0, 0.0], b: [0.3, 0.0] }), RodGeom::new(0.62, 0.02, 0.1, 0.7, D0), 0.02),
        (
            set(Wall::Circle { center: [0.0, 0.0], radius: 0.3, inside: false }),
            RodGeom::new(0.2, 0.33, 0.4, 0.8, D0),
            0.02,
        ),
        (
            set(Wall::Circle { center: [0.0, 0.0], radius: 1.0, inside: true }),
            RodGeom::new(0.55, 0.2, 0.5, 0.9, D0),
            0.02,
        ),
        (
            set(Wall::Polygon { points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] }),
            RodGeom::new(1.232, 1.232, 0.7, 0.7, D0),
            0.02,
        ),
    ]
}

fn moved(g: &RodGeom, q: usize, eps: f64) -> RodGeom {
    let mut p = [g.center[0], g.center[1], g.axis[1].atan2(g.axis[0])];
    p[q] += eps;
    let l = 2.0 * g.half_backbone + D0;
    RodGeom::new(p[0], p[1], p[2], l, D0)
}

/// The force and torque are −∇U of the wall energy (central finite differences in x, y, θ).
#[test]
fn wall_forces_are_minus_the_energy_gradient() {
    for (k, (walls, g, phi_c)) in touching_cases().into_iter().enumerate() {
        let t = walls.cell_term(&g, law(phi_c));
        assert!(t.touching(), "case {k}");
        let eps = 1e-8;
        for q in 0..3 {
            let e = |s: f64| walls.cell_term(&moved(&g, q, s * eps), law(phi_c)).energy;
            let fd = -(e(1.0) - e(-1.0)) / (2.0 * eps);
            assert!((fd - t.f[q]).abs() < 1e-5 * t.force.max(1e-3), "case {k} coord {q}: fd {fd} vs {}", t.f[q]);
        }
    }
}

/// The Gauss–Newton block Σ u''·∇h∇hᵀ is the finite-difference Hessian −∂F/∂q less the
/// distance curvature u'·∇²h, which the solver drops (both from finite differences of the
/// force and of the overlap, at a single contact).
#[test]
fn the_gauss_newton_block_is_the_hessian_less_the_distance_curvature() {
    let phi_c = 0.0;
    for (k, (walls, g, _)) in touching_cases().into_iter().enumerate() {
        let t = walls.cell_term(&g, law(phi_c));
        if t.contacts != 1 {
            continue;
        }
        let eps = 1e-7;
        let at = |q: usize, s: f64| walls.cell_term(&moved(&g, q, s * eps), law(phi_c));
        let up = t.force; // u'(h): the one contact's force magnitude
        let idx = |a: usize, b: usize| match (a.min(b), a.max(b)) {
            (0, 0) => 0,
            (0, 1) => 1,
            (0, 2) => 2,
            (1, 1) => 3,
            (1, 2) => 4,
            _ => 5,
        };
        for a in 0..3 {
            for b in a..3 {
                let hess = -(at(b, 1.0).f[a] - at(b, -1.0).f[a]) / (2.0 * eps);
                // ∂²h/∂q_a∂q_b by differences of the overlap
                let h = |sa: f64, sb: f64| {
                    let mut p = [g.center[0], g.center[1], g.axis[1].atan2(g.axis[0])];
                    p[a] += sa * eps;
                    p[b] += sb * eps;
                    let r = RodGeom::new(p[0], p[1], p[2], 2.0 * g.half_backbone + D0, D0);
                    walls.cell_term(&r, law(phi_c)).overlap
                };
                let d2h = (h(1.0, 1.0) - h(1.0, -1.0) - h(-1.0, 1.0) + h(-1.0, -1.0)) / (4.0 * eps * eps);
                let gn = hess - up * d2h;
                let scale = t.block[0].abs().max(t.block[3].abs()).max(t.block[5].abs());
                assert!(
                    (gn - t.block[idx(a, b)]).abs() < 2e-3 * scale,
                    "case {k} ({a},{b}): hessian {hess} − u'·h'' {} = {gn} vs block {}",
                    up * d2h,
                    t.block[idx(a, b)]
                );
            }
        }
    }
}

/// The bounding-box cull changes nothing: every piece evaluated gives the same term.
#[test]
fn the_cull_skips_only_pieces_out_of_reach() {
    let walls = WallSet::new(&[
        Wall::Segment { a: [2.0, 2.0], b: [3.0, 2.0] },
        Wall::Circle { center: [-2.0, 0.0], radius: 0.5, inside: false },
        Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] },
    ]);
    let rod = RodGeom::new(0.0, 0.3, 1.0, 0.8, D0);
    let mut all = WallTerm::default();
    for p in &walls.pieces {
        piece_contact(&rod, &p.shape, p.wall, law(0.02), &mut all);
    }
    assert_eq!(walls.cell_term(&rod, law(0.02)), all);
    assert_eq!(all.contacts, 1);
    assert_eq!(all.wall, 2);
}

/// A wall table in a config: parsed into the parameters, round-tripping through JSON (run.json,
/// the parameter hash) and bincode (the checkpoint); errors name `walls[k].key`; the help lists it.
#[test]
fn a_wall_table_parses_validates_and_round_trips() {
    use crate::params::{Params, FIELDS};
    let text = "aspect_ratio = 5\n[[walls]]\nkind = \"line\"\npoint = [0, -1]\ndirection = [1, 0]\n\
                [[walls]]\nkind = \"circle\"\ncenter = [3, 0]\nradius = 0.5\n\
                [[walls]]\nkind = \"polygon\"\npoints = [[5, 5], [6, 5], [6, 6]]\n\
                [[walls]]\nkind = \"segment\"\na = [-3, 1]\nb = [3, 1]\n";
    let p = Params::from_toml_str(text).unwrap();
    assert_eq!(p.walls.len(), 4);
    assert_eq!(p.walls[1], Wall::Circle { center: [3.0, 0.0], radius: 0.5, inside: false });
    let json = serde_json::to_string(&p).unwrap();
    assert_eq!(serde_json::from_str::<Params>(&json).unwrap(), p);
    assert_eq!(bincode::deserialize::<Params>(&bincode::serialize(&p).unwrap()).unwrap(), p);
    // the walls are in the parameter hash
    assert_ne!(
        colony_format::run_json::params_hash(&p),
        colony_format::run_json::params_hash(&Params { walls: vec![], ..p.clone() })
    );
    assert!(FIELDS.iter().any(|f| f.name == "walls"));
    for (text, needle) in [
        ("[[walls]]\nkind = \"polygon\"\npoints = [[0, 0], [1, 0]]", "`walls[0].points`: 2 points"),
        ("[[walls]]\nkind = \"polygon\"\npoints = [[0, 0], [1, 0], [2, 0]]", "`walls[0].points`"),
        ("[[walls]]\nkind = \"line\"\npoint = [0, 0]\ndirection = [1, 0]\n[[walls]]\nkind = \"line\"\npoint = [0, 0.05]\ndirection = [-2, 0]", "`walls[1]`: 0.05 l0 from walls[0]"),
        ("[[walls]]\nkind = \"circle\"\ncenter = [0, 0]", "`walls[0].radius`"),
        ("[[walls]]\nkind = \"circle\"\ncenter = [0, 0]\nradius = 1\ninside = 1", "`walls[0].inside`"),
    ] {
        let e = Params::from_toml_str(text).unwrap_err().to_string();
        assert!(e.contains(needle), "{text}: {e}");
    }
    // parallel walls that do not face each other, or are far enough apart, are fine
    Params::from_toml_str("[[walls]]\nkind = \"segment\"\na = [0, 0]\nb = [1, 0]\n[[walls]]\nkind = \"segment\"\na = [2, 0.05]\nb = [3, 0.05]").unwrap();
    Params::from_toml_str("[[walls]]\nkind = \"line\"\npoint = [0, 0]\ndirection = [1, 0]\n[[walls]]\nkind = \"line\"\npoint = [0, 0.1]\ndirection = [1, 0]").unwrap();
}

/// The signed line: a rod moved straight through a line wall sees its overlap rise as
/// d0/2 − s (s the signed distance of its deepest backbone point) all the way, the energy
/// rising with it, and the force always towards its own side — the barrier has no top to
/// tunnel over (the unsigned distance peaked at d0/2 and pushed the rod on beyond it).
#[test]
fn a_rod_pushed_through_a_line_meets_a_rising_barrier() {
    // the rods' side is +y (they lie above the line)
    let walls = WallSet::facing(&[Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] }], &[[0.0, 1.0]]);
    for theta in [std::f64::consts::FRAC_PI_2, 0.7, 0.0] {
        let (l, half) = (0.5, 0.5 * (0.5 - D0));
        let mut last = 0.0;
        for k in 0..60 {
            // the lowest backbone point from 0.04 above the line to 0.2 below it
            let s = 0.04 - 0.004 * k as f64;
            let rod = RodGeom::new(0.3, s + half * theta.sin().abs(), theta, l, D0);
            let t = walls.cell_term(&rod, law(0.02));
            let want = 0.5 * D0 - s;
            assert!(close(t.overlap, want, 1e-9), "theta {theta}, s {s}: {} vs {want}", t.overlap);
            assert!(t.energy > last, "theta {theta}, s {s}: energy {} after {last}", t.energy);
            assert!(t.f[1] > 0.0, "theta {theta}, s {s}: force {:?}", t.f);
            assert!(close(t.f[1], hertz(want), 1e-6) || theta == 0.0, "{} vs {}", t.f[1], hertz(want));
            last = t.energy;
        }
    }
    // seen from the other side the same line is the mirror image
    let below =
        WallSet::facing(&[Wall::Line { point: [0.0, 0.0], direction: [1.0, 0.0] }], &[[0.0, -1.0], [2.0, -3.0]]);
    let rod = RodGeom::new(0.3, 0.02, 0.0, 0.5, D0);
    let t = below.cell_term(&rod, law(0.02));
    assert!(close(t.overlap, 0.07, 1e-9) && t.f[1] < 0.0, "{t:?}");
}

/// The side of a line is where most cells lie; founders on both sides are named.
#[test]
fn a_line_faces_the_majority_and_founders_on_both_sides_are_found() {
    let line = [Wall::Line { point: [0.0, 1.0], direction: [0.0, 2.0] }];
    // direction +y: the left is −x
    let w = WallSet::facing(&line, &[[2.0, 0.0], [3.0, 5.0], [-1.0, 0.0]]);
    assert_eq!(w.split_by_a_line(&[[2.0, 0.0], [3.0, 5.0]]), None);
    assert_eq!(w.split_by_a_line(&[[2.0, 0.0], [3.0, 5.0], [-1.0, 0.0]]), Some((0, 2, 1)));
    // a centre on the line counts as the wrong side
    assert_eq!(w.split_by_a_line(&[[0.0, 7.0]]), Some((0, 0, 1)));
    let rod = RodGeom::new(0.04, 0.0, 0.0, 0.3, D0);
    // on the +x side, 0.04 − 0.1 from the line's surface... its left end is at x = −0.06
    let t = w.cell_term(&rod, law(0.0));
    assert!(close(t.overlap, 0.5 * D0 + 0.06, 1e-9) && t.f[0] > 0.0, "{t:?}");
    // the default side is the left
    assert!(WallSet::new(&line).cell_term(&rod, law(0.0)).f[0] < 0.0);
}

/// The signed polygon: a rod end inside a square overlaps by d0/2 + its distance to the
/// boundary and is pushed towards the nearest edge; a rod cutting a corner with both ends
/// outside touches the corner it has passed at d0/2 + the corner's distance to the backbone,
/// pushed towards it; and the energy rises all the way in.
#[test]
fn a_rod_reaching_into_a_polygon_meets_a_rising_barrier() {
    let square = WallSet::new(&[Wall::Polygon { points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] }]);
    // vertical rod, its lower end 0.03 inside the top edge at x = 0.5
    let half = 0.2;
    let rod = RodGeom::new(0.5, 0.97 + half, std::f64::consts::FRAC_PI_2, 2.0 * half + D0, D0);
    let t = square.cell_term(&rod, law(0.02));
    assert_eq!(t.contacts, 1);
    assert!(close(t.overlap, 0.5 * D0 + 0.03, 1e-9), "{t:?}");
    assert!(close(t.f[1], hertz(0.08), 1e-9) && t.f[0].abs() < 1e-9 * t.f[1], "{t:?}");
    // the energy rises as the end goes in, from outside (ordinary edge contact) to 0.3 deep
    let mut last = 0.0;
    for k in 0..40 {
        let y = 1.04 - 0.0085 * k as f64;
        let t = square.cell_term(&RodGeom::new(0.5, y + half, 1.4, 2.0 * half + D0, D0), law(0.02));
        assert!(t.energy > last && t.f[1] > 0.0, "k {k}: {t:?}");
        last = t.energy;
    }
    // a horizontal rod cutting the corner (1, 1) at 0.02 below it, both ends outside: tilted by
    // 45° so the backbone passes 0.02 inside the corner
    let a = std::f64::consts::FRAC_PI_4;
    let (cx, cy) = (1.0 - 0.02 * a.cos(), 1.0 - 0.02 * a.sin());
    let rod = RodGeom::new(cx, cy, -a, 2.0 * 0.3 + D0, D0);
    let t = square.cell_term(&rod, law(0.0));
    assert_eq!(t.contacts, 1, "{t:?}");
    assert!(close(t.overlap, 0.5 * D0 + 0.02, 1e-9), "{t:?}");
    assert!(t.f[0] > 0.0 && close(t.f[0], t.f[1], 1e-9), "{t:?}");
}
