//! Plot layer: coordinate mapping, series placement in pixels, layout (no clipped or
//! overlapping text) and input validation.

mod common;
use colony_render::drawing::Item;
use colony_render::geom::{Rect, Seg};
use colony_render::plot::*;
use colony_render::raster::render_rgba;
use colony_render::svg::to_svg;
use colony_render::text::text_path;
use colony_render::*;

fn fig() -> Drawing {
    Drawing::inches(6.4, 4.8, 150.0).unwrap()
}

/// Bounding boxes of all text drawn, from the embedded font's glyph outlines.
fn text_boxes(d: &Drawing) -> Vec<(String, Rect)> {
    let mut out = Vec::new();
    for el in &d.elements {
        if let Item::Text { pos, text, style } = &el.item {
            let p = text_path(text, *pos, style);
            let mut b = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
            for s in &p.segs {
                if let Seg::MoveTo(q) | Seg::LineTo(q) | Seg::CubicTo(_, _, q) = *s {
                    b = (b.0.min(q.x), b.1.min(q.y), b.2.max(q.x), b.3.max(q.y));
                }
            }
            if b.0 <= b.2 {
                out.push((text.clone(), Rect::new(b.0, b.1, b.2, b.3)));
            }
        }
    }
    out
}

fn overlap(a: &Rect, b: &Rect) -> bool {
    a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1
}

