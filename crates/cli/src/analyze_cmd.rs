//! `colony analyze`: its arguments (clap derive), parsed into colony-analysis'
//! [`AnalyzeCommand`] and run by [`colony_analysis::run_analyze`].

use clap::{ArgMatches, Command, FromArgMatches};
use colony_analysis::pipeline::GridOutput;
use colony_analysis::{
    AnalyzeCommand, AnalyzeError, AnalyzeOptions, BraidOptions, CommonOptions, Measure, MeasureOptions, StrainsOptions,
};
use std::path::PathBuf;

/// Measure a run or a rod table: continuum fields, defects and their motion, orientational
/// order, phylogenetic distance τ, two-allele mixing H0, FTLE, strain counts and fates (a run
/// with a strain table); and the braid of the +1/2 defect trajectories. Without a sub-command
/// every measure but the braid is computed and written to --out.
#[derive(clap::Args, Clone, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct AnalyzeArgs {
    #[command(subcommand)]
    pub command: Option<MeasureCommand>,
    #[command(flatten)]
    pub all: AllArgs,
}

/// `colony analyze INPUT`: everything.
#[derive(clap::Args, Clone, Debug)]
pub struct AllArgs {
    /// Run directory, .gsd trajectory or CSV rod table.
    #[arg(required = true)]
    pub input: Option<PathBuf>,
    #[command(flatten)]
    pub common: CommonArgs,
    /// Which frames' continuum fields to write as .npy grids.
    #[arg(long, value_enum, default_value = "last")]
    pub grids: GridsArg,
    /// Also print summary.json to stdout.
    #[arg(long)]
    pub json: bool,
    /// Print the seconds spent in each stage (read, fields+defects, order, tau, FTLE, mixing, …) on stderr.
    #[arg(long)]
    pub timings: bool,
}

/// Which frames get their fields written as `.npy` grids ([`GridOutput`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum GridsArg {
    None,
    /// The last analysed frame (and the last FTLE window).
    Last,
    /// Every analysed frame and FTLE window.
    All,
}

impl From<GridsArg> for GridOutput {
    fn from(g: GridsArg) -> GridOutput {
        match g {
            GridsArg::None => GridOutput::None,
            GridsArg::Last => GridOutput::Last,
            GridsArg::All => GridOutput::All,
        }
    }
}

