//! The lab's side of the learned shooting models ([`hymas_team::shooting::ShotModel`], which lives
//! with the team that shoots by it): the trials as the models' samples, fitting on them,
//! and the policies the models drive.

use hymas_team::shooting::{ModelKind, PaperVariant, ShotModel, ShotSample, Training};
use rand_chacha::ChaCha8Rng;

use crate::error::{LabError, Result};
use crate::policies::{PolicyKind, ShotPolicy};
use crate::protocol::TrialRecord;
use hymas_team::shooting::ShotPhysics;
use hymas_team::shooting::ShotSituation;

/// Fits the paper's regression, as `variant` says, on the successful trials of `trials`.
pub fn fit_paper(
    trials: &[TrialRecord],
    variant: PaperVariant,
    seed: u64,
) -> Result<(ShotModel, Training)> {
    // Only the headings variant reads the seen positions; the others learn from the stored
    // features, which every trial has.
    let needs_positions = variant == PaperVariant::Headings;
    let samples = samples(trials.iter().filter(|t| t.success), needs_positions, || {
        format!("rbf-paper {variant}")
    })?;
    Ok(ShotModel::train_paper_variant(&samples, variant, seed)?)
}

/// Fits rbf-success on every trial of `trials`, played with `physics`.
pub fn fit_success(
    trials: &[TrialRecord],
    physics: &ShotPhysics,
    seed: u64,
) -> Result<(ShotModel, Training)> {
    let samples = samples(trials.iter(), true, || "rbf-success".to_owned())?;
    Ok(ShotModel::train_success(&samples, physics, seed)?)
}

/// `trials` as the models' samples. A trial stored by an older hymas has no seen positions:
/// `model` cannot learn from it if it `needs_positions`, and otherwise sees its features
/// with the defenders at the origin.
fn samples<'a>(
    trials: impl Iterator<Item = &'a TrialRecord>,
    needs_positions: bool,
    model: impl Fn() -> String,
) -> Result<Vec<ShotSample>> {
    trials
        .map(|trial| {
            let situation = match trial.view() {
                Some(view) => view,
                None if needs_positions => {
                    return Err(LabError::NoPositions {
                        model: model(),
                        split: trial.split,
                        index: trial.index,
                    });
                }
                None => ShotSituation {
                    ball: [0.0; 2],
                    defenders: [hymas_sim::Pose::default(); 2],
                    features: trial.step1,
                    mouth: (trial.mouth[0], trial.mouth[1]),
                },
            };
            Ok(ShotSample {
                situation,
                step3: trial.step3,
                theta_s: trial.theta_s,
                end: trial.reason.end(),
            })
        })
        .collect()
}

/// The policy a model drives.
impl From<ModelKind> for PolicyKind {
    fn from(kind: ModelKind) -> Self {
        match kind {
            ModelKind::RbfPaper => PolicyKind::RbfPaper,
            ModelKind::RbfSuccess => PolicyKind::RbfSuccess,
        }
    }
}

impl PolicyKind {
    /// The model the policy follows, if it follows one.
    pub fn model(self) -> Option<ModelKind> {
        ModelKind::ALL
            .into_iter()
            .find(|model| PolicyKind::from(*model) == self)
    }
}

impl ShotPolicy for ShotModel {
    fn policy_kind(&self) -> PolicyKind {
        self.kind().into()
    }

    fn model_json(&self) -> Result<Option<String>> {
        Ok(Some(self.to_json()?))
    }

    fn choose(&self, view: &ShotSituation, _rng: &mut ChaCha8Rng) -> f64 {
        self.angle_for(view)
    }
}
