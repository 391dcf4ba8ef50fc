//! Demo pictures on synthetic data (not simulation output), written as PNG + SVG.
//! Run: `cargo run --release -p colony-render --example demo -- [OUT_DIR]`
//! (default: docs/images/ of the workspace).

mod synth;
use colony_render::plot::{
    density, grid, histogram, mean, panel_label, render_aligned, ArrowSpec, Axes, Colorbar, Corner, HeatGrid, HistSpec,
    LineSpec, Marker, MarkerSpec, SeriesRodColors,
};
use colony_render::{color::palette, Color, ColorMap, Drawing, Norm, RenderError, ScalarMap};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/images"));
    std::fs::create_dir_all(&out)?;
    colony(&out)?;
    hist(&out)?;
    msd(&out)?;
    director(&out)?;
    flow(&out)?;
    panels(&out)?;
    println!("wrote demo pictures to {}", out.display());
    Ok(())
}

/// A few thousand rods coloured by θ mod π, with a cyclic colour bar and a zoom inset.
fn colony(out: &Path) -> Result<(), RenderError> {
    let d0 = 0.1;
    let rods = synth::colony(2500, 15.5, d0, 1);
    let mut d = Drawing::inches(6.4, 4.8, 150.0)?;
    let mut ax =
        Axes::new().xlabel("x / l₀").ylabel("y / l₀").equal().title(&format!("synthetic colony, {} rods", rods.len()));
    ax.rods(&rods, d0, SeriesRodColors::Orientation(ColorMap::Phase))?;
    let bar = Colorbar::new(ScalarMap::new(ColorMap::Phase, Norm::new(0.0, PI)), "rod orientation θ mod π")
        .with_ticks(&[(0.0, "0"), (0.25 * PI, "π/4"), (0.5 * PI, "π/2"), (0.75 * PI, "3π/4"), (PI, "π")]);
    let area = d.bounds();
    let frame = ax.render_with_colorbar(&mut d, area, &bar)?;
    // zoom on the +1/2 defect at (0.3 R, 0)
    let mut zoom = Axes::new().xlim(2.2, 7.2).ylim(-2.5, 2.5).equal().hide_axes().background(Color::WHITE);
    zoom.rods(&rods, d0, SeriesRodColors::Orientation(ColorMap::Phase))?;
    let inset = zoom.render(&mut d, frame.inset(0.72, 0.68, 1.0, 1.0))?;
    d.stroke(colony_render::geom::Path::rect(inset.plot), colony_render::StrokeStyle::solid(Color::BLACK, d.pt(0.8)));
    frame.indicate_zoom(&mut d, &inset, Color::rgb(60, 60, 60));
    if std::env::var_os("DEMO_COLONY_SVG").is_some() {
        d.save(out.join("demo_colony.svg"))?; // ~0.5 MB, so not in docs/ by default
    }
    // full-colour PNG of a colony is ~0.4–0.7 MB; the indexed one is small enough for docs
    d.save_png_compact(out.join("demo_colony.png"))
}

/// Speed histograms of two charges with their means as dashed vertical lines.
fn hist(out: &Path) -> Result<(), RenderError> {
    let mut rng = synth::Rng(3);
    let plus: Vec<f64> = (0..800).map(|_| (0.5 + 0.18 * rng.normal()).abs()).collect();
    let minus: Vec<f64> = (0..800).map(|_| (0.25 + 0.12 * rng.normal()).abs()).collect();
    let mut d = Drawing::inches(6.4, 4.8, 150.0)?;
    let mut ax = Axes::new().xlabel("defect speed |v| / (l₀ g)").ylabel("probability density");
    for (k, (v, name)) in [(&plus, "+1/2"), (&minus, "−1/2")].into_iter().enumerate() {
        let (e, c) = histogram(v, 30, (0.0, 1.2))?;
        ax.hist(&e, &density(&e, &c), HistSpec::new(palette(k)).label(name))?;
        let m = mean(v).unwrap_or(f64::NAN);
        ax.vline(m, LineSpec::new(palette(k)).dashed().width(2.0).label(&format!("mean {name} = {m:.2}")));
    }
    let area = d.bounds();
    ax.render(&mut d, area)?;
    d.save_both(out.join("demo_histogram"))
}