/// Options shared by every form.
#[derive(clap::Args, Clone, Debug)]
pub struct CommonArgs {
    /// Output directory [default: INPUT/analysis for a run, <name>_analysis beside a CSV].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Frames to analyse: `all`, `first`, `last`, indices and Python-style slices
    /// `start:stop:step`, comma-separated; negative = from the end (e.g. `-1`, `::5`, `0,10:20`).
    #[arg(long, default_value_t = CommonOptions::default().frames, allow_hyphen_values = true)]
    pub frames: String,
    /// Rod diameter d0 (length unit of the table); for tables without a `diameter` column.
    #[arg(long)]
    pub diameter: Option<f64>,
    /// Assignments in the two-allele ensemble.
    #[arg(long, default_value_t = CommonOptions::default().ensemble)]
    pub ensemble: usize,
    /// Seed of the allele assignments.
    #[arg(long, default_value_t = CommonOptions::default().seed)]
    pub seed: u64,
    /// FTLE window in frames (consecutive windows share a frame).
    #[arg(long, default_value_t = CommonOptions::default().ftle_window)]
    pub ftle_window: usize,
    /// No progress display on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

impl From<CommonArgs> for CommonOptions {
    fn from(c: CommonArgs) -> CommonOptions {
        CommonOptions {
            out: c.out,
            frames: c.frames,
            diameter: c.diameter,
            ensemble: c.ensemble,
            seed: c.seed,
            ftle_window: c.ftle_window,
            quiet: c.quiet,
        }
    }
}

/// One measure at a time.
#[derive(clap::Subcommand, Clone, Debug)]
pub enum MeasureCommand {
    /// Continuum fields (density, Q, velocity, S, director, vorticity, mask) as .npy grids.
    Fields(MeasureArgs),
    /// Topological defects (±1/2) with positions and +1/2 headings.
    Defects(MeasureArgs),
    /// Defect trajectories, their motion, distributions and MSD.
    Track(MeasureArgs),
    /// Orientational correlation g_N(r), ⟨cos 2Δθ⟩, S and the correlation length.
    Order(MeasureArgs),
    /// Phylogenetic distance τ_i and τ̄ (needs a lineage).
    Tau(MeasureArgs),
    /// Heterozygosity H0 = C_BY/A_B and its pair form (allele column, or ensemble via the lineage).
    Mixing(MeasureArgs),
    /// Finite-time Lyapunov exponents of the flow, raw and relative to the dilation.
    Ftle(MeasureArgs),
    /// Braid of the +1/2 defect trajectories (or of a t,id,x,y table): word, strands and
    /// finite-time braiding exponent per window (docs/ANALYSIS.md, "Braiding").
    Braid(BraidArgs),
    /// Strain counts, fractions and each strain's fixation and extinction time of a run with a
    /// strain table; over several runs or a sweep root, the fraction of runs where each strain
    /// fixed or went extinct with Wilson 95 % intervals (docs/ANALYSIS.md, "Strains").
    Strains(StrainsArgs),
}

/// Arguments of `colony analyze strains`.
#[derive(clap::Args, Clone, Debug)]
pub struct StrainsArgs {
    /// One run (directory or .gsd trajectory), several run directories, or sweep roots.
    #[arg(required = true, num_args = 1.., value_name = "RUN")]
    pub inputs: Vec<PathBuf>,
    /// Output directory [default: RUN/analysis, or ROOT/analysis for one sweep root; required for several RUNs].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Frames to count (as for the other measures); fixation and extinction are read off these.
    #[arg(long, default_value_t = CommonOptions::default().frames, allow_hyphen_values = true)]
    pub frames: String,
    /// Print the result as JSON on stdout instead of writing files.
    #[arg(long)]
    pub json: bool,
    /// Also the spatial measures of one run: strain-resolved H0, τ within and across strains,
    /// sectors versus radius, clone shapes, radial segregation (docs/ANALYSIS.md, "Strains in space").
    #[arg(long)]
    pub spatial: bool,
    /// With --spatial: a rod is at the front when its outermost point lies at most this far (l0)
    /// below the colony's edge (docs/ANALYSIS.md, "Strains at the front").
    #[arg(long, default_value_t = colony_analysis::strain_front::FrontParams::default().depth, value_name = "L0")]
    pub front_depth: f64,
    /// No progress display on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `colony analyze braid`.
#[derive(clap::Args, Clone, Debug)]
pub struct BraidArgs {
    /// Run directory (its analysis/tracks.csv, else defects linked anew), .gsd trajectory, or a
    /// trajectory table: columns t,id,x,y, or a tracks.csv of `colony analyze`.
    pub input: PathBuf,
    /// Window length T in the input's time unit [default: 5 sampling intervals (frames)].
    #[arg(long, allow_hyphen_values = true)]
    pub window: Option<f64>,
    /// Projection axis: angle in degrees, counter-clockwise from x.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub axis: f64,
    /// Output directory [default: INPUT/analysis for a run, <name>_analysis beside a table].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the result as JSON on stdout instead of writing braid.csv and braid.json.
    #[arg(long)]
    pub json: bool,
    /// No progress display on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of a single measure.
#[derive(clap::Args, Clone, Debug)]
pub struct MeasureArgs {
    /// Run directory, .gsd trajectory or CSV rod table.
    pub input: PathBuf,
    #[command(flatten)]
    pub common: CommonArgs,
    /// Print the result as JSON on stdout instead of writing files.
    #[arg(long)]
    pub json: bool,
}

impl AnalyzeArgs {
    /// The typed command.
    pub fn into_command(self) -> Result<AnalyzeCommand, AnalyzeError> {
        let (m, a) = match self.command {
            None => {
                let a = self.all;
                let input = a.input.ok_or_else(|| AnalyzeError::Input("no INPUT given".into()))?;
                return Ok(AnalyzeCommand::All(AnalyzeOptions {
                    input,
                    common: a.common.into(),
                    grids: a.grids.into(),
                    json: a.json,
                    timings: a.timings,
                }));
            }
            Some(MeasureCommand::Fields(a)) => (Measure::Fields, a),
            Some(MeasureCommand::Defects(a)) => (Measure::Defects, a),
            Some(MeasureCommand::Track(a)) => (Measure::Track, a),
            Some(MeasureCommand::Order(a)) => (Measure::Order, a),
            Some(MeasureCommand::Tau(a)) => (Measure::Tau, a),
            Some(MeasureCommand::Mixing(a)) => (Measure::Mixing, a),
            Some(MeasureCommand::Ftle(a)) => (Measure::Ftle, a),
            Some(MeasureCommand::Braid(b)) => {
                return Ok(AnalyzeCommand::Braid(BraidOptions {
                    input: b.input,
                    out: b.out,
                    window: b.window,
                    axis_degrees: b.axis,
                    json: b.json,
                    quiet: b.quiet,
                }))
            }
            Some(MeasureCommand::Strains(s)) => {
                return Ok(AnalyzeCommand::Strains(StrainsOptions {
                    inputs: s.inputs,
                    out: s.out,
                    frames: s.frames,
                    json: s.json,
                    spatial: s.spatial,
                    space: colony_analysis::strain_space::StrainSpaceParams {
                        front: colony_analysis::strain_front::FrontParams { depth: s.front_depth },
                        ..Default::default()
                    },
                    quiet: s.quiet,
                }))
            }
        };
        Ok(AnalyzeCommand::Measure(m, MeasureOptions { input: a.input, common: a.common.into(), json: a.json }))
    }
}

pub fn command() -> Command {
    <AnalyzeArgs as clap::Args>::augment_args(
        Command::new("analyze").about("Measure a run or a rod table: fields, defects, order, τ, mixing, FTLE, braid"),
    )
}

pub fn execute(m: &ArgMatches) -> anyhow::Result<u8> {
    let args = AnalyzeArgs::from_arg_matches(m)?;
    colony_analysis::run_analyze(&args.into_command()?)?;
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(argv: &[&str]) -> AnalyzeCommand {
        let m = command().try_get_matches_from(std::iter::once("analyze").chain(argv.iter().copied())).unwrap();
        AnalyzeArgs::from_arg_matches(&m).unwrap().into_command().unwrap()
    }

    #[test]
    fn arguments_become_the_typed_command() {
        match parse(&["defects", "r.csv", "--diameter", "0.1", "--frames", "-1", "--json", "-q"]) {
            AnalyzeCommand::Measure(Measure::Defects, o) => {
                assert_eq!(o.input, PathBuf::from("r.csv"));
                assert!(o.json);
                let want =
                    CommonOptions { diameter: Some(0.1), frames: "-1".into(), quiet: true, ..CommonOptions::default() };
                assert_eq!(o.common, want);
            }
            other => panic!("{other:?}"),
        }
        match parse(&["run", "--out", "o", "--ensemble", "2", "--grids", "all"]) {
            AnalyzeCommand::All(o) => {
                assert_eq!(o.input, PathBuf::from("run"));
                assert_eq!(o.grids, GridOutput::All);
                assert!(!o.json);
                let want = CommonOptions { out: Some("o".into()), ensemble: 2, ..CommonOptions::default() };
                assert_eq!(o.common, want);
            }
            other => panic!("{other:?}"),
        }
        for (name, m) in ["fields", "defects", "track", "order", "tau", "mixing", "ftle"].iter().zip(Measure::ALL) {
            assert!(matches!(parse(&[name, "x"]), AnalyzeCommand::Measure(k, _) if k == m && m.name() == *name));
        }
        match parse(&["braid", "run", "--window", "0.25", "--axis", "-30", "--json", "-q"]) {
            AnalyzeCommand::Braid(o) => {
                let want = BraidOptions {
                    input: "run".into(),
                    out: None,
                    window: Some(0.25),
                    axis_degrees: -30.0,
                    json: true,
                    quiet: true,
                };
                assert_eq!(o, want);
            }
            other => panic!("{other:?}"),
        }
        match parse(&["strains", "a", "b", "--frames", "::2", "--json"]) {
            AnalyzeCommand::Strains(o) => {
                let want = StrainsOptions {
                    inputs: vec!["a".into(), "b".into()],
                    out: None,
                    frames: "::2".into(),
                    json: true,
                    spatial: false,
                    space: Default::default(),
                    quiet: false,
                };
                assert_eq!(o, want);
            }
            other => panic!("{other:?}"),
        }
        match parse(&["braid", "t.csv", "--out", "o"]) {
            AnalyzeCommand::Braid(o) => assert_eq!((o.window, o.axis_degrees, o.out), (None, 0.0, Some("o".into()))),
            other => panic!("{other:?}"),
        }
    }
}
