//! The whole configuration: every crate's parameters under one TOML document, defaults
//! first, then the file given with `--config`. Checked once, here, so that whatever takes a
//! [`Config`] (the command line, a binding) gets settings every crate accepts.

use std::path::Path;

use hymas_team::matches::{TeamConfig, ValidTeamConfig};
use serde::{Deserialize, Serialize};

use crate::error::{LabError, Result};
use crate::experiments::ExperimentConfig;

/// Every parameter hymas uses, one section per crate. Written as the TOML document it was
/// read from; read only through [`Config::parse`], which checks every section.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Config {
    /// The simulated world.
    pub sim: hymas_sim::SimConfig,
    /// The shooting experiment's protocol.
    pub shoot: crate::protocol::ShootConfig,
    /// The soccer team and its matches, checked.
    pub team: ValidTeamConfig,
}

/// The document as written, before its sections are checked.
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Document {
    sim: hymas_sim::SimConfig,
    shoot: crate::protocol::ShootConfig,
    team: TeamConfig,
}

impl Default for Document {
    fn default() -> Self {
        let Config { sim, shoot, team } = Config::default();
        Self {
            sim,
            shoot,
            team: team.into_inner(),
        }
    }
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
    /// is refused, so a config this returns passes every crate's `check`.
    pub fn parse(text: &str, name: &str) -> Result<Self> {
        let document = toml::Deserializer::parse(text).map_err(|error| LabError::ConfigSyntax {
            file: name.to_owned(),
            message: error.to_string(),
        })?;
        let value = |message: String| LabError::ConfigValue {
            file: name.to_owned(),
            message,
        };
        let Document { sim, shoot, team } = serde_path_to_error::deserialize(document)
            .map_err(|error| value(format!("key `{}`: {}", error.path(), error.inner())))?;
        sim.check().map_err(|e| value(e.to_string()))?;
        shoot.check().map_err(|e| value(e.to_string()))?;
        let team = team.check().map_err(|e| value(e.to_string()))?;
        Ok(Self { sim, shoot, team })
    }

    /// The settings of a shooting experiment.
    pub fn experiment(&self) -> ExperimentConfig {
        ExperimentConfig {
            sim: self.sim.clone(),
            shoot: self.shoot.clone(),
        }
    }
}
