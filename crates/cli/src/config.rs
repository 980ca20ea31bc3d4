//! The whole configuration: every crate's parameters under one TOML document, defaults
//! first, then the file given with `--config`.

use std::path::Path;

use anyhow::Context;
use clap::Subcommand;
use serde::{Deserialize, Serialize};

/// Every parameter hymas uses, one section per crate.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// The simulated world.
    pub sim: hymas_sim::SimConfig,
    /// The shooting experiment's protocol.
    pub shoot: hymas_lab::protocol::ShootConfig,
    /// The soccer team and its matches.
    pub team: hymas_team::r#match::TeamConfig,
}

impl Config {
    /// The defaults, overridden by `path` when one is given.
    pub fn load(path: Option<&Path>) -> anyhow::Result<Self> {
        let Some(path) = path else {
            return Ok(Self::default());
        };
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read config file {}", path.display()))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The defaults, overridden by `text`, a TOML document; `name` (the file's name) starts
    /// every error. A document naming an unknown key, a wrong type or an out-of-range value
    /// is refused, so a config this returns passes every crate's `validate`.
    pub fn parse(text: &str, name: &str) -> anyhow::Result<Self> {
        let document = toml::Deserializer::parse(text)
            .with_context(|| format!("config file {name} is not valid TOML"))?;
        let config: Self = serde_path_to_error::deserialize(document).map_err(|error| {
            anyhow::anyhow!(
                "config file {name}: key `{}`: {}",
                error.path(),
                error.inner()
            )
        })?;
        let invalid =
            |error: &dyn std::fmt::Display| anyhow::anyhow!("config file {name}: {error}");
        config.sim.validate().map_err(|e| invalid(&e))?;
        config.shoot.validate().map_err(|e| invalid(&e))?;
        config.team.validate().map_err(|e| invalid(&e))?;
        Ok(config)
    }

    /// The settings of a shooting experiment.
    pub fn experiment(&self) -> hymas_lab::experiments::ExperimentConfig {
        hymas_lab::experiments::ExperimentConfig {
            sim: self.sim.clone(),
            shoot: self.shoot.clone(),
        }
    }
}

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
