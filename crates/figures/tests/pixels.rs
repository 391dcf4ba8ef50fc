//! Pixel test on a tiny known scene: one horizontal rod is drawn where it should be, in
//! the colour of θ = 0 of the cyclic orientation map.

use colony_analysis::{Rod, Snapshot};
use colony_figures::movie::movie_frame;
use colony_figures::style::ORIENTATION_MAP;
use colony_render::geom::Rect;
use colony_render::{orientation_color, raster, Color};

#[test]
fn one_horizontal_rod_in_the_colour_of_theta_zero() {
    // rod: centre (0, 0), θ = 0, tip to tip 1, diameter 0.2; view [−1, 1]²
    let snap = Snapshot::new(vec![Rod::new(0.0, 0.0, 0.0, 1.0)], 0.2, 0.0);
    let d = movie_frame(&snap, Rect::new(-1.0, -1.0, 1.0, 1.0), 400, None).unwrap();
    let img = raster::render_rgba(&d).unwrap();
    // View::fit maps the world square into the area below a 14 pt strip (100 dpi:
    // 14 pt = 19.4 px) with 4 px margins: scale = min(392, 400 − 19.44 − 4)/2 px per l0
    let top = 14.0 * 100.0 / 72.0;
    let (x0, y0, x1, y1) = (4.0, top, 396.0, 396.0);
    let scale = ((x1 - x0) / 2.0f64).min((y1 - y0) / 2.0);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let px = |x: f64, y: f64| img.pixel((cx + x * scale) as u32, (cy - y * scale) as u32).unwrap();
    let want = orientation_color(ORIENTATION_MAP, 0.0);
    let close = |a: Color, b: Color| {
        (a.r as i32 - b.r as i32).abs() <= 6
            && (a.g as i32 - b.g as i32).abs() <= 6
            && (a.b as i32 - b.b as i32).abs() <= 6
    };
    // inside: the centre and points along the axis up to 0.4 l0 (cap starts at 0.4)
    for x in [-0.4, -0.2, 0.0, 0.2, 0.4] {
        assert!(close(px(x, 0.0), want), "at x = {x}: {:?} vs {:?}", px(x, 0.0), want);
    }
    // outside: beyond the tips (|x| > 0.5) and above/below the body (|y| > 0.1)
    for (x, y) in [(0.56, 0.0), (-0.56, 0.0), (0.0, 0.14), (0.0, -0.14), (0.3, 0.2)] {
        assert_eq!(px(x, y), Color::WHITE, "at ({x}, {y})");
    }
    // a vertical rod has the colour of θ = π/2, which differs
    let snap = Snapshot::new(vec![Rod::new(0.0, 0.0, std::f64::consts::FRAC_PI_2, 1.0)], 0.2, 0.0);
    let img2 = raster::render_rgba(&movie_frame(&snap, Rect::new(-1.0, -1.0, 1.0, 1.0), 400, None).unwrap()).unwrap();
    let c = img2.pixel(cx as u32, (cy - 0.3 * scale) as u32).unwrap();
    assert!(close(c, orientation_color(ORIENTATION_MAP, std::f64::consts::FRAC_PI_2)));
    assert!(!close(c, want));
}
