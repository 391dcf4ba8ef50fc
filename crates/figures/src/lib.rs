//! colony-figures: every panel of Figs. 2–6 of the study (Schwarzendahl & Beller 2022)
//! from a `colony run` directory or a sweep, an HTML report, and growth movies.
//!
//! * [`panels::PANELS`] names every panel; each output file is named after its panel
//!   (`fig3d_director_defects.png` / `.svg`). docs/FIGURES.md says which command makes which.
//! * [`figures::draw_panels`] draws them from a [`panels::RunSet`] (one run, several, a sweep).
//!   Each run is a [`source::RunSource`]: its trajectory ([`context::RunContext`]), or, for a
//!   run without one, the tables `colony analyze` wrote ([`tables::RunTables`]), from which
//!   the across-run panels are drawn with the same data.
//! * [`report::write_report`] writes a self-contained `report/index.html`.
//! * [`movie::write_movie`] renders the growth as an animated GIF (or MP4 through ffmpeg).
//! * [`command`] runs `colony figures`, `report` and `movie` from plain options
//!   ([`FiguresOptions`], [`ReportOptions`], [`MovieOptions`]); the `colony` binary parses
//!   its arguments into them.
//!
//! Analysis comes from colony-analysis (fields, defects, tracks, g_N, τ_i, H0), drawing
//! from colony-render (spherocylinders, perceptually uniform maps, embedded font).

pub mod base64;
pub mod command;
pub mod context;
mod error;
pub mod figures;
pub mod maps;
pub mod movie;
pub mod nutrient_data;
pub mod nutrient_panels;
pub mod panel_options;
pub mod panels;
pub mod plots;
pub mod range_panels;
pub mod report;
pub mod run_data;
pub mod run_set;
pub mod source;
pub mod style;
pub mod table_parse;
pub mod tables;
pub mod walls;

pub use command::{
    make_figures, make_movie, make_report, panel_names, parse_zoom, FiguresOptions, FiguresOutcome, MovieOptions,
    ReportOptions,
};
pub use error::FiguresError;
