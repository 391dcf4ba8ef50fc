//! `colony`: grow colonies of rod-shaped bacteria and analyse them.
//!
//! This binary only wires the library crates together: argument parsing (all clap code
//! lives here), error reporting and exit codes (0 success, 1 failure during a run, 2 bad
//! input; decided in [`exit`]).

mod analyze_cmd;
mod bench_cmd;
mod exit;
mod figures_cmd;
mod progress;
mod run_cmd;
mod sweep_cmd;
mod validate_cmd;

use clap::{Arg, ArgAction, Command};
pub use exit::UsageError;
use std::process::ExitCode;

fn cli() -> Command {
    Command::new("colony")
        .version(concat!(env!("CARGO_PKG_VERSION"), " (commit ", env!("COLONY_COMMIT"), ")"))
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
        .subcommand(analyze_cmd::command())
        .subcommand(figures_cmd::figures_command())
        .subcommand(figures_cmd::report_command())
        .subcommand(figures_cmd::movie_command())
}

fn main() -> ExitCode {
    let matches = match cli().try_get_matches() {
        Ok(m) => m,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(exit::clap_exit_code(&e));
        }
    };
    let result = threads(&matches).and_then(|()| dispatch(&matches));
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {}", exit::message(&e));
            ExitCode::from(exit::exit_code(&e))
        }
    }
}

/// The global `--threads`: the size of rayon's pool.
fn threads(matches: &clap::ArgMatches) -> anyhow::Result<()> {
    if let Some(&n) = matches.get_one::<usize>("threads") {
        if n == 0 {
            return Err(UsageError("invalid value for `--threads`: 0 (expected an integer ≥ 1)".into()).into());
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new().num_threads(n).build_global() {
            anyhow::bail!("cannot start {n} threads: {e}");
        }
    }
    Ok(())
}

/// Runs the subcommand: `Ok(exit code)` of its outcome, or its error.
fn dispatch(matches: &clap::ArgMatches) -> anyhow::Result<u8> {
    match matches.subcommand() {
        Some(("run", m)) => run_cmd::execute(m).map(|()| 0),
        Some(("sweep", m)) => sweep_cmd::execute(m),
        Some(("bench", m)) => bench_cmd::execute(m).map(|()| 0),
        Some(("validate-integrators", m)) => validate_cmd::execute(m).map(|()| 0),
        Some(("analyze", m)) => analyze_cmd::execute(m),
        Some(("figures", m)) => figures_cmd::execute_figures(m),
        Some(("report", m)) => figures_cmd::execute_report(m),
        Some(("movie", m)) => figures_cmd::execute_movie(m),
        _ => unreachable!("subcommand_required"),
    }
}
