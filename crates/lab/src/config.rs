//! The whole configuration: every crate's parameters under one TOML document, defaults
//! first, then the file given with `--config`. Checked once, here, so that whatever takes a
//! [`Config`] (the command line, a binding) gets settings every crate accepts.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::experiments::ExperimentConfig;

/// Every parameter hymas uses, one section per crate.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// The simulated world.
    pub sim: hymas_sim::SimConfig,
    /// The shooting experiment's protocol.
    pub shoot: crate::protocol::ShootConfig,
    /// The soccer team and its matches.
    pub team: hymas_team::matches::TeamConfig,
}

impl Config {
    /// The defaults, overridden by `path` when one is given.
    pub fn load(path: Option<&Path>) -> Result<Self> {
        let Some(path) = path else {
            return Ok(Self::default());
        };
        let text = std::fs::read_to_string(path).map_err(|why| LabError::ConfigUnreadable {
            file: path.display().to_string(),
            why,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The defaults, overridden by `text`, a TOML document; `name` (the file's name) starts
    /// every error. A document naming an unknown key, a wrong type or an out-of-range value
    /// is refused, so a config this returns passes every crate's `validate`.
    pub fn parse(text: &str, name: &str) -> Result<Self> {
        let document = toml::Deserializer::parse(text).map_err(|error| LabError::ConfigSyntax {
            file: name.to_owned(),
            message: error.to_string(),
        })?;
        let value = |message: String| LabError::ConfigValue {
            file: name.to_owned(),
            message,
        };
        let config: Self = serde_path_to_error::deserialize(document)
            .map_err(|error| value(format!("key `{}`: {}", error.path(), error.inner())))?;
        config.sim.validate().map_err(|e| value(e.to_string()))?;
        config.shoot.validate().map_err(|e| value(e.to_string()))?;
        config.team.validate().map_err(|e| value(e.to_string()))?;
        Ok(config)
    }

    /// The settings of a shooting experiment.
    pub fn experiment(&self) -> ExperimentConfig {
        ExperimentConfig {
            sim: self.sim.clone(),
            shoot: self.shoot.clone(),
        }
    }
}
