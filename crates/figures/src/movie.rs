//! `colony movie`: the colony's growth as an animation. Every frame uses the same view
//! (the last frame's colony, so growth is visible as growth) and the same colour scale.
//! GIF through the `gif` crate (NeuQuant palette per frame); MP4 by piping raw RGBA
//! frames to `ffmpeg` when it is on PATH.

use crate::context::RunContext;
use crate::error::FiguresError;
use crate::run_data::RunData;
use crate::style::{self, ORIENTATION_MAP};
use colony_analysis::phylo::{tau_map, Phylo, TauParams};
use colony_render::geom::{pt, Path as GPath, Rect};
use colony_render::{
    draw_colony, raster, Color, ColorMap, Drawing, HAlign, Norm, RodColors, ScalarMap, TextStyle, VAlign, View,
};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Rod colouring of a movie.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MovieColor {
    /// θ mod π through the cyclic phase map.
    Orientation,
    /// Two alleles assigned at N = 100 (grey before), as in Fig. 6.
    Allele,
    /// τ_i (viridis, one scale for the whole movie: 0 to the last frame's largest τ_i).
    Tau,
    /// The strain of a run with a strain table (the categorical palette, in table order; grey
    /// for a run without one).
    Strain,
}

impl MovieColor {
    /// The name on the command line (`--color`) and in the default file name.
    pub fn name(self) -> &'static str {
        match self {
            MovieColor::Orientation => "orientation",
            MovieColor::Allele => "allele",
            MovieColor::Tau => "tau",
            MovieColor::Strain => "strain",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MovieFormat {
    Gif,
    Mp4,
}

#[derive(Clone, Debug)]
pub struct MovieRequest {
    pub dir: PathBuf,
    pub out: PathBuf,
    pub color: MovieColor,
    pub format: MovieFormat,
    pub max_frames: usize,
    /// Width = height in pixels.
    pub size: u32,
    pub fps: f64,
}

#[derive(Clone, Debug)]
pub struct MovieReport {
    pub path: PathBuf,
    pub frames: usize,
    /// Mean time to draw and rasterise one frame (encoding excluded).
    pub seconds_per_frame: f64,
}

/// Render the frames and encode the movie.
pub fn write_movie(req: &MovieRequest) -> Result<MovieReport, FiguresError> {
    let run = RunData::open(&req.dir)?;
    let idx = run.sampled_frames(req.max_frames);
    let last = run.snapshot(run.last())?;
    let lim = style::colony_limits(&last);
    let world = Rect::new(lim.0, lim.2, lim.1, lim.3);
    // even size: yuv420p (MP4) needs even dimensions
    let size = req.size + req.size % 2;
    let ctx = RunContext::new(run, None)?;
    let colorer = Colorer::new(&ctx, req.color)?;
    let mut encoder = Encoder::new(req, size)?;
    let mut draw_s = 0.0;
    for &k in &idx {
        let t0 = Instant::now();
        let snap = ctx.run.snapshot(k)?;
        let colors = colorer.colors(&ctx, k, &snap)?;
        let d = movie_frame(&snap, world, size, colors.as_deref())?;
        let img = raster::render_rgba(&d)?;
        draw_s += t0.elapsed().as_secs_f64();
        encoder.push(img)?;
    }
    encoder.finish()?;
    Ok(MovieReport { path: req.out.clone(), frames: idx.len(), seconds_per_frame: draw_s / idx.len().max(1) as f64 })
}

/// One movie frame: white `size` × `size` pixels, the rods of `snap` in the fixed
/// `world` view (below a 14 pt strip holding the time and cell count), coloured by
/// `colors` or, when None, by orientation.
pub fn movie_frame(
    snap: &colony_analysis::Snapshot,
    world: Rect,
    size: u32,
    colors: Option<&[Color]>,
) -> Result<Drawing, FiguresError> {
    let mut d = Drawing::new(size, size, 100.0)?;
    d.fill(GPath::rect(d.bounds()), Color::WHITE);
    let margin = d.pt(14.0);
    let view = View::fit(world, d.bounds().inset(4.0, margin, 4.0, 4.0))?;
    let rc = match colors {
        Some(c) => RodColors::PerRod(c),
        None => RodColors::Orientation(ORIENTATION_MAP),
    };
    draw_colony(&mut d, &style::shapes(snap), snap.diameter, &rc, &view)?;
    let label = format!("t = {:.2} l₀/g   N = {}", snap.time, snap.rods.len());
    d.text(pt(d.pt(4.0), d.pt(3.0)), &label, TextStyle::new(d.pt(10.0)).align(HAlign::Left, VAlign::Top));
    Ok(d)
}

/// Per-frame rod colours for the allele and τ movies.
enum Colorer {
    Orientation,
    /// Allele of every lineage node (None before the assignment), and the assignment frame.
    Allele(Vec<Option<u32>>, usize),
    Tau(Phylo, ScalarMap),
    Strain,
}

impl Colorer {
    fn new(ctx: &RunContext, c: MovieColor) -> Result<Colorer, FiguresError> {
        Ok(match c {
            MovieColor::Orientation => Colorer::Orientation,
            MovieColor::Strain => Colorer::Strain,
            MovieColor::Allele => {
                let lin = ctx.run.lineage()?;
                let at = ctx.run.frame_with_at_least(100);
                let founders = ctx.run.snapshot(at)?;
                let p = colony_analysis::alleles::MixingParams::default();
                let given: Vec<(usize, u32)> = founders
                    .rods
                    .iter()
                    .filter_map(|r| Some((lin.node(r.id?)?, colony_analysis::alleles::allele_draw(p.seed, 0, r.id?))))
                    .collect();
                Colorer::Allele(colony_analysis::alleles::inherit(lin, &given), at)
            }
            MovieColor::Tau => {
                let hi = ctx.tau()?.cells.iter().filter_map(|c| c.tau).fold(1.0, f64::max);
                Colorer::Tau(Phylo::new(ctx.run.lineage()?), ScalarMap::new(ColorMap::Viridis, Norm::new(0.0, hi)))
            }
        })
    }

    fn colors(
        &self,
        ctx: &RunContext,
        k: usize,
        snap: &colony_analysis::Snapshot,
    ) -> Result<Option<Vec<Color>>, FiguresError> {
        Ok(match self {
            Colorer::Orientation => None,
            Colorer::Strain => Some(
                snap.rods
                    .iter()
                    .map(|r| r.strain.map_or(Color::GREY, |s| colony_render::color::palette(s as usize)))
                    .collect(),
            ),
            Colorer::Allele(lab, at) => {
                let lin = ctx.run.lineage()?;
                Some(
                    snap.rods
                        .iter()
                        .map(|r| {
                            match (k >= *at).then(|| r.id.and_then(|id| lin.node(id)).and_then(|n| lab[n])).flatten() {
                                Some(0) => colony_render::color::ALLELE_BLUE,
                                Some(_) => colony_render::color::ALLELE_YELLOW,
                                None => Color::GREY,
                            }
                        })
                        .collect(),
                )
            }
            Colorer::Tau(ph, sm) => {
                let t = tau_map(snap, ctx.run.lineage()?, ph, &TauParams::default())
                    .map_err(|e| FiguresError::analysis("τ map", e))?;
                Some(t.cells.iter().map(|c| c.tau.map(|v| sm.color(v)).unwrap_or(Color::GREY)).collect())
            }
        })
    }
}

enum Encoder {
    Gif(gif::Encoder<std::io::BufWriter<std::fs::File>>, u16),
    Mp4(std::process::Child),
}

impl Encoder {
    fn new(req: &MovieRequest, size: u32) -> Result<Encoder, FiguresError> {
        if let Some(parent) = req.out.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(FiguresError::io(parent))?;
        }
        match req.format {
            MovieFormat::Gif => {
                let f = std::fs::File::create(&req.out).map_err(FiguresError::io(&req.out))?;
                let s = size as u16;
                let mut e = gif::Encoder::new(std::io::BufWriter::new(f), s, s, &[])
                    .map_err(|e| FiguresError::Encode(e.to_string()))?;
                e.set_repeat(gif::Repeat::Infinite).map_err(|e| FiguresError::Encode(e.to_string()))?;
                // GIF delays are in 1/100 s
                Ok(Encoder::Gif(e, (100.0 / req.fps).round().max(1.0) as u16))
            }
            MovieFormat::Mp4 => {
                let child = std::process::Command::new("ffmpeg")
                    .args([
                        "-y",
                        "-loglevel",
                        "error",
                        "-f",
                        "rawvideo",
                        "-pix_fmt",
                        "rgba",
                        "-s",
                        &format!("{size}x{size}"),
                        "-r",
                        &req.fps.to_string(),
                        "-i",
                        "-",
                        "-pix_fmt",
                        "yuv420p",
                        "-vcodec",
                        "libx264",
                    ])
                    .arg(&req.out)
                    .stdin(std::process::Stdio::piped())
                    .spawn()
                    .map_err(|e| {
                        FiguresError::Usage(format!("MP4 needs ffmpeg on PATH ({e}); write a .gif instead"))
                    })?;
                Ok(Encoder::Mp4(child))
            }
        }
    }

    fn push(&mut self, mut img: raster::RgbaImage) -> Result<(), FiguresError> {
        match self {
            Encoder::Gif(e, delay) => {
                // speed 10: NeuQuant samples every 10th pixel, fast and good for flat rods
                let mut f = gif::Frame::from_rgba_speed(img.width as u16, img.height as u16, &mut img.data, 10);
                f.delay = *delay;
                e.write_frame(&f).map_err(|e| FiguresError::Encode(e.to_string()))
            }
            Encoder::Mp4(child) => child
                .stdin
                .as_mut()
                .expect("piped")
                .write_all(&img.data)
                .map_err(|e| FiguresError::Encode(format!("ffmpeg: {e}"))),
        }
    }

    fn finish(self) -> Result<(), FiguresError> {
        match self {
            Encoder::Gif(e, _) => {
                let mut w = e.into_inner().map_err(|e| FiguresError::Encode(e.to_string()))?;
                w.flush().map_err(|e| FiguresError::Encode(e.to_string()))
            }
            Encoder::Mp4(mut child) => {
                drop(child.stdin.take());
                let st = child.wait().map_err(|e| FiguresError::Encode(format!("ffmpeg: {e}")))?;
                if st.success() {
                    Ok(())
                } else {
                    Err(FiguresError::Encode(format!("ffmpeg exited with {st}")))
                }
            }
        }
    }
}
