//! `hymas sweep`: a grid of settings times seeds (`run`), and work too large for one machine
//! split into parts on a Slurm cluster and merged to what one machine prints (`slurm`).

pub(crate) mod grid;
pub(crate) mod slurm;

use std::path::Path;
use std::process::ExitCode;

use clap::Subcommand;

/// `hymas sweep` subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// A series for every combination of settings and every seed of a grid file, a row a
    /// cell.
    Run(grid::RunArgs),
    /// A series (or the experiment over seeds) as a Slurm job array, one task a part,
    /// merged when all are done.
    Slurm(slurm::SlurmArgs),
}

pub fn run(command: &SweepCommand, config: Option<&Path>) -> anyhow::Result<ExitCode> {
    match command {
        SweepCommand::Run(args) => grid::run(args, config),
        SweepCommand::Slurm(args) => slurm::run(args, config),
    }
}
