//! The learned shooting decisions: the paper's RBF regression and a success-probability
//! model, trained on shots ([`ShotSample`]: what the shooter saw, its angle, how it ended)
//! and saved as JSON. The lab trains them on its experiments; a match's attacker
//! asks them through [`ShotDecision`].
//!
//! Both learn from what the shooter sees when it decides (the lab's Step 1). The
//! regression also learns from each shot mirrored in the ball-to-goal line (defenders
//! swapped so defender 1 stays the clockwise one, every angle negated): the protocol is
//! symmetric in that line but for the far walls, and the mirror doubles the data at no
//! cost. The success model's inputs are the same for
//! a trial and its mirror, so it needs no such help: they are what the protocol's
//! kinematics ([`ShotPhysics`]) say about each defender and the candidate shot.
//!
//! When every shot says which defender touched the ball (the lab's trials do), the success
//! model is factored: a shot scores when neither defender intercepts it and it does not
//! miss, so P(goal) = (1 - p(d1)) (1 - p(d2)) (1 - q), with one network p of a defender's
//! own two inputs, shared by both defenders, and one q of the margin to the post. Each
//! shot then teaches p twice, on two inputs rather than five. A match's records say only
//! that an opponent touched the ball, so a team learning during play fits the joint
//! network of all five inputs instead.

use hymas_rbf::RbfNetwork;
use serde::{Deserialize, Serialize};

use crate::shooting::{PaperVariant, ShotDecision, ShotPhysics, ShotSituation};

mod file;
mod inputs;
mod sample;
#[cfg(test)]
mod tests;
mod training;

pub use file::MODEL_FORMAT_VERSION;
pub use sample::{ShotEnd, ShotSample};
pub use training::{SuccessSettings, Training};

use inputs::{SuccessParts, best_factored, factored_probability, probability};

/// A model that cannot be trained, read or written.
#[derive(Debug, thiserror::Error)]
pub enum ShotModelError {
    /// A network of the model could not be trained: which (`rbf-success`, or `rbf-success,
    /// its miss network`), and why.
    #[error("{network}: {error}")]
    Fit {
        /// The model, and the network of it.
        network: String,
        /// What the RBF trainer said.
        error: hymas_rbf::RbfError,
    },
    /// The shots do not make a data set (a value that is not a number, say).
    #[error(transparent)]
    Data(hymas_rbf::RbfError),
    /// Fewer shots than a model learns from.
    #[error("{policy} needs at least 20 training trials, the collection has {trials}")]
    TooFewTrials {
        /// The model.
        policy: ModelKind,
        /// The shots given.
        trials: usize,
    },
    /// The Step 3 variant learns from Step 3 records, and a shot has none.
    #[error("rbf-paper {variant}: successful shot {shot} has no Step 3 record")]
    NoStep3 {
        /// The variant.
        variant: PaperVariant,
        /// The successful shot's index among the successes.
        shot: usize,
    },
    /// The text is not a model file.
    #[error("not a hymas shooting model: {0}")]
    NotAModel(String),
    /// A model file of a format this build does not read.
    #[error(
        "format version {version} of a {policy} model is not one this hymas reads (2 or \
         {MODEL_FORMAT_VERSION}): train it again with `hymas shoot train`"
    )]
    Version {
        /// The file's format version.
        version: u32,
        /// Its policy.
        policy: ModelKind,
    },
    /// An rbf-success file without the physics its inputs are computed with.
    #[error("an rbf-success model needs its `physics`, and this file has none")]
    NoPhysics,
    /// A field that belongs to the other kind of model.
    #[error("`{field}` is for {owner} models, and this one is {policy}")]
    ForeignField {
        /// The field.
        field: &'static str,
        /// The kind of model it is for.
        owner: ModelKind,
        /// The file's kind.
        policy: ModelKind,
    },
    /// A network in the file cannot be read.
    #[error("`{field}`: {error}")]
    Network {
        /// The field holding it.
        field: &'static str,
        /// Why.
        error: hymas_rbf::RbfError,
    },
    /// A network in the file has the wrong number of inputs or outputs.
    #[error(
        "`{field}` needs {inputs} inputs and 1 output, this network has {found_inputs} and {found_outputs}"
    )]
    Shape {
        /// The field holding it.
        field: &'static str,
        /// The inputs it needs.
        inputs: usize,
        /// The inputs it has.
        found_inputs: usize,
        /// The outputs it has.
        found_outputs: usize,
    },
    /// The model could not be written as JSON.
    #[error("{0}")]
    Json(String),
}

