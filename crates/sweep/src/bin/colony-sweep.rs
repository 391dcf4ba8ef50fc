//! Stand-alone driver for the sweep with an explicit `colony` executable: `colony-sweep --colony-exe PATH
//! <plan|run|task|slurm|status|aggregate> ...`. The `colony` binary mounts the same commands as
//! `colony sweep`; this one exists so the sweep can be driven (and tested, also through SLURM) with any
//! program that implements `run` and `analyze`.

use clap::Parser;
use colony_sweep::{execute_with, Context, SweepCommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "colony-sweep", version, about = "Sweeps of colony runs: local pool, SLURM arrays, aggregation")]
struct Cli {
    /// The program that implements `run --config F --out D --force` and `analyze D --out D/analysis`.
    #[arg(long)]
    colony_exe: PathBuf,
    #[command(subcommand)]
    cmd: SweepCommand,
}

fn main() {
    let cli = Cli::parse();
    let colony_exe = std::path::absolute(&cli.colony_exe).unwrap_or(cli.colony_exe);
    let mut ctx = Context::new(&colony_exe);
    let me = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("colony-sweep"));
    ctx.driver = vec![me.into(), "--colony-exe".into(), colony_exe.into()];
    match execute_with(cli.cmd, &ctx) {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("colony-sweep: error: {e}");
            std::process::exit(2);
        }
    }
}