#[test]
fn frame_maps_limits_to_plot_corners() {
    let mut d = fig();
    let ax = Axes::new().xlim(-1.0, 3.0).ylim(10.0, 20.0).xlabel("r / l₀").ylabel("g(r)");
    let f = ax.render_full(&mut d).unwrap();
    let (a, b) = (f.to_px(-1.0, 10.0), f.to_px(3.0, 20.0));
    for (got, want) in [(a.x, f.plot.x0), (a.y, f.plot.y1), (b.x, f.plot.x1), (b.y, f.plot.y0)] {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
    let m = f.to_px(1.0, 15.0);
    assert!((m.x - f.plot.center().x).abs() < 1e-9 && (m.y - f.plot.center().y).abs() < 1e-9);
    // log axes: one decade is the same pixel distance everywhere
    let mut d = fig();
    let f = Axes::new().log_x().log_y().xlim(0.01, 100.0).ylim(1.0, 1e4).render_full(&mut d).unwrap();
    let dx1 = f.to_px(1.0, 1.0).x - f.to_px(0.1, 1.0).x;
    let dx2 = f.to_px(100.0, 1.0).x - f.to_px(10.0, 1.0).x;
    assert!((dx1 - dx2).abs() < 1e-9 && (dx1 - f.plot.width() / 4.0).abs() < 1e-9);
}

#[test]
fn text_is_inside_the_figure_and_tick_labels_do_not_overlap() {
    for ax in [
        Axes::new()
            .xlabel("t g / l₀")
            .ylabel("mean speed ⟨|v|⟩ / (l₀ g)")
            .title("a title")
            .xlim(0.0, 1234.0)
            .ylim(-0.001, 0.004),
        Axes::new().log_x().log_y().xlabel("Δt g").ylabel("MSD / l₀²").xlim(1e-3, 1e3).ylim(1e-5, 1e2),
    ] {
        let mut d = fig();
        let mut ax = ax;
        ax.line(&[1.0, 2.0], &[1e-3, 2e-3], LineSpec::new(Color::BLACK).label("a long legend label")).unwrap();
        let area = d.bounds();
        let f = ax.render(&mut d, area).unwrap();
        let boxes = text_boxes(&d);
        assert!(boxes.len() > 8);
        let inside = d.bounds().inset(-0.5, -0.5, -0.5, -0.5);
        for (t, b) in &boxes {
            assert!(
                inside.contains(geom::pt(b.x0, b.y0)) && inside.contains(geom::pt(b.x1, b.y1)),
                "{t:?} clipped: {b:?}"
            );
        }
        // tick labels: those below the plot must not overlap one another
        let below: Vec<&Rect> =
            boxes.iter().map(|(_, b)| b).filter(|b| b.y0 > f.plot.y1 && b.y1 < f.plot.y1 + 40.0).collect();
        for i in 0..below.len() {
            for j in i + 1..below.len() {
                assert!(!overlap(below[i], below[j]), "x tick labels overlap: {:?} {:?}", below[i], below[j]);
            }
        }
        // y label is left of every y tick label
        let ylabel = boxes.iter().find(|(t, _)| t.contains("MSD") || t.contains("speed")).unwrap().1;
        for (t, b) in &boxes {
            if b.x1 < f.plot.x0 && !t.contains("MSD") && !t.contains("speed") {
                assert!(ylabel.x1 < b.x0, "y label overlaps tick label {t:?}");
            }
        }
    }
}

#[test]
fn line_and_markers_land_on_their_data_points() {
    let mut d = fig();
    let red = Color::rgb(220, 0, 0);
    let blue = Color::rgb(0, 0, 220);
    let mut ax = Axes::new().xlim(0.0, 1.0).ylim(0.0, 1.0);
    ax.line(&[0.0, 1.0], &[0.25, 0.25], LineSpec::new(red).width(3.0)).unwrap();
    ax.scatter(&[0.75], &[0.75], MarkerSpec::new(blue).size(10.0)).unwrap();
    let area = d.bounds();
    let f = ax.render(&mut d, area).unwrap();
    let img = render_rgba(&d).unwrap();
    let px = |x: f64, y: f64| {
        let p = f.to_px(x, y);
        img.pixel(p.x as u32, p.y as u32).unwrap()
    };
    assert_eq!(px(0.5, 0.25), red);
    assert_eq!(px(0.5, 0.35), Color::WHITE);
    assert_eq!(px(0.75, 0.75), blue);
    assert_eq!(px(0.75, 0.85), Color::WHITE);
}

#[test]
fn heatmap_cells_and_colorbar_ends_have_the_mapped_colours() {
    let mut d = fig();
    // 2 × 2 grid, j = 0 is the bottom row: values (0, 1 | 2, 3)
    let grid = HeatGrid::new(2, 2, (0.0, 2.0, 0.0, 2.0), vec![0.0, 1.0, 2.0, 3.0]).unwrap();
    let sm = ScalarMap::new(ColorMap::Viridis, Norm::new(0.0, 3.0));
    let mut ax = Axes::new().equal();
    ax.heatmap(grid, sm);
    let bar = Colorbar::new(sm, "S");
    let area = d.bounds();
    let f = ax.render_with_colorbar(&mut d, area, &bar).unwrap();
    let img = render_rgba(&d).unwrap();
    let px = |x: f64, y: f64| {
        let p = f.to_px(x, y);
        img.pixel(p.x as u32, p.y as u32).unwrap()
    };
    assert_eq!(px(0.5, 0.5), sm.color(0.0));
    assert_eq!(px(1.5, 0.5), sm.color(1.0));
    assert_eq!(px(0.5, 1.5), sm.color(2.0));
    assert_eq!(px(1.5, 1.5), sm.color(3.0));
    // equal aspect: a square grid gives a square plot area
    assert!((f.plot.width() - f.plot.height()).abs() < 1e-6);
    // colour bar: right of the plot, top ≈ hi colour, bottom ≈ lo colour
    let x = (f.plot.x1 + d.pt(8.0) + 0.5 * d.pt(11.0)) as u32;
    let near = |a: Color, b: Color| {
        (a.r as i32 - b.r as i32).abs() + (a.g as i32 - b.g as i32).abs() + (a.b as i32 - b.b as i32).abs() <= 12
    };
    assert!(near(img.pixel(x, f.plot.y0 as u32 + 3).unwrap(), sm.color(3.0)));
    assert!(near(img.pixel(x, f.plot.y1 as u32 - 3).unwrap(), sm.color(0.0)));
}

#[test]
fn histogram_bars_reach_their_counts_and_mean_line_is_drawn() {
    let mut d = fig();
    let c = Color::rgb(0, 100, 0);
    let (e, k) = histogram(&[0.5, 1.5, 1.6, 2.5, 2.6, 2.7], 3, (0.0, 3.0)).unwrap();
    let mut ax = Axes::new().xlim(0.0, 3.0).ylim(0.0, 4.0);
    ax.hist(&e, &k, HistSpec { fill: c, edge: None, label: None }).unwrap();
    ax.vline(mean(&[0.5, 1.5, 1.6, 2.5, 2.6, 2.7]).unwrap(), LineSpec::new(Color::BLACK).width(2.0));
    let area = d.bounds();
    let f = ax.render(&mut d, area).unwrap();
    let img = render_rgba(&d).unwrap();
    let px = |x: f64, y: f64| {
        let p = f.to_px(x, y);
        img.pixel(p.x as u32, p.y as u32).unwrap()
    };
    for (bin, count) in [(0.5, 1.0), (1.25, 2.0), (2.5, 3.0)] {
        assert_eq!(px(bin, count - 0.1), c, "bar at {bin}");
        assert_eq!(px(bin, count + 0.1), Color::WHITE, "above bar at {bin}");
    }
    // mean = 11.4 / 6 = 1.9
    assert_eq!(px(1.9, 3.5), Color::BLACK);
}

#[test]
fn director_segments_and_arrows_point_the_right_way() {
    let mut d = fig();
    let k = Color::rgb(200, 0, 0);
    let mut ax = Axes::new().xlim(0.0, 4.0).ylim(0.0, 4.0).equal();
    // vertical director segment at (1, 2), length 1.5
    ax.segments(&[1.0], &[2.0], &[std::f64::consts::FRAC_PI_2], 1.5, LineSpec::new(k).width(3.0)).unwrap();
    // quiver arrow from (2.5, 1) to (3.5, 1)
    ax.quiver(&[2.5], &[1.0], &[1.0], &[0.0], 1.0, ArrowSpec::new(k).width(2.0)).unwrap();
    let area = d.bounds();
    let f = ax.render(&mut d, area).unwrap();
    let img = render_rgba(&d).unwrap();
    let px = |x: f64, y: f64| {
        let p = f.to_px(x, y);
        img.pixel(p.x as u32, p.y as u32).unwrap()
    };
    assert_eq!(px(1.0, 2.6), k);
    assert_eq!(px(1.0, 1.4), k);
    assert_eq!(px(1.3, 2.0), Color::WHITE);
    assert_eq!(px(1.0, 2.9), Color::WHITE);
    assert_eq!(px(2.7, 1.0), k);
    assert_eq!(px(3.6, 1.0), Color::WHITE);
    // the head is wider than the shaft: near the tip, off-axis pixels are painted
    let tip = f.to_px(3.45, 1.0);
    let above = img.pixel(tip.x as u32 - 6, tip.y as u32 - 3).unwrap();
    let tail = f.to_px(2.6, 1.0);
    let above_tail = img.pixel(tail.x as u32, tail.y as u32 - 3).unwrap();
    assert_ne!(above, Color::WHITE);
    assert_eq!(above_tail, Color::WHITE);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let mut ax = Axes::new();
    assert!(matches!(
        ax.line(&[1.0, 2.0], &[1.0], LineSpec::new(Color::BLACK)),
        Err(RenderError::LengthMismatch { .. })
    ));
    assert!(ax.hist(&[0.0, 1.0], &[1.0, 2.0], HistSpec::new(Color::BLACK)).is_err());
    assert!(HeatGrid::new(2, 2, (0.0, 1.0, 0.0, 1.0), vec![0.0; 3]).is_err());
    assert!(HeatGrid::new(1, 1, (1.0, 1.0, 0.0, 1.0), vec![0.0]).is_err());
    let mut d = fig();
    let area = d.bounds();
    assert!(Axes::new().log_x().xlim(-1.0, 10.0).render(&mut d, area).is_err());
    assert!(Axes::new().ylim(2.0, 1.0).render(&mut d, area).is_err());
    let rods = [RodShape { x: 0.0, y: 0.0, theta: 0.0, length: 1.0 }];
    let mut ax = Axes::new();
    assert!(ax.rods(&rods, 0.1, SeriesRodColors::PerRod(vec![])).is_err());
}

#[test]
fn plot_svg_is_well_formed_with_text_and_clipping() {
    let mut d = fig();
    let mut ax = Axes::new().xlabel("x & y < z").ylabel("y");
    ax.line(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5], LineSpec::new(Color::BLACK).dashed().label("dashed")).unwrap();
    let area = d.bounds();
    let f = ax.render(&mut d, area).unwrap();
    let mut inset = Axes::new().xlim(0.5, 1.5).ylim(0.5, 1.2).background(Color::WHITE);
    inset.line(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5], LineSpec::new(Color::BLACK)).unwrap();
    let fi = inset.render(&mut d, f.inset(0.6, 0.1, 0.95, 0.45)).unwrap();
    f.indicate_zoom(&mut d, &fi, Color::GREY);
    let s = to_svg(&d).unwrap();
    let names = common::xml_elements(&s).unwrap_or_else(|e| panic!("{e}"));
    assert!(names.iter().filter(|n| *n == "text").count() >= 10);
    assert!(names.iter().any(|n| n == "clipPath"));
    assert!(s.contains("stroke-dasharray") && s.contains("x &amp; y &lt; z"));
}

