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
    pub shoot: hymas_lab::ShootConfig,
    /// The soccer team and its matches.
    pub team: hymas_team::TeamConfig,
}

impl Config {
    /// The defaults, overridden by `path` when one is given.
    pub fn load(path: Option<&Path>) -> anyhow::Result<Self> {
        let Some(path) = path else {
            return Ok(Self::default());
        };
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read config file {}", path.display()))?;
        let document = toml::Deserializer::parse(&text)
            .with_context(|| format!("config file {} is not valid TOML", path.display()))?;
        let config: Self = serde_path_to_error::deserialize(document).map_err(|error| {
            anyhow::anyhow!(
                "config file {}: key `{}`: {}",
                path.display(),
                error.path(),
                error.inner()
            )
        })?;
        let invalid = |error: &dyn std::fmt::Display| {
            anyhow::anyhow!("config file {}: {error}", path.display())
        };
        config.sim.validate().map_err(|e| invalid(&e))?;
        config.shoot.validate().map_err(|e| invalid(&e))?;
        config.team.validate().map_err(|e| invalid(&e))?;
        Ok(config)
    }

    /// The settings of a shooting experiment.
    pub fn experiment(&self) -> hymas_lab::ExperimentConfig {
        hymas_lab::ExperimentConfig {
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

pub fn run(command: ConfigCommand, config: &Config) -> anyhow::Result<std::process::ExitCode> {
    match command {
        ConfigCommand::Show => print!("{}", toml::to_string(config)?),
    }
    Ok(std::process::ExitCode::SUCCESS)
}
