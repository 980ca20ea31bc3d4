//! `hymas`: the command-line program over the hymas crates. Each subcommand lives in its own
//! module and only parses flags, calls a library and prints; the work is in the crates.
//!
//! The program is this library plus a thin binary (`src/main.rs`), so the parsers of its
//! inputs can be fuzzed and tested from other crates: the CSV files of `hymas rbf`
//! ([`read_columns_from`]); the `--config` TOML is read by `hymas_lab::config::Config`.

mod commands;
mod support;

pub use commands::rbf::{MAX_CELL_MAGNITUDE, read_columns, read_columns_from};

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::support::say::tell;

/// hymas: a hybrid multi-agent architecture for cooperating robot teams.
#[derive(Debug, Parser)]
#[command(name = "hymas", version, about)]
struct Cli {
    /// A TOML file overriding any default parameter (see `hymas config show`).
    #[arg(long, global = true, value_name = "FILE")]
    config: Option<PathBuf>,

    /// Exit when the process with this id is no longer the parent: `hymas launch` passes
    /// its own, so that its processes end with it.
    #[arg(long, global = true, value_name = "PID", hide = true)]
    parent_pid: Option<u32>,

    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the simulator.
    #[command(subcommand)]
    Sim(commands::sim::SimCommand),
    /// Measure speed.
    #[command(subcommand)]
    Bench(commands::bench::BenchCommand),
    /// Show the configuration.
    #[command(subcommand)]
    Config(commands::config::ConfigCommand),
    /// The shooting experiment of Section 4.3 of the paper.
    #[command(subcommand)]
    Shoot(commands::shoot::ShootCommand),
    /// Assign roles to robots from abilities, cost and reward.
    #[command(subcommand)]
    Roles(commands::roles::RolesCommand),
    /// Train and use Gaussian RBF networks.
    #[command(subcommand)]
    Rbf(commands::rbf::RbfCommand),
    /// Serve the web viewer: live matches, replays and experiment trials.
    Serve(commands::serve::ServeArgs),
    /// Play a robot-soccer match (or a seeded series): hymas or simple on each side.
    Match(commands::r#match::args::MatchArgs),
    /// Merge the parts of a series or of the experiment over seeds (`--part I/K --out FILE`)
    /// into what one machine prints.
    Merge(commands::merge::MergeArgs),
    /// Split a series, or the experiment over seeds, over a Slurm cluster and merge it.
    #[command(subcommand)]
    Sweep(commands::sweep::SweepCommand),
    /// Play one team against any FIRASim-compatible simulator (`hymas sim serve`, FIRASim).
    Play(commands::play::PlayArgs),
    /// One process of a team whose agents talk over zenoh: the master, or a robot's agents.
    #[command(subcommand)]
    #[cfg(feature = "net")]
    Agent(commands::agent::AgentCommand),
    /// A match with every agent in a process of its own, with faults on schedule.
    #[cfg(feature = "net")]
    Launch(commands::launch::LaunchArgs),
    /// A team's certificates for `hymas agent --tls`: its authority, its agents'.
    #[command(subcommand)]
    #[cfg(feature = "net")]
    Certs(commands::certs::CertsCommand),
    /// One process of a team over zenoh (built with `--features net`).
    #[cfg(not(feature = "net"))]
    Agent(commands::without_net::WithoutNet),
    /// A match with every agent in a process of its own (built with `--features net`).
    #[cfg(not(feature = "net"))]
    Launch(commands::without_net::WithoutNet),
    /// A team's certificates (built with `--features net`).
    #[cfg(not(feature = "net"))]
    Certs(commands::without_net::WithoutNet),
}

/// Runs the program on its command line, `args` with the program's name first (as
/// `std::env::args_os()` gives it): what the `hymas` binary does.
pub fn main_with<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<T> = args.into_iter().collect();
    commands::parts::keep_command_line(
        (args.iter().skip(1))
            .map(|arg| arg.clone().into().to_string_lossy().into_owned())
            .collect(),
    );
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(error) => match support::flag_error::one_line(&error) {
            Some(line) => {
                tell!("error: {line}");
                return ExitCode::from(2);
            }
            None => error.exit(),
        },
    };
    match run(cli) {
        Ok(code) => code,
        Err(error) => {
            tell!("error: {error:#}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    if let Some(parent) = cli.parent_pid {
        support::interrupt::exit_with_parent(parent);
    }
    let config = hymas_lab::config::Config::load(cli.config.as_deref())?;
    support::output::protect_config(cli.config.as_deref());
    match cli.command {
        Command::Sim(command) => commands::sim::run(command, &config),
        Command::Bench(command) => commands::bench::run(command, cli.config.as_deref(), &config),
        Command::Config(command) => commands::config::run(command, &config),
        Command::Roles(command) => commands::roles::run(command),
        Command::Shoot(command) => commands::shoot::run(command, &config),
        Command::Rbf(command) => commands::rbf::run(command),
        Command::Serve(args) => commands::serve::run(args, &config),
        Command::Match(args) => commands::r#match::run(args, &config),
        Command::Merge(args) => commands::merge::run(&args),
        Command::Sweep(command) => commands::sweep::run(&command, cli.config.as_deref()),
        Command::Play(args) => commands::play::run(&args, &config),
        #[cfg(feature = "net")]
        Command::Agent(command) => commands::agent::run(command, &config),
        #[cfg(feature = "net")]
        Command::Launch(args) => commands::launch::run(&args, cli.config.as_deref(), &config),
        #[cfg(feature = "net")]
        Command::Certs(command) => commands::certs::run(command),
        #[cfg(not(feature = "net"))]
        Command::Agent(_) => commands::without_net::refuse("agent"),
        #[cfg(not(feature = "net"))]
        Command::Launch(_) => commands::without_net::refuse("launch"),
        #[cfg(not(feature = "net"))]
        Command::Certs(_) => commands::without_net::refuse("certs"),
    }
}