#[test]
fn aligned_panels_share_plot_edges_and_custom_colorbar_ticks_show() {
    let mut d = Drawing::inches(9.0, 3.0, 150.0).unwrap();
    let cells = grid(d.bounds(), 1, 3, 10.0);
    // very different tick label widths, same aspect
    let a = Axes::new().equal().xlim(0.0, 1.0).ylim(0.0, 1.0).ylabel("y");
    let b = Axes::new().equal().xlim(-1000.0, 1000.0).ylim(-1000.0, 1000.0).ylabel("y");
    let c = Axes::new().equal().xlim(0.0, 2.0).ylim(0.0, 2.0).title("t = 5");
    let f = render_aligned(&mut d, &[&a, &b, &c], &cells).unwrap();
    for k in 1..3 {
        assert!((f[k].plot.y0 - f[0].plot.y0).abs() < 1e-9 && (f[k].plot.y1 - f[0].plot.y1).abs() < 1e-9);
        assert!((f[k].plot.width() - f[0].plot.width()).abs() < 1e-9);
        assert!(((f[k].plot.x0 - cells[k].x0) - (f[0].plot.x0 - cells[0].x0)).abs() < 1e-9);
    }
    assert!(render_aligned(&mut d, &[&a], &cells).is_err());
    let bar = Colorbar::new(ScalarMap::new(ColorMap::Phase, Norm::new(0.0, std::f64::consts::PI)), "θ").with_ticks(&[
        (0.0, "0"),
        (std::f64::consts::FRAC_PI_2, "π/2"),
        (std::f64::consts::PI, "π"),
        (4.0, "out"),
    ]);
    let mut d = fig();
    Axes::new().render_with_colorbar(&mut d, Rect::new(0.0, 0.0, 960.0, 720.0), &bar).unwrap();
    let texts: Vec<String> = text_boxes(&d).into_iter().map(|(t, _)| t).collect();
    assert!(texts.contains(&"π/2".to_string()) && texts.contains(&"π".to_string()));
    assert!(!texts.contains(&"out".to_string()));
}
