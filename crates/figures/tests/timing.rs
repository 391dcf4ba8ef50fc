//! Timing of the colony pictures at the study's size (25,000 rods), ignored by default:
//! `cargo test --release -p colony-figures --test timing -- --ignored --nocapture`.

use colony_analysis::{Rod, Snapshot};
use colony_figures::maps::{colony_map, Coloring};
use colony_figures::movie::movie_frame;
use colony_render::geom::Rect;
use colony_render::raster;
use std::time::Instant;

/// 25,000 rods of aspect ratio 10 packed in a disc (radius √(N·l·d/π / 0.9)).
fn colony() -> Snapshot {
    let n = 25_000;
    let (l, d) = (0.75, 0.1);
    let r = (n as f64 * l * d / std::f64::consts::PI / 0.9).sqrt();
    let mut rods = Vec::with_capacity(n);
    let mut k = 0u64;
    while rods.len() < n {
        k += 1;
        let u = colony_analysis::alleles::unit_f64(2 * k) * 2.0 - 1.0;
        let v = colony_analysis::alleles::unit_f64(2 * k + 1) * 2.0 - 1.0;
        if u * u + v * v <= 1.0 {
            let (x, y) = (u * r, v * r);
            rods.push(Rod::new(x, y, 0.5 * y.atan2(x) + 0.3 * (x * 0.7).sin(), l));
        }
    }
    Snapshot::new(rods, d, 1.0)
}

#[test]
#[ignore]
fn draw_25k_rods() {
    let s = colony();
    let t = Instant::now();
    let d = colony_map(&s, &Coloring::Orientation, "25k", None, None).unwrap();
    let build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let png = raster::to_png(&d).unwrap();
    let png_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let svg = colony_render::svg::to_svg(&d).unwrap();
    let svg_s = t.elapsed().as_secs_f64();
    println!("fig2a-style map, 25,000 rods, 1080 × 920 px: build {build:.3} s, PNG {png_s:.3} s ({} kB), SVG {svg_s:.3} s ({} kB)", png.len() / 1000, svg.len() / 1000);
    let t = Instant::now();
    let f = movie_frame(&s, Rect::new(-25.0, -25.0, 25.0, 25.0), 640, None).unwrap();
    let img = raster::render_rgba(&f).unwrap();
    println!("movie frame 640 px, 25,000 rods: {:.3} s", t.elapsed().as_secs_f64());
    assert_eq!(img.width, 640);
    assert!(build + png_s < 1.0, "drawing 25,000 rods took {:.2} s", build + png_s);
}
