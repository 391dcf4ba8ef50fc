//! `colony figures`, `colony report`, `colony movie`: their arguments (clap builder), parsed
//! into colony-figures' options; the outcomes printed here.

use clap::{value_parser, Arg, ArgAction, ArgMatches, Command};
use colony_figures::movie::MovieColor;
use colony_figures::{FiguresOptions, MovieOptions, ReportOptions};
use colony_format::fsutil::NewOutputs;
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
    let names = colony_figures::panel_names();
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

/// Run `colony figures`: 0 when every selected panel was drawn (panels needing several
/// runs are skipped with a note), 1 when a panel failed.
pub fn execute_figures(m: &ArgMatches) -> anyhow::Result<u8> {
    let zoom = m.get_one::<String>("zoom").map(|s| colony_figures::parse_zoom(s)).transpose()?;
    let opts = FiguresOptions {
        dirs: dirs(m),
        out: m.get_one::<PathBuf>("out").cloned(),
        panels: m.get_one::<String>("panels").cloned(),
        frame: m.get_one::<usize>("frame").copied(),
        zoom,
        svg: !m.get_flag("no-svg"),
        compact_png: m.get_flag("compact"),
    };
    let guard = opts.out_dir().map(|o| NewOutputs::watch(&o));
    let outcome = colony_figures::make_figures(&opts)?;
    for r in &outcome.panels {
        match (&r.skipped, r.failed) {
            (None, _) => println!(
                "{:<28} {:>6.2} s  {}",
                r.id,
                r.seconds,
                r.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(" ")
            ),
            (Some(why), false) => println!("{:<28} skipped: {why}", r.id),
            (Some(why), true) => eprintln!("{:<28} FAILED: {why}", r.id),
        }
    }
    // Every file written is a whole panel: a panel that could not be drawn (no lineage for the τ
    // maps, say) takes none of the others back. An error of the command itself (`?` above)
    // drops the guard, which removes what it wrote.
    if let Some(g) = guard {
        g.keep();
    }
    if outcome.failed() > 0 {
        eprintln!("{} panels failed; the {} drawn are in {}", outcome.failed(), outcome.drawn(), outcome.out.display());
        return Ok(crate::exit::FAILURE);
    }
    println!("{} panels in {}", outcome.drawn(), outcome.out.display());
    Ok(0)
}

fn dirs(m: &ArgMatches) -> Vec<PathBuf> {
    m.get_many::<PathBuf>("dirs").map(|v| v.cloned().collect()).unwrap_or_default()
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

/// Run `colony report`: 0, or 1 when a panel failed.
pub fn execute_report(m: &ArgMatches) -> anyhow::Result<u8> {
    let opts = ReportOptions {
        dirs: dirs(m),
        out: m.get_one::<PathBuf>("out").cloned(),
        panels: m.get_one::<String>("panels").cloned(),
    };
    let guard = opts.out_dir().map(|o| NewOutputs::watch(&o));
    let rep = colony_figures::make_report(&opts)?;
    // as for `figures`: the page and the panels drawn stay, the failed ones are marked on it
    if let Some(g) = guard {
        g.keep();
    }
    if rep.failed_panels > 0 {
        eprintln!("{} panels failed; the page is {}", rep.failed_panels, rep.index.display());
        return Ok(crate::exit::FAILURE);
    }
    println!("{}", rep.index.display());
    Ok(0)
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
                .value_parser(["orientation", "allele", "tau", "strain"])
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

/// Run `colony movie`.
pub fn execute_movie(m: &ArgMatches) -> anyhow::Result<u8> {
    let color = match m.get_one::<String>("color").map(String::as_str) {
        Some("allele") => MovieColor::Allele,
        Some("tau") => MovieColor::Tau,
        Some("strain") => MovieColor::Strain,
        _ => MovieColor::Orientation,
    };
    let opts = MovieOptions {
        dir: m.get_one::<PathBuf>("dir").cloned().expect("required"),
        color,
        out: m.get_one::<PathBuf>("out").cloned(),
        frames: *m.get_one::<usize>("frames").expect("default"),
        size: *m.get_one::<u32>("size").expect("default"),
        fps: *m.get_one::<f64>("fps").expect("default"),
    };
    let guard = NewOutputs::watch(&opts.out_file());
    let rep = colony_figures::make_movie(&opts)?;
    guard.keep();
    println!("{} frames, {:.2} s per frame to draw, {}", rep.frames, rep.seconds_per_frame, rep.path.display());
    Ok(0)
}
