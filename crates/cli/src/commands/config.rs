//! `hymas config show`: every parameter, defaults overridden by `--config`, as TOML.

use clap::Subcommand;
use hymas_lab::config::Config;

/// `hymas config ...`
#[derive(Debug, Subcommand)]
pub enum ConfigCommand {
    /// Print every default parameter as TOML.
    Show,
}

/// Runs `hymas config ...`.
pub fn run(command: ConfigCommand, config: &Config) -> anyhow::Result<std::process::ExitCode> {
    match command {
        ConfigCommand::Show => crate::support::say::say!("{}", toml::to_string(config)?.trim_end()),
    }
    Ok(std::process::ExitCode::SUCCESS)
}
