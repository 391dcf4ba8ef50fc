//! Stand-alone driver for the sweep with an explicit `colony` executable: `colony-sweep --colony-exe PATH
//! <plan|run|task|slurm|status|aggregate> ...`. The `colony` binary mounts the same commands as
//! `colony sweep`; this one exists so the sweep can be driven (and tested, also through SLURM) with any
//! program that implements `run` and `analyze`. It shares `colony sweep`'s arguments (sweep_cmd.rs) and
//! exit codes (exit.rs).

#[allow(dead_code)]
#[path = "../exit.rs"]
mod exit;
#[allow(dead_code)]
#[path = "../sweep_cmd.rs"]
mod sweep_cmd;

use clap::Parser;
use colony_sweep::{execute_with, Context};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "colony-sweep", version, about = "Sweeps of colony runs: local pool, SLURM arrays, aggregation")]
struct Cli {
    /// The program that implements `run --config F --out D --force` and `analyze D --out D/analysis`.
    #[arg(long)]
    colony_exe: PathBuf,
    #[command(subcommand)]
    cmd: sweep_cmd::SweepArgs,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(exit::clap_exit_code(&e));
        }
    };
    let colony_exe = std::path::absolute(&cli.colony_exe).unwrap_or(cli.colony_exe);
    let mut ctx = Context::new(&colony_exe);
    let me = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("colony-sweep"));
    ctx.driver = vec![me.into(), "--colony-exe".into(), colony_exe.into()];
    match execute_with(cli.cmd.into(), &ctx) {
        Ok(code) => ExitCode::from(exit::outcome_code(code)),
        Err(e) => {
            let e = anyhow::Error::from(e);
            eprintln!("colony-sweep: error: {}", exit::message(&e));
            ExitCode::from(exit::exit_code(&e))
        }
    }
}
