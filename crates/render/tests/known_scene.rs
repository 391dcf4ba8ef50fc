//! Pixel tests on tiny known scenes, and format checks of PNG and SVG output.

mod common;
use colony_render::geom::Rect;
use colony_render::raster::{render_rgba, to_png};
use colony_render::svg::to_svg;
use colony_render::*;
use common::{decode_png, xml_elements};

/// 100 × 40 px, world [0, 10] × [0, 4] at 10 px per l0: one horizontal rod at (5, 2),
/// length 6, diameter 2 → axis x ∈ [30, 70] px, tips at 20 and 80 px, y ∈ [10, 30] px.
fn one_rod() -> Drawing {
    let mut d = Drawing::new(100, 40, 150.0).unwrap();
    let view = View::fit(Rect::new(0.0, 0.0, 10.0, 4.0), d.bounds()).unwrap();
    assert_eq!(view.scale, 10.0);
    let rods = [RodShape { x: 5.0, y: 2.0, theta: 0.0, length: 6.0 }];
    draw_colony_styled(&mut d, &rods, 2.0, &RodColors::Orientation(ColorMap::Phase), &view, Outline::None).unwrap();
    d
}

#[test]
fn horizontal_rod_is_drawn_where_it_should_be() {
    let img = render_rgba(&one_rod()).unwrap();
    let rod = orientation_color(ColorMap::Phase, 0.0);
    assert_ne!(rod, Color::WHITE);
    let at = |x, y| img.pixel(x, y).unwrap();
    // Body: every pixel whose square lies inside the rectangle part has the θ = 0 colour.
    for x in 30..70 {
        for y in 11..29 {
            assert_eq!(at(x, y), rod, "body pixel ({x}, {y})");
        }
    }
    // Caps: pixel squares inside the semicircle of radius 10 about (70, 20) / (30, 20)...
    for (x, y) in [(77, 19), (72, 12), (78, 20), (21, 20), (27, 12), (70, 11)] {
        assert_eq!(at(x, y), rod, "cap pixel ({x}, {y})");
    }
    // ...and the corners of the bounding rectangle, outside the caps, stay background.
    for (x, y) in [(78, 12), (79, 11), (20, 10), (21, 28), (78, 28)] {
        assert_eq!(at(x, y), Color::WHITE, "corner pixel ({x}, {y})");
    }
    // Background elsewhere: beyond the tips and above/below the rod.
    for (x, y) in [(5, 20), (18, 20), (82, 20), (95, 5), (50, 8), (50, 31), (0, 0), (99, 39)] {
        assert_eq!(at(x, y), Color::WHITE, "background pixel ({x}, {y})");
    }
    // Anti-aliasing: on the cap boundary the rendered coverage follows the exact area
    // fraction of each pixel inside the capsule (brute-force 32 × 32 sub-samples).
    let frac = |c: Color| (255.0 - c.g as f64) / (255.0 - rod.g as f64);
    let inside = |px: f64, py: f64| {
        let sx = px.clamp(30.0, 70.0);
        (px - sx).hypot(py - 20.0) <= 10.0
    };
    let mut partial = 0;
    for x in 60..82u32 {
        for y in 8..32u32 {
            let n = 32;
            let hits = (0..n * n)
                .filter(|k| {
                    inside(x as f64 + ((k % n) as f64 + 0.5) / n as f64, y as f64 + ((k / n) as f64 + 0.5) / n as f64)
                })
                .count();
            let exact = hits as f64 / (n * n) as f64;
            let got = frac(at(x, y));
            assert!((got - exact).abs() < 0.2, "pixel ({x}, {y}): coverage {got:.2}, exact {exact:.2}");
            if exact > 0.2 && exact < 0.8 {
                partial += 1;
                assert!(got > 0.05 && got < 0.95, "pixel ({x}, {y}) not anti-aliased: {got:.2}");
            }
        }
    }
    assert!(partial > 5, "too few boundary pixels checked: {partial}");
    // Total covered area ≈ rectangle 40 × 20 + disc π·10² (anti-aliased coverage sum).
    let cov: f64 = (0..40).flat_map(|y| (0..100).map(move |x| (x, y))).map(|(x, y)| frac(at(x, y))).sum();
    let want = 40.0 * 20.0 + std::f64::consts::PI * 100.0;
    assert!((cov - want).abs() < 0.01 * want, "covered area {cov} vs {want}");
}

