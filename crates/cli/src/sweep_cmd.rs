//! `colony sweep` (and the `colony-sweep` driver, src/bin/colony-sweep.rs): the sweep's arguments
//! (clap derive), parsed into colony-sweep's [`SweepCommand`]; tasks run this same binary.

use anyhow::Result;
use clap::{ArgMatches, Command, FromArgMatches, Subcommand};
use colony_sweep::{Preset, SweepCommand, SweepSource};
use std::path::PathBuf;

/// Which sweep: a manifest file or a built-in preset.
#[derive(Debug, Clone, clap::Args)]
pub struct SourceArgs {
    /// The sweep manifest (TOML: [base], [axes], out, optional [slurm], analyze).
    #[arg(required_unless_present = "preset", conflicts_with = "preset")]
    pub manifest: Option<PathBuf>,
    /// Use a built-in manifest instead of a file.
    #[arg(long, value_enum)]
    pub preset: Option<PresetArg>,
    /// Output root, overriding the manifest's `out` (relative to the current directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl From<SourceArgs> for SweepSource {
    fn from(s: SourceArgs) -> SweepSource {
        SweepSource { manifest: s.manifest, preset: s.preset.map(Preset::from), out: s.out }
    }
}

/// Built-in manifests (`--preset`): colony-sweep's [`Preset`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PresetArg {
    /// The seed study (Schwarzendahl & Beller 2022): aspect ratios 1..15, 10 seeds each, 25,000 rods.
    Paper,
    /// A few aspect ratios, two seeds, 400-cell colonies: a smoke test of the whole pipeline.
    Quick,
    /// Issue 19's study: one mutant (f = 0.9, 1, 1.1) at N0 = 100, aspect ratios 2, 5, 10, 20 seeds, 10,000 rods.
    Genetics,
    /// Issue 20's study: nutrient-limited colonies, one mutant (f = 1.1) at the rim at N0 = 1,000, aspect ratios
    /// 2, 5, 10, 30 seeds, 10,000 rods.
    Range,
    /// Issue 20's sectors: nutrient-limited colonies, two neutral strains 50/50 at random at N0 = 1,000, aspect
    /// ratios 2, 5, 10, 30 seeds, 10,000 rods.
    RangeMixed,
    /// Issue 20's sectors with a growth layer ≈ 3× thinner (nutrient diffusion 10): as range-mixed otherwise.
    RangeMixedThin,
    /// Issue 20's surfing with a growth layer ≈ 3× thinner (nutrient diffusion 10): as range otherwise.
    RangeThin,
}

impl From<PresetArg> for Preset {
    fn from(p: PresetArg) -> Preset {
        match p {
            PresetArg::Paper => Preset::Paper,
            PresetArg::Quick => Preset::Quick,
            PresetArg::Genetics => Preset::Genetics,
            PresetArg::Range => Preset::Range,
            PresetArg::RangeMixed => Preset::RangeMixed,
            PresetArg::RangeMixedThin => Preset::RangeMixedThin,
            PresetArg::RangeThin => Preset::RangeThin,
        }
    }
}

/// `colony sweep` subcommands.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum SweepArgs {
    /// Print the task table (index, axis values, directory) without running anything.
    Plan {
        #[command(flatten)]
        source: SourceArgs,
        /// Also write the resolved manifest (absolute `out`) to this file, e.g. to edit a preset.
        #[arg(long)]
        write: Option<PathBuf>,
    },
    /// Run the sweep on this machine, skipping complete tasks.
    Run {
        #[command(flatten)]
        source: SourceArgs,
        /// Number of colonies run at once (default: the number of CPUs).
        #[arg(long, short = 'j')]
        jobs: Option<usize>,
    },
    /// Run one task (what each SLURM array task does).
    Task {
        #[command(flatten)]
        source: SourceArgs,
        /// Task number (0-based; the SLURM array index).
        #[arg(long)]
        index: usize,
    },
    /// Write the SLURM job-array and aggregation scripts under <out>/slurm/, optionally submit them.
    Slurm {
        #[command(flatten)]
        source: SourceArgs,
        /// Submit with `sbatch --parsable` (array, then aggregation with --dependency=afterok).
        #[arg(long)]
        submit: bool,
        /// Do not write or submit the aggregation job.
        #[arg(long)]
        no_aggregate: bool,
    },
    /// Report done / running / failed / missing tasks (exit code 0 only when all are done).
    Status {
        #[command(flatten)]
        source: SourceArgs,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// Do not ask squeue.
        #[arg(long)]
        no_squeue: bool,
    },
    /// Analyse finished tasks lacking a summary, then write the across-run tables to <out>/aggregate/.
    Aggregate {
        #[command(flatten)]
        source: SourceArgs,
        /// Do not run `colony analyze` for finished tasks without summary.json (leave them out).
        #[arg(long)]
        no_analyze: bool,
        /// Do not draw the aspect-ratio figures (`colony figures <out>` into <out>/aggregate/figures).
        #[arg(long)]
        no_figures: bool,
    },
}

