//! Drawing 25,000 rods must take well under a second per frame (issue 5).
//! Ignored by default (timing on a shared machine is noisy); run with
//! `cargo test --release -p colony-render --test timing -- --ignored --nocapture`.

use colony_render::geom::Rect;
use colony_render::*;
use std::time::Instant;

#[test]
#[ignore]
fn twenty_five_thousand_rods_well_under_a_second() {
    // deterministic pseudo-random rods in a disc of radius 39 l0 (LCG, Numerical Recipes)
    let mut s: u64 = 12345;
    let mut u = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let rods: Vec<RodShape> = (0..25_000)
        .map(|_| {
            let (r, p) = (39.0 * u().sqrt(), std::f64::consts::TAU * u());
            RodShape { x: r * p.cos(), y: r * p.sin(), theta: std::f64::consts::PI * u(), length: 1.0 + u() }
        })
        .collect();
    let mut best = f64::MAX;
    for _ in 0..3 {
        let t = Instant::now();
        let mut d = Drawing::new(960, 960, 150.0).unwrap();
        let view = View::fit(Rect::new(-40.0, -40.0, 40.0, 40.0), d.bounds()).unwrap();
        draw_colony(&mut d, &rods, 0.1, &RodColors::Orientation(ColorMap::Phase), &view).unwrap();
        let img = raster::render_rgba(&d).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        assert!(img.data.chunks_exact(4).any(|p| p[0] != 255));
    }
    println!("25,000 rods, 960 × 960 px: {:.1} ms", best * 1e3);
    assert!(best < 0.5, "drawing 25,000 rods took {best:.3} s");
}