/// MSD-like curves on log–log axes with error bars and a t² guide.
fn msd(out: &Path) -> Result<(), RenderError> {
    let t: Vec<f64> = (0..30).map(|i| 0.05 * 1.25f64.powi(i)).collect();
    // ballistic → diffusive crossover: MSD = 2 D t (1 − (τ/t)(1 − e^(−t/τ)))·scale
    let curve = |v: f64, tau: f64| -> Vec<f64> {
        t.iter().map(|&t| 2.0 * v * v * tau * (t - tau * (1.0 - (-t / tau).exp()))).collect()
    };
    let (p, m) = (curve(0.5, 3.0), curve(0.25, 1.0));
    let err: Vec<f64> = p.iter().map(|v| 0.15 * v).collect();
    let mut d = Drawing::inches(6.4, 4.8, 150.0)?;
    let mut ax =
        Axes::new().log_x().log_y().xlabel("lag time Δt g").ylabel("MSD / l₀²").legend_at(Some(Corner::UpperLeft));
    ax.errorbar(&t, &p, &err, MarkerSpec::new(palette(0)).size(4.0).label("+1/2"))?;
    ax.line(&t, &p, LineSpec::new(palette(0)).width(1.0))?;
    ax.scatter(&t, &m, MarkerSpec::new(palette(1)).marker(Marker::Square).size(4.0).label("−1/2"))?;
    ax.line(&t, &m, LineSpec::new(palette(1)).width(1.0))?;
    let guide: Vec<f64> = t.iter().map(|t| 0.1 * t * t).collect();
    ax.line(&t[..14], &guide[..14], LineSpec::new(Color::BLACK).dashed().label("∝ Δt²"))?;
    let area = d.bounds();
    ax.render(&mut d, area)?;
    d.save_both(out.join("demo_msd"))
}

/// Scalar order S as a heat map with director segments and ±1/2 defect markers.
fn director(out: &Path) -> Result<(), RenderError> {
    let (n, l) = (60usize, 10.0);
    let a = 3.0;
    let mut s = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (-l + (i as f64 + 0.5) * 2.0 * l / n as f64, -l + (j as f64 + 0.5) * 2.0 * l / n as f64);
            // order melts within ~1 l₀ of each core: S = Π tanh(r_k / 1.2)
            let s1 = ((x - a).hypot(y) / 1.2).tanh();
            let s2 = ((x + a).hypot(y) / 1.2).tanh();
            s.push(0.9 * s1 * s2);
        }
    }
    let grid = HeatGrid::new(n, n, (-l, l, -l, l), s)?;
    let (mut xs, mut ys, mut th) = (vec![], vec![], vec![]);
    for j in 0..20 {
        for i in 0..20 {
            let (x, y) = (-l + (i as f64 + 0.5) * l / 10.0, -l + (j as f64 + 0.5) * l / 10.0);
            xs.push(x);
            ys.push(y);
            th.push(synth::director(x, y, a));
        }
    }
    let mut d = Drawing::inches(6.4, 4.8, 150.0)?;
    let sm = ScalarMap::new(ColorMap::Viridis, Norm::new(0.0, 1.0));
    let mut ax = Axes::new().equal().xlabel("x / l₀").ylabel("y / l₀").legend_at(Some(Corner::LowerRight));
    ax.heatmap(grid, sm);
    ax.segments(&xs, &ys, &th, 0.7, LineSpec::new(Color::WHITE).width(1.2))?;
    // +1/2 heading: the comet's head points along its symmetry axis
    ax.headings(&[a], &[0.0], &[PI], 22.0, ArrowSpec::new(Color::rgb(230, 40, 40)).width(2.0).label("+1/2"))?;
    ax.scatter(&[-a], &[0.0], MarkerSpec::new(Color::rgb(40, 120, 255)).size(9.0).label("−1/2"))?;
    let area = d.bounds();
    ax.render_with_colorbar(&mut d, area, &Colorbar::new(sm, "scalar order S"))?;
    d.save_both(out.join("demo_director"))
}

