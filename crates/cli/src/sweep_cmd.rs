//! `colony sweep`: mounts colony-sweep's subcommands; tasks run this same binary.

use crate::UsageError;
use anyhow::Result;
use clap::{ArgMatches, Command, FromArgMatches, Subcommand};
use colony_sweep::SweepCommand;

pub fn command() -> Command {
    // the about is set after augmenting: the derive would otherwise replace it
    SweepCommand::augment_subcommands(Command::new("sweep").subcommand_required(true))
        .about("Sweeps of colonies (aspect ratios × seeds, any config field), locally or as SLURM job arrays; resumable; aggregated")
}

pub fn execute(m: &ArgMatches) -> Result<u8> {
    let cmd = SweepCommand::from_arg_matches(m).map_err(|e| UsageError(e.to_string()))?;
    let exe = std::env::current_exe()?;
    Ok(crate::exit::outcome_code(colony_sweep::execute(cmd, &exe)?))
}
