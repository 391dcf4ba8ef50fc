//! The `figures`, `report` and `movie` subcommands as clap commands, for the `colony`
//! binary to mount. `execute_*` return the exit code or a typed error; `run_*` print the
//! error and map it to an exit code (2 bad input, 1 failure).

use crate::error::FiguresError;
use crate::figures::{draw_panels, open_runs, FigureRequest};
use crate::movie::{write_movie, MovieColor, MovieFormat, MovieRequest};
use crate::panels::{PanelOptions, PANELS};
use crate::report::write_report;
use clap::{value_parser, Arg, ArgAction, ArgMatches, Command};
use std::path::PathBuf;

fn dirs_arg() -> Arg {
    Arg::new("dirs")
        .value_name("DIR")
        .required(true)
        .num_args(1..)
        .value_parser(value_parser!(PathBuf))
        .help("a `colony run` directory, several, or a sweep root (its runs in tasks/*/run/)")
}

/// `colony figures DIR... [--out DIR] [--panels LIST] [--frame K] [--zoom X0,X1,Y0,Y1] [--no-svg]`
pub fn figures_command() -> Command {
    let names: Vec<&str> = PANELS.iter().map(|p| p.id).collect();
    Command::new("figures")
        .about("Draw the panels of Figs. 2–6 of the study (PNG at 200 dpi + SVG) from a run or a sweep")
        .after_help(format!("Panels: {}.\nSee docs/FIGURES.md for what each shows.", names.join(", ")))
        .arg(dirs_arg())
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("DIR")
                .value_parser(value_parser!(PathBuf))
                .help("output directory [default: FIRST_DIR/figures]"),
        )
        .arg(
            Arg::new("panels")
                .long("panels")
                .value_name("LIST")
                .help("comma-separated panel names or prefixes, e.g. fig2,fig4e [default: all]"),
        )
        .arg(
            Arg::new("frame")
                .long("frame")
                .value_name("K")
                .value_parser(value_parser!(usize))
                .help("frame of the single-frame panels of a single run [default: last]"),
        )
        .arg(
            Arg::new("zoom")
                .long("zoom")
                .value_name("X0,X1,Y0,Y1")
                .help("zoom box of fig3d/fig3e in l0 [default: around the defect nearest the centre]"),
        )
        .arg(Arg::new("no-svg").long("no-svg").action(ArgAction::SetTrue).help("write PNG only"))
        .arg(
            Arg::new("compact")
                .long("compact")
                .action(ArgAction::SetTrue)
                .help("indexed ≤256-colour PNGs, several times smaller (for documentation)"),
        )
}

fn parse_zoom(s: &str) -> Result<(f64, f64, f64, f64), FiguresError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| FiguresError::Usage(format!("--zoom {s:?}: expected four numbers X0,X1,Y0,Y1")))?;
    if v.len() != 4 || !v.iter().all(|x| x.is_finite()) || v[1] <= v[0] || v[3] <= v[2] {
        return Err(FiguresError::Usage(format!(
            "--zoom {s:?}: expected four finite numbers X0,X1,Y0,Y1 with X0 < X1 and Y0 < Y1"
        )));
    }
    Ok((v[0], v[1], v[2], v[3]))
}

fn request(m: &ArgMatches) -> Result<FigureRequest, FiguresError> {
    let dirs: Vec<PathBuf> = m.get_many::<PathBuf>("dirs").map(|v| v.cloned().collect()).unwrap_or_default();
    let zoom = m.get_one::<String>("zoom").map(|s| parse_zoom(s)).transpose()?;
    Ok(FigureRequest {
        dirs,
        panels: m.get_one::<String>("panels").cloned(),
        frame: m.get_one::<usize>("frame").copied(),
        options: PanelOptions { zoom },
        svg: !m.get_flag("no-svg"),
        compact_png: m.get_flag("compact"),
    })
}

/// Run `colony figures`: 0 when every selected panel was drawn (panels needing several
/// runs are skipped with a note), 1 when a panel failed.
pub fn execute_figures(m: &ArgMatches) -> Result<u8, FiguresError> {
    let req = request(m)?;
    let out = m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| req.dirs[0].join("figures"));
    crate::panels::select(req.panels.as_deref())?;
    let set = open_runs(&req.dirs, req.frame)?;
    let results = draw_panels(&set, &req, &out)?;
    let mut failed = 0;
    for r in &results {
        match (&r.skipped, r.failed) {
            (None, _) => println!(
                "{:<28} {:>6.2} s  {}",
                r.id,
                r.seconds,
                r.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(" ")
            ),
            (Some(why), false) => println!("{:<28} skipped: {why}", r.id),
            (Some(why), true) => {
                failed += 1;
                eprintln!("{:<28} FAILED: {why}", r.id)
            }
        }
    }
    println!("{} panels in {}", results.iter().filter(|r| r.skipped.is_none()).count(), out.display());
    Ok(if failed > 0 { 1 } else { 0 })
}

