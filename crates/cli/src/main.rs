//! `hymas`: the command-line program over the hymas crates. Each subcommand lives in its own
//! module and only parses flags, calls a library and prints; the work is in the crates.

mod config;
mod rbf_cmd;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// hymas: a hybrid multi-agent architecture for cooperating robot teams.
#[derive(Debug, Parser)]
#[command(name = "hymas", version, about)]
struct Cli {
    /// A TOML file overriding any default parameter (see `hymas config show`).
    #[arg(long, global = true, value_name = "FILE")]
    config: Option<PathBuf>,

    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Show the configuration.
    #[command(subcommand)]
    Config(config::ConfigCommand),
    /// Train and use Gaussian RBF networks.
    #[command(subcommand)]
    Rbf(rbf_cmd::RbfCommand),
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(2)
        }
    }
}

fn run() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    let config = config::Config::load(cli.config.as_deref())?;
    match cli.command {
        Command::Config(command) => config::run(command, &config),
        Command::Rbf(command) => rbf_cmd::run(command),
    }
}
