//! A model's file: JSON with a format version, the policy, the networks and the physics
//! rbf-success's inputs are computed with; older formats still read.

use hymas_rbf::{NetworkFile, RbfNetwork};
use serde::{Deserialize, Serialize};

use super::inputs::DefenderInputs;
use super::inputs::JOINT_INPUTS;
use super::{ModelKind, Networks, Result, ShotModel, ShotModelError};
use crate::shooting::{PaperVariant, ShotPhysics};

/// The model file's format. Version 2 gave rbf-success its kinematic inputs and the
/// physics they are computed with; version 3 the factored success model (`miss_network`)
/// and the defenders facing the ball (`physics.faces_ball`). Version 2 files, and version
/// 1 rbf-paper files, are still read, and decide as they did.
pub const MODEL_FORMAT_VERSION: u32 = 3;

#[derive(Serialize, Deserialize)]
struct ModelFile {
    format_version: u32,
    policy: ModelKind,
    cv_score: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    physics: Option<ShotPhysics>,
    #[serde(default, skip_serializing_if = "is_paper")]
    paper_variant: PaperVariant,
    /// The one network, or a factored model's defender network.
    network: NetworkFile,
    /// A factored model's miss network.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    miss_network: Option<NetworkFile>,
}

impl ShotModel {
    /// The model as JSON.
    pub fn to_json(&self) -> Result<String> {
        let (network, miss_network) = match &self.networks {
            Networks::One(network) => (network.to_file(), None),
            Networks::Factored { defender, miss } => (defender.to_file(), Some(miss.to_file())),
        };
        let file = ModelFile {
            format_version: MODEL_FORMAT_VERSION,
            policy: self.kind,
            cv_score: self.cv_score,
            physics: self.physics.clone(),
            paper_variant: self.variant,
            network,
            miss_network,
        };
        serde_json::to_string_pretty(&file).map_err(|e| ShotModelError::Json(e.to_string()))
    }

    /// Reads a model written by [`ShotModel::to_json`].
    pub fn from_json(json: &str) -> Result<Self> {
        let file: ModelFile =
            serde_json::from_str(json).map_err(|e| ShotModelError::NotAModel(e.to_string()))?;
        let readable = matches!(file.format_version, 2 | MODEL_FORMAT_VERSION)
            || (file.format_version == 1 && file.policy == ModelKind::RbfPaper);
        if !readable {
            return Err(ShotModelError::Version {
                version: file.format_version,
                policy: file.policy,
            });
        }
        if file.policy == ModelKind::RbfSuccess && file.physics.is_none() {
            return Err(ShotModelError::NoPhysics);
        }
        if file.policy == ModelKind::RbfSuccess && file.paper_variant != PaperVariant::Paper {
            return Err(ShotModelError::ForeignField {
                field: "paper_variant",
                owner: ModelKind::RbfPaper,
                policy: ModelKind::RbfSuccess,
            });
        }
        let network = read_network(file.network, "network")?;
        let networks = match (file.policy, file.miss_network) {
            (ModelKind::RbfPaper, Some(_)) => {
                return Err(ShotModelError::ForeignField {
                    field: "miss_network",
                    owner: ModelKind::RbfSuccess,
                    policy: ModelKind::RbfPaper,
                });
            }
            (ModelKind::RbfPaper, None) => {
                check_shape(&network, "network", file.paper_variant.inputs())?;
                Networks::One(network)
            }
            (ModelKind::RbfSuccess, None) => {
                check_shape(&network, "network", JOINT_INPUTS)?;
                Networks::One(network)
            }
            (ModelKind::RbfSuccess, Some(miss)) => {
                let miss = read_network(miss, "miss_network")?;
                check_shape(&network, "network", DefenderInputs::COUNT)?;
                check_shape(&miss, "miss_network", 1)?;
                Networks::Factored {
                    defender: network,
                    miss: Box::new(miss),
                }
            }
        };
        Ok(Self {
            kind: file.policy,
            networks,
            physics: file.physics,
            variant: file.paper_variant,
            cv_score: file.cv_score,
        })
    }
}

fn is_paper(variant: &PaperVariant) -> bool {
    *variant == PaperVariant::Paper
}

fn read_network(file: NetworkFile, field: &'static str) -> Result<RbfNetwork> {
    RbfNetwork::from_file(file).map_err(|error| ShotModelError::Network { field, error })
}

/// Checks that the network in `field` has `inputs` inputs and one output.
fn check_shape(network: &RbfNetwork, field: &'static str, inputs: usize) -> Result<()> {
    if (network.n_inputs(), network.n_outputs()) == (inputs, 1) {
        return Ok(());
    }
    Err(ShotModelError::Shape {
        field,
        inputs,
        found_inputs: network.n_inputs(),
        found_outputs: network.n_outputs(),
    })
}
