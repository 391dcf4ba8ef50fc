//! `colony`: grow colonies of rod-shaped bacteria and analyse them.
//!
//! This binary only wires the library crates together: argument parsing,
//! error reporting and exit codes (0 success, 1 failure during a run, 2 bad input).

mod bench_cmd;
mod progress;
mod run_cmd;
mod sweep_cmd;
mod validate_cmd;

use clap::{Arg, ArgAction, Command};
use std::process::ExitCode;

/// An error that is the user's input, not a failure: exit code 2.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

fn cli() -> Command {
    Command::new("colony")
        .version(env!("CARGO_PKG_VERSION"))
        .about("Growing colonies of rod-shaped bacteria as active nematics: simulation and analysis")
        .subcommand_required(true)
        .arg_required_else_help(true)
        .arg(
            Arg::new("threads")
                .long("threads")
                .global(true)
                .value_parser(clap::value_parser!(usize))
                .help("worker threads (default: RAYON_NUM_THREADS, else all cores)")
                .action(ArgAction::Set),
        )
        .subcommand(run_cmd::command())
        .subcommand(sweep_cmd::command())
        .subcommand(bench_cmd::command())
        .subcommand(validate_cmd::command())
        .subcommand(<colony_analysis::AnalyzeArgs as clap::Args>::augment_args(
            Command::new("analyze").about("Measure a run or a rod table: fields, defects, order, τ, mixing, FTLE"),
        ))
        .subcommand(colony_figures::figures_command())
        .subcommand(colony_figures::report_command())
        .subcommand(colony_figures::movie_command())
}

fn main() -> ExitCode {
    let matches = match cli().try_get_matches() {
        Ok(m) => m,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    if let Some(&n) = matches.get_one::<usize>("threads") {
        if n == 0 {
            eprintln!("error: invalid value for `--threads`: 0 (expected an integer ≥ 1)");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n).build_global() {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::from(1);
        }
    }
    let result: anyhow::Result<u8> = match matches.subcommand() {
        Some(("run", m)) => run_cmd::execute(m).map(|()| 0),
        Some(("sweep", m)) => sweep_cmd::execute(m),
        Some(("bench", m)) => bench_cmd::execute(m).map(|()| 0),
        Some(("validate-integrators", m)) => validate_cmd::execute(m).map(|()| 0),
        Some(("analyze", m)) => <colony_analysis::AnalyzeArgs as clap::FromArgMatches>::from_arg_matches(m)
            .map_err(anyhow::Error::from)
            .and_then(|a| {
                colony_analysis::run_cli(a).map(|()| 0).map_err(|e| {
                    if e.is_bad_input() {
                        UsageError(e.to_string()).into()
                    } else {
                        anyhow::Error::new(e)
                    }
                })
            }),
        Some(("figures", m)) => Ok(colony_figures::run_figures(m)),
        Some(("report", m)) => Ok(colony_figures::run_report(m)),
        Some(("movie", m)) => Ok(colony_figures::run_movie(m)),
        _ => unreachable!("subcommand_required"),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            if let Some(u) = e.downcast_ref::<UsageError>() {
                eprintln!("error: {u}");
                ExitCode::from(2)
            } else {
                eprintln!("error: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}