type Result<T> = std::result::Result<T, ShotModelError>;

/// Which learned policy a model is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The paper's method: theta_s regressed on <d1, theta_d1, d2, theta_d2>, trained on
    /// the successful collection trials only.
    RbfPaper,
    /// P(success | state, theta_s), trained on every collection trial; the attacker shoots
    /// at the most promising of [`ShotModel::CANDIDATES`] angles across the mouth.
    RbfSuccess,
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl ModelKind {
    /// Both kinds.
    pub const ALL: [ModelKind; 2] = [ModelKind::RbfPaper, ModelKind::RbfSuccess];

    /// The name of the policy the model drives.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::RbfPaper => "rbf-paper",
            ModelKind::RbfSuccess => "rbf-success",
        }
    }

    /// What the cross-validated score of the model measures.
    pub fn objective_name(self) -> &'static str {
        match self {
            ModelKind::RbfPaper => "RMSE (rad)",
            ModelKind::RbfSuccess => "log-loss",
        }
    }
}

/// A trained shooting model.
#[derive(Debug, Clone, PartialEq)]
pub struct ShotModel {
    kind: ModelKind,
    networks: Networks,
    /// rbf-success's inputs are computed with it; `None` for rbf-paper.
    physics: Option<ShotPhysics>,
    /// How rbf-paper was trained and is queried ([`PaperVariant::Paper`] for rbf-success).
    variant: PaperVariant,
    /// Mean cross-validated objective of the chosen settings (RMSE or log-loss).
    cv_score: f64,
}

/// A model's networks.
#[derive(Debug, Clone, PartialEq)]
enum Networks {
    /// rbf-paper's regression, or rbf-success's joint network of both defenders and the
    /// post margin.
    One(RbfNetwork),
    /// rbf-success factored: the chance that a defender intercepts, from its own inputs,
    /// and the chance that a shot the defenders let through misses, from its margin.
    Factored {
        defender: RbfNetwork,
        miss: Box<RbfNetwork>,
    },
}

impl ShotModel {
    /// Candidate angles `rbf-success` scores across the mouth.
    pub const CANDIDATES: usize = 41;

    /// Rows each network of the factored model needs, in each fold's training shots.
    pub const MIN_FACTOR_ROWS: usize = 20;

    /// How much likelier to score (probability) another angle must be for a match's
    /// attacker to leave the angle it is lining up.
    pub const HOLD_MARGIN: f64 = 0.02;

    /// Which policy this model drives.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// How rbf-paper was trained and is queried.
    pub fn variant(&self) -> PaperVariant {
        self.variant
    }

    /// The kinematics rbf-success computes its inputs with; `None` for rbf-paper.
    pub fn physics(&self) -> Option<&ShotPhysics> {
        self.physics.as_ref()
    }

    /// Whether rbf-success is the factored model.
    pub fn is_factored(&self) -> bool {
        matches!(self.networks, Networks::Factored { .. })
    }

    /// rbf-success's probability of scoring at `theta_s` in `view`; 0 for rbf-paper.
    pub fn success_probability(&self, view: &ShotSituation, theta_s: f64) -> f64 {
        let Some(physics) = &self.physics else {
            return 0.0;
        };
        let parts = SuccessParts::of(physics, view, theta_s);
        match &self.networks {
            Networks::One(network) => probability(network, &parts.joint_inputs()).unwrap_or(0.0),
            Networks::Factored { defender, miss } => factored_probability(defender, miss, &parts),
        }
    }

