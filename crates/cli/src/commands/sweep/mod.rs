//! `hymas sweep`: work too large for one machine, split into parts on a cluster and merged
//! to what one machine prints.

pub(crate) mod slurm;

use std::path::Path;
use std::process::ExitCode;

use clap::Subcommand;

/// `hymas sweep` subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// A series (or the experiment over seeds) as a Slurm job array, one task a part,
    /// merged when all are done.
    Slurm(slurm::SlurmArgs),
}

pub fn run(command: &SweepCommand, config: Option<&Path>) -> anyhow::Result<ExitCode> {
    match command {
        SweepCommand::Slurm(args) => slurm::run(args, config),
    }
}