/// `colony report DIR... [--out DIR]`
pub fn report_command() -> Command {
    Command::new("report")
        .about("Write a self-contained HTML report (report/index.html): parameters, summary numbers, every panel")
        .arg(dirs_arg())
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("DIR")
                .value_parser(value_parser!(PathBuf))
                .help("report directory [default: FIRST_DIR/report]"),
        )
        .arg(
            Arg::new("panels")
                .long("panels")
                .value_name("LIST")
                .help("comma-separated panel names or prefixes [default: all]"),
        )
}

pub fn execute_report(m: &ArgMatches) -> Result<u8, FiguresError> {
    let dirs: Vec<PathBuf> = m.get_many::<PathBuf>("dirs").map(|v| v.cloned().collect()).unwrap_or_default();
    let out = m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| dirs[0].join("report"));
    let req = FigureRequest {
        dirs,
        panels: m.get_one::<String>("panels").cloned(),
        frame: None,
        options: PanelOptions::default(),
        svg: true,
        compact_png: false,
    };
    crate::panels::select(req.panels.as_deref())?;
    let rep = write_report(&req, &out)?;
    println!("{}", rep.index.display());
    Ok(if rep.failed_panels > 0 { 1 } else { 0 })
}

/// `colony movie DIR [--color orientation|allele|tau] [--out FILE] [--frames N] [--size PX] [--fps F]`
pub fn movie_command() -> Command {
    Command::new("movie")
        .about("Render the colony's growth as an animation (GIF; MP4 through ffmpeg when the output ends in .mp4)")
        .arg(
            Arg::new("dir")
                .value_name("DIR")
                .required(true)
                .value_parser(value_parser!(PathBuf))
                .help("a `colony run` directory"),
        )
        .arg(
            Arg::new("color")
                .long("color")
                .value_name("BY")
                .default_value("orientation")
                .value_parser(["orientation", "allele", "tau"])
                .help("rod colouring"),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("FILE")
                .value_parser(value_parser!(PathBuf))
                .help("output .gif or .mp4 [default: DIR/movie_<color>.gif]"),
        )
        .arg(
            Arg::new("frames")
                .long("frames")
                .value_name("N")
                .value_parser(value_parser!(usize))
                .default_value("120")
                .help("at most this many frames, evenly spaced"),
        )
        .arg(
            Arg::new("size")
                .long("size")
                .value_name("PX")
                .value_parser(value_parser!(u32))
                .default_value("640")
                .help("width and height in pixels"),
        )
        .arg(
            Arg::new("fps")
                .long("fps")
                .value_name("F")
                .value_parser(value_parser!(f64))
                .default_value("15")
                .help("frames per second"),
        )
}

pub fn execute_movie(m: &ArgMatches) -> Result<u8, FiguresError> {
    let dir = m.get_one::<PathBuf>("dir").cloned().expect("required");
    let color = match m.get_one::<String>("color").map(String::as_str) {
        Some("allele") => MovieColor::Allele,
        Some("tau") => MovieColor::Tau,
        _ => MovieColor::Orientation,
    };
    let name = match color {
        MovieColor::Orientation => "orientation",
        MovieColor::Allele => "allele",
        MovieColor::Tau => "tau",
    };
    let out = m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| dir.join(format!("movie_{name}.gif")));
    let format = match out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("gif") => MovieFormat::Gif,
        Some("mp4") => MovieFormat::Mp4,
        _ => return Err(FiguresError::Usage(format!("--out {}: the movie must end in .gif or .mp4", out.display()))),
    };
    let fps = *m.get_one::<f64>("fps").expect("default");
    let size = *m.get_one::<u32>("size").expect("default");
    let frames = *m.get_one::<usize>("frames").expect("default");
    if !(fps.is_finite() && fps > 0.0 && fps <= 100.0) {
        return Err(FiguresError::Usage(format!("--fps {fps}: expected a number in (0, 100]")));
    }
    if !(64..=4096).contains(&size) {
        return Err(FiguresError::Usage(format!("--size {size}: expected 64..4096 pixels")));
    }
    if frames == 0 {
        return Err(FiguresError::Usage("--frames 0: expected at least 1".into()));
    }
    let rep = write_movie(&MovieRequest { dir, out, color, format, max_frames: frames, size, fps })?;
    println!("{} frames, {:.2} s per frame to draw, {}", rep.frames, rep.seconds_per_frame, rep.path.display());
    Ok(0)
}

fn run(m: &ArgMatches, f: fn(&ArgMatches) -> Result<u8, FiguresError>) -> u8 {
    match f(m) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            if e.is_bad_input() {
                2
            } else {
                1
            }
        }
    }
}

/// [`execute_figures`] with the error printed: the exit code.
pub fn run_figures(m: &ArgMatches) -> u8 {
    run(m, execute_figures)
}
/// [`execute_report`] with the error printed: the exit code.
pub fn run_report(m: &ArgMatches) -> u8 {
    run(m, execute_report)
}
/// [`execute_movie`] with the error printed: the exit code.
pub fn run_movie(m: &ArgMatches) -> u8 {
    run(m, execute_movie)
}