    /// rbf-success's angle for `view` when the attacker is lining up `held`: the best
    /// candidate only when its probability beats `held`'s by [`ShotModel::HOLD_MARGIN`].
    /// rbf-paper: its angle, as it does not score angles.
    pub fn held_angle_for(&self, view: &ShotSituation, held: f64) -> f64 {
        if self.kind == ModelKind::RbfPaper {
            return self.angle_for(view);
        }
        let held = held.clamp(view.mouth.0, view.mouth.1);
        let p_held = self.success_probability(view, held);
        let leaves = |p: f64| p - p_held > Self::HOLD_MARGIN;
        if let Some((physics, networks)) = self.factored() {
            // The best candidate is left for only when it leaves: only such are searched.
            let candidates = Self::candidates(view);
            return match best_factored(physics, networks, view, candidates, leaves) {
                Some((best, _)) => best,
                None => held,
            };
        }
        let (best, p_best) = self.best_candidate(view);
        if leaves(p_best) { best } else { held }
    }

    /// The shot angle for `view`. rbf-paper: the network's angle, kept inside the goal
    /// mouth (a regression can aim past a post; the attacker never shoots at the wall on
    /// purpose) unless its variant says otherwise. rbf-success: the candidate with the
    /// highest predicted probability.
    pub fn angle_for(&self, view: &ShotSituation) -> f64 {
        let (low, high) = view.mouth;
        match self.kind {
            ModelKind::RbfPaper => {
                let (inputs, _) = self.variant.network_inputs(view, None, false);
                let angle = match &self.networks {
                    Networks::One(network) => network.predict_one(&inputs).map_or(0.0, |y| y[0]),
                    Networks::Factored { .. } => 0.0,
                };
                if self.variant.clamps() {
                    angle.clamp(low, high)
                } else {
                    angle
                }
            }
            ModelKind::RbfSuccess => self.best_candidate(view).0,
        }
    }

    /// rbf-success's most promising candidate angle across `view`'s mouth, and its
    /// probability of scoring: the first of the highest.
    fn best_candidate(&self, view: &ShotSituation) -> (f64, f64) {
        let candidates = Self::candidates(view);
        if let Some((physics, networks)) = self.factored() {
            return best_factored(physics, networks, view, candidates, |_| true)
                .unwrap_or((0.0, f64::NEG_INFINITY));
        }
        self.scanned_best_candidate(view, candidates)
    }

    /// The physics and the defender and miss networks of a factored rbf-success, which
    /// [`best_factored`] searches with.
    fn factored(&self) -> Option<(&ShotPhysics, (&RbfNetwork, &RbfNetwork))> {
        match (&self.networks, &self.physics) {
            (Networks::Factored { defender, miss }, Some(physics)) => {
                Some((physics, (defender, &**miss)))
            }
            _ => None,
        }
    }

    /// The angles rbf-success scores across `view`'s mouth, from its low end.
    fn candidates(view: &ShotSituation) -> [f64; Self::CANDIDATES] {
        let (low, high) = view.mouth;
        let n = Self::CANDIDATES;
        std::array::from_fn(|k| low + (high - low) * k as f64 / (n - 1) as f64)
    }

    /// The first of `candidates` with the highest probability, each one scored.
    fn scanned_best_candidate(
        &self,
        view: &ShotSituation,
        candidates: [f64; Self::CANDIDATES],
    ) -> (f64, f64) {
        candidates
            .into_iter()
            .map(|angle| (angle, self.success_probability(view, angle)))
            .fold((0.0, f64::NEG_INFINITY), |best, c| {
                if c.1 > best.1 { c } else { best }
            })
    }
}

/// The match attacker asks the model (`hymas match --shot-model`).
impl ShotDecision for ShotModel {
    fn name(&self) -> &str {
        self.kind.name()
    }

    fn shot_angle(&self, situation: &ShotSituation) -> f64 {
        self.angle_for(situation)
    }

    fn held_shot_angle(&self, situation: &ShotSituation, held: f64) -> f64 {
        self.held_angle_for(situation, held)
    }
}