impl From<SweepArgs> for SweepCommand {
    fn from(a: SweepArgs) -> SweepCommand {
        match a {
            SweepArgs::Plan { source, write } => SweepCommand::Plan { source: source.into(), write },
            SweepArgs::Run { source, jobs } => SweepCommand::Run { source: source.into(), jobs },
            SweepArgs::Task { source, index } => SweepCommand::Task { source: source.into(), index },
            SweepArgs::Slurm { source, submit, no_aggregate } => {
                SweepCommand::Slurm { source: source.into(), submit, no_aggregate }
            }
            SweepArgs::Status { source, json, no_squeue } => {
                SweepCommand::Status { source: source.into(), json, no_squeue }
            }
            SweepArgs::Aggregate { source, no_analyze, no_figures } => {
                SweepCommand::Aggregate { source: source.into(), no_analyze, no_figures }
            }
        }
    }
}

pub fn command() -> Command {
    // the about is set after augmenting: the derive would otherwise replace it
    SweepArgs::augment_subcommands(Command::new("sweep").subcommand_required(true))
        .about("Sweeps of colonies (aspect ratios × seeds, any config field), locally or as SLURM job arrays; resumable; aggregated")
}

pub fn execute(m: &ArgMatches) -> Result<u8> {
    let args = SweepArgs::from_arg_matches(m).map_err(|e| crate::exit::UsageError(e.to_string()))?;
    let exe = std::env::current_exe()?;
    let cmd: SweepCommand = args.into();
    validate_tasks(&cmd)?;
    Ok(crate::exit::outcome_code(colony_sweep::execute(cmd, &exe)?))
}

/// Before `plan`, `run`, `task` or `slurm` does anything, every task's config (the `[base]`
/// table with the task's axis values) is validated as `colony run --config` would: a
/// misspelt axis or `[base]` key, or a value out of range, is bad input (exit 2) naming the
/// task and the field, not a failure of every task at run time. A manifest that does not
/// load is left to the sweep command to report.
fn validate_tasks(cmd: &SweepCommand) -> Result<()> {
    let (source, only) = match cmd {
        SweepCommand::Plan { source, .. } | SweepCommand::Run { source, .. } | SweepCommand::Slurm { source, .. } => {
            (source, None)
        }
        SweepCommand::Task { source, index } => (source, Some(*index)),
        SweepCommand::Status { .. } | SweepCommand::Aggregate { .. } => return Ok(()),
    };
    let Ok(manifest) = source.load() else { return Ok(()) };
    let indices: Vec<usize> = match only {
        Some(i) => vec![i],
        None => (0..colony_sweep::plan::n_tasks(&manifest)).collect(),
    };
    for i in indices {
        let Ok(task) = colony_sweep::plan::task(&manifest, i) else { return Ok(()) };
        if let Err(e) = colony_sim::Params::from_toml_table(task.config.clone()) {
            let values: Vec<String> =
                task.params.iter().map(|(k, v)| format!("{k} = {}", colony_sweep::plan::value_label(v))).collect();
            let with = if values.is_empty() { String::new() } else { format!(" ({})", values.join(", ")) };
            return Err(crate::exit::UsageError(format!(
                "{}: task {i}{with}: config not valid for `colony run`: {e}",
                manifest_name(source)
            ))
            .into());
        }
    }
    Ok(())
}

fn manifest_name(source: &colony_sweep::SweepSource) -> String {
    match (&source.manifest, source.preset) {
        (Some(p), _) => p.display().to_string(),
        (None, Some(p)) => format!("preset {}", p.name()),
        (None, None) => "manifest".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The derive enum mounts under the builder-made `colony` command.
    #[test]
    fn mounts_as_a_builder_subcommand() {
        let app = Command::new("colony").subcommand(command());
        let m = app.try_get_matches_from(["colony", "sweep", "run", "m.toml", "-j", "3"]).unwrap();
        let (name, sub) = m.subcommand().unwrap();
        assert_eq!(name, "sweep");
        match SweepArgs::from_arg_matches(sub).unwrap().into() {
            SweepCommand::Run { source, jobs } => {
                assert_eq!(source.manifest.as_deref(), Some(Path::new("m.toml")));
                assert_eq!(jobs, Some(3));
            }
            other => panic!("{other:?}"),
        }
        let m = Command::new("colony")
            .subcommand(command())
            .try_get_matches_from(["colony", "sweep", "status", "--preset", "quick", "--out", "o", "--json"])
            .unwrap();
        let want = SweepCommand::Status {
            source: SweepSource { manifest: None, preset: Some(Preset::Quick), out: Some("o".into()) },
            json: true,
            no_squeue: false,
        };
        assert_eq!(SweepCommand::from(SweepArgs::from_arg_matches(m.subcommand().unwrap().1).unwrap()), want);
    }
}