#[test]
fn rotated_rod_keeps_length_and_colour() {
    // θ = π/2: same rod turned vertical, coloured with the map at t = 1/2.
    let mut d = Drawing::new(40, 100, 150.0).unwrap();
    let view = View::fit(Rect::new(0.0, 0.0, 4.0, 10.0), d.bounds()).unwrap();
    let rods = [RodShape { x: 2.0, y: 5.0, theta: std::f64::consts::FRAC_PI_2, length: 6.0 }];
    draw_colony_styled(&mut d, &rods, 2.0, &RodColors::Orientation(ColorMap::Phase), &view, Outline::None).unwrap();
    let img = render_rgba(&d).unwrap();
    let c = ColorMap::Phase.at(0.5);
    assert_eq!(img.pixel(20, 22).unwrap(), c);
    assert_eq!(img.pixel(20, 78).unwrap(), c);
    assert_eq!(img.pixel(20, 18).unwrap(), Color::WHITE);
    assert_eq!(img.pixel(20, 82).unwrap(), Color::WHITE);
}

#[test]
fn png_decodes_with_expected_size_and_dpi() {
    let d = Drawing::inches(6.4, 4.8, 150.0).unwrap();
    let (w, h, _, ppm) = decode_png(&to_png(&d).unwrap());
    assert_eq!((w, h), (960, 720));
    assert_eq!(ppm, Some((150.0f64 / 0.0254).round() as u32));
    let (w, h, px, _) = decode_png(&to_png(&one_rod()).unwrap());
    assert_eq!((w, h), (100, 40));
    let rod = orientation_color(ColorMap::Phase, 0.0);
    let i = 4 * (20 * 100 + 50);
    assert_eq!(&px[i..i + 3], &[rod.r, rod.g, rod.b]);
}

#[test]
fn svg_is_well_formed_and_has_the_elements() {
    let mut d = one_rod();
    d.text(geom::pt(5.0, 5.0), "r / l₀ <&>", TextStyle::new(8.0));
    d.stroke(geom::Path::circle(geom::pt(50.0, 20.0), 5.0), StrokeStyle::dashed(Color::BLACK, 1.0, 2.0, 2.0));
    d.push_clip(Rect::new(0.0, 0.0, 50.0, 40.0));
    d.image(
        Rect::new(0.0, 0.0, 10.0, 10.0),
        drawing::Image { width: 1, height: 1, rgba: vec![255, 0, 0, 255], smooth: false },
    )
    .unwrap();
    let s = to_svg(&d).unwrap();
    let names = xml_elements(&s).unwrap_or_else(|e| panic!("{e}\n{s}"));
    assert_eq!(names[0], "svg");
    for want in ["line", "text", "path", "image", "clipPath"] {
        assert!(names.iter().any(|n| n == want), "no <{want}> in\n{s}");
    }
    assert!(s.contains("width=\"0.67in\"") && s.contains("viewBox=\"0 0 100 40\""));
    assert!(s.contains("&lt;&amp;&gt;"));
    let rod = orientation_color(ColorMap::Phase, 0.0).hex();
    assert!(s.contains(&format!("x1=\"30\" y1=\"20\" x2=\"70\" y2=\"20\" stroke=\"{rod}\"")), "{s}");
}

#[test]
fn save_writes_by_extension_and_rejects_unknown() {
    let dir = std::env::temp_dir().join(format!("colony-render-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let d = one_rod();
    d.save_both(dir.join("rod")).unwrap();
    assert!(decode_png(&std::fs::read(dir.join("rod.png")).unwrap()).0 == 100);
    assert!(std::fs::read_to_string(dir.join("rod.svg")).unwrap().starts_with("<?xml"));
    assert!(matches!(d.save(dir.join("rod.bmp")), Err(RenderError::UnknownFormat { .. })));
    assert!(matches!(d.save(dir.join("missing/rod.png")), Err(RenderError::Io { .. })));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn automatic_outline_darkens_the_rim_only() {
    // same scene as one_rod() but with the automatic outline (rod is 20 px wide)
    let mut d = Drawing::new(100, 40, 150.0).unwrap();
    let view = View::fit(Rect::new(0.0, 0.0, 10.0, 4.0), d.bounds()).unwrap();
    let rods = [RodShape { x: 5.0, y: 2.0, theta: 0.0, length: 6.0 }];
    let fill = Color::rgb(200, 100, 50);
    draw_colony(&mut d, &rods, 2.0, &RodColors::PerRod(&[fill]), &view).unwrap();
    let img = render_rgba(&d).unwrap();
    // outline width = 0.16 r = 1.6 px: row 10 (distance 9.5 from the axis) is rim,
    // row 15 (distance 4.5) is interior
    let rim = img.pixel(50, 10).unwrap();
    assert_eq!(img.pixel(50, 15).unwrap(), fill);
    assert!(rim.r < fill.r && rim.g < fill.g && rim.b < fill.b, "rim {rim:?} not darker than {fill:?}");
    assert_eq!(rim, colony_render::raster::outline_mix(fill, Color::rgba(0, 0, 0, 110)));
    let s = to_svg(&d).unwrap();
    assert_eq!(s.matches("<line").count(), 2, "one outline and one fill line per rod");
}