/// Vorticity of a vortex pair (diverging map, symmetric limits) with quiver arrows.
fn flow(out: &Path) -> Result<(), RenderError> {
    let (n, l) = (80usize, 8.0);
    let vort = |x: f64, y: f64| (-((x - 2.5).powi(2) + y * y) / 2.0).exp() - (-((x + 2.5).powi(2) + y * y) / 2.0).exp();
    let vel = |x: f64, y: f64| {
        // velocity of two Gaussian vortices (Lamb–Oseen-like), azimuthal u_θ ∝ (1 − e^(−r²/2))/r
        let mut u = (0.0, 0.0);
        for (cx, sgn) in [(2.5, 1.0), (-2.5, -1.0)] {
            let (dx, dy) = (x - cx, y);
            let r2 = dx * dx + dy * dy + 1e-12;
            let f = sgn * (1.0 - (-r2 / 2.0).exp()) / r2;
            u = (u.0 - f * dy, u.1 + f * dx);
        }
        u
    };
    let mut w = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            w.push(vort(-l + (i as f64 + 0.5) * 2.0 * l / n as f64, -l + (j as f64 + 0.5) * 2.0 * l / n as f64));
        }
    }
    let sm = ScalarMap::new(ColorMap::Balance, Norm::symmetric_from_data(&w));
    let grid = HeatGrid::new(n, n, (-l, l, -l, l), w)?;
    let (mut xs, mut ys, mut us, mut vs) = (vec![], vec![], vec![], vec![]);
    for j in 0..16 {
        for i in 0..16 {
            let (x, y) = (-l + (i as f64 + 0.5) * l / 8.0, -l + (j as f64 + 0.5) * l / 8.0);
            let (u, v) = vel(x, y);
            xs.push(x);
            ys.push(y);
            us.push(u);
            vs.push(v);
        }
    }
    let mut d = Drawing::inches(6.4, 4.8, 150.0)?;
    let mut ax = Axes::new().equal().xlabel("x / l₀").ylabel("y / l₀");
    ax.heatmap(grid, sm);
    ax.quiver(&xs, &ys, &us, &vs, 1.6, ArrowSpec::new(Color::rgb(30, 30, 30)).width(0.9))?;
    let area = d.bounds();
    ax.render_with_colorbar(&mut d, area, &Colorbar::new(sm, "vorticity ω / g"))?;
    d.save_both(out.join("demo_flow"))
}

/// Three snapshots of a "growing" colony side by side (grid layout, panel letters); rods
/// are wide enough in the first panel to show the automatic outline.
fn panels(out: &Path) -> Result<(), RenderError> {
    let d0 = 0.1;
    let mut d = Drawing::inches(9.0, 3.2, 150.0)?;
    let area = d.bounds().inset(d.pt(4.0), d.pt(4.0), d.pt(4.0), d.pt(4.0));
    let cells = grid(area, 1, 3, d.pt(6.0));
    let mut panels = Vec::new();
    for (k, (n, radius)) in [(60usize, 2.2f64), (400, 6.0), (2000, 14.0)].into_iter().enumerate() {
        let rods = synth::colony(n, radius, d0, 10 + k as u64);
        let lim = radius + 1.0;
        let mut ax = Axes::new()
            .equal()
            .font(8.0)
            .xlim(-lim, lim)
            .ylim(-lim, lim)
            .xlabel("x / l₀")
            .ylabel("y / l₀")
            .title(&format!("t = {} (N = {})", ["1", "3", "5"][k], rods.len()));
        ax.rods(&rods, d0, SeriesRodColors::Orientation(ColorMap::Phase))?;
        panels.push(ax);
    }
    // same margins for all three so the plot areas line up
    let refs: Vec<&Axes> = panels.iter().collect();
    render_aligned(&mut d, &refs, &cells)?;
    for (k, c) in cells.iter().enumerate() {
        panel_label(&mut d, *c, &format!("({})", ["a", "b", "c"][k]));
    }
    d.save(out.join("demo_panels.svg"))?;
    d.save_png_compact(out.join("demo_panels.png"))
}
