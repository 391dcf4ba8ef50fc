//! Time drawing and rasterising 25,000 rods into a 960 × 960 px frame.
//! Run: `cargo run --release -p colony-render --example time_colony`

mod synth;
use colony_render::{colony_bounds, draw_colony, raster, ColorMap, Drawing, RodColors, View};
use std::time::Instant;

fn main() -> Result<(), colony_render::RenderError> {
    let n = 25_000;
    // area per rod ≈ 1.5 × 0.1 / packing 0.8 → disc radius ≈ sqrt(n · 0.19 / π)
    let radius = (n as f64 * 0.19 / std::f64::consts::PI).sqrt();
    let rods = synth::random_rods(n, radius, 7);
    for (label, side) in [("960 px", 960u32), ("1920 px", 1920)] {
        let mut best = f64::MAX;
        let mut best_encode = f64::MAX;
        let mut build = f64::MAX;
        for _ in 0..5 {
            let t0 = Instant::now();
            let mut d = Drawing::new(side, side, 150.0)?;
            let view = View::fit(colony_bounds(&rods, 0.1).unwrap(), d.bounds())?;
            draw_colony(&mut d, &rods, 0.1, &RodColors::Orientation(ColorMap::Phase), &view)?;
            let tb = Instant::now();
            let img = raster::render_rgba(&d)?;
            build = build.min((tb - t0).as_secs_f64());
            let t1 = Instant::now();
            let png = raster::encode_png(&img, 150.0)?;
            let t2 = Instant::now();
            best = best.min((t1 - t0).as_secs_f64());
            best_encode = best_encode.min((t2 - t1).as_secs_f64());
            std::hint::black_box(png);
        }
        println!(
            "{n} rods, {label} square: draw+rasterise {:.1} ms (of which building the call list {:.1} ms), PNG encode {:.1} ms (best of 5)",
            best * 1e3,
            build * 1e3,
            best_encode * 1e3
        );
    }
    Ok(())
}
