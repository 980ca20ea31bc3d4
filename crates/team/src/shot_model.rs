//! The learned shooting decisions: the paper's RBF regression and a success-probability
//! model, trained on shots ([`ShotSample`]: what the shooter saw, its angle, whether it
//! scored) and saved as JSON. The lab trains them on its experiments; a match's attacker
//! asks them through [`ShotDecision`].
//!
//! Both learn from what the shooter sees when it decides (the lab's Step 1). The
//! regression also learns from each shot mirrored in the ball-to-goal line (defenders
//! swapped so defender 1 stays the clockwise one, every angle negated): the protocol is
//! symmetric in that line but for the far walls, and the mirror doubles the data at no
//! cost. The success model's inputs are the same for
//! a trial and its mirror, so it needs no such help: they are what the protocol's
//! kinematics ([`ShotPhysics`]) say about each defender and the candidate shot.

use hymas_rbf::{
    Dataset, Fit, GridBase, GridSearchParams, HybridParams, LogisticParams, NetworkFile,
    ParamGuard, RbfNetwork,
};
use serde::{Deserialize, Serialize};

use crate::paper_variant::PaperVariant;
use crate::shot::{ShotDecision, ShotFeatures, ShotSituation as ShotView};
use crate::shot_physics::ShotPhysics;

/// A model that cannot be trained, read or written, in words.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ShotModelError(pub String);

type Result<T> = std::result::Result<T, ShotModelError>;

/// One shot to learn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShotSample {
    /// What the shooter saw when it chose the angle.
    pub situation: ShotView,
    /// The Step 3 record (true positions as the ball crossed the trigger distance), which
    /// only [`PaperVariant::Step3`] reads.
    pub step3: Option<ShotFeatures>,
    /// The angle shot (rad, from the ball-to-goal-centre direction).
    pub theta_s: f64,
    /// Whether it scored.
    pub success: bool,
}

/// The model file's format. Version 2 gave rbf-success its kinematic inputs and the
/// physics they are computed with; a version 1 rbf-paper file is still read.
pub const MODEL_FORMAT_VERSION: u32 = 2;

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
    network: RbfNetwork,
    /// rbf-success's inputs are computed with it; `None` for rbf-paper.
    physics: Option<ShotPhysics>,
    /// How rbf-paper was trained and is queried ([`PaperVariant::Paper`] for rbf-success).
    variant: PaperVariant,
    /// Mean cross-validated objective of the chosen settings (RMSE or log-loss).
    cv_score: f64,
}

#[derive(Serialize, Deserialize)]
struct ModelFile {
    format_version: u32,
    policy: ModelKind,
    cv_score: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    physics: Option<ShotPhysics>,
    #[serde(default, skip_serializing_if = "is_paper")]
    paper_variant: PaperVariant,
    network: NetworkFile,
}

/// The settings a search chose for the success model, to refit it with
/// ([`ShotModel::refit_success`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SuccessSettings {
    /// The network's trainer, with the chosen centres, width and ridge.
    pub trainer: GridBase,
    /// The cross-validated log-loss the search measured for them.
    pub cv_score: f64,
}

/// How the model was chosen, for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Shots used (before mirroring).
    pub trials: usize,
    /// Centres of the chosen network.
    pub centres: usize,
    /// Mean cross-validated objective of the chosen settings.
    pub cv_score: f64,
}

impl ShotModel {
    /// Candidate angles `rbf-success` scores across the mouth.
    pub const CANDIDATES: usize = 41;

    /// How much likelier to score (probability) another angle must be for a match's
    /// attacker to leave the angle it is lining up.
    pub const HOLD_MARGIN: f64 = 0.02;

    /// Trains the paper's regression as `variant` says on the successful shots of
    /// `shots`.
    pub fn train_paper_variant(
        shots: &[ShotSample],
        variant: PaperVariant,
        seed: u64,
    ) -> Result<(Self, Training)> {
        let successes: Vec<&ShotSample> = shots.iter().filter(|t| t.success).collect();
        let mut rows = Vec::new();
        let mut targets = Vec::new();
        for (k, trial) in successes.iter().enumerate() {
            let step3 = match (variant, trial.step3) {
                (PaperVariant::Step3, None) => {
                    return Err(ShotModelError(format!(
                        "rbf-paper {variant}: successful shot {k} has no Step 3 record"
                    )));
                }
                (PaperVariant::Step3, step3) => step3,
                _ => None,
            };
            let view = trial.situation;
            let images: &[bool] = if variant.mirrors() {
                &[false, true]
            } else {
                &[false]
            };
            for &mirrored in images {
                let (inputs, sign) = variant.network_inputs(&view, step3, mirrored);
                rows.push(inputs);
                targets.push(vec![sign * trial.theta_s]);
            }
        }
        let data = dataset(&rows, &targets)?;
        let grid = GridSearchParams {
            centres: vec![10, 25, 50, 100],
            width_scales: vec![1.0, 2.0, 4.0, 8.0],
            ridges: vec![1e-6, 1e-3, 1e-1],
            folds: 5,
            seed,
            base: GridBase::Hybrid(HybridParams::new(10).seed(seed)),
        };
        let (mut model, training, _) =
            Self::search(ModelKind::RbfPaper, &grid, &data, successes.len())?;
        model.variant = variant;
        Ok((model, training))
    }

    /// Trains the success model on every shot of `shots`, played with `physics`.
    pub fn train_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training)> {
        Self::search_success(shots, physics, seed).map(|(model, training, _)| (model, training))
    }

    /// [`ShotModel::train_success`], with the settings the search chose, for
    /// [`ShotModel::refit_success`].
    pub fn search_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training, SuccessSettings)> {
        let data = success_data(shots, physics)?;
        let grid = GridSearchParams {
            centres: vec![25, 50, 100],
            width_scales: vec![1.0, 2.0, 4.0],
            ridges: vec![1e-3, 1e-2, 1e-1],
            folds: 5,
            seed,
            base: GridBase::Logistic(LogisticParams::new(HybridParams::new(25).seed(seed))),
        };
        let (mut model, training, trainer) =
            Self::search(ModelKind::RbfSuccess, &grid, &data, shots.len())?;
        model.physics = Some(physics.clone());
        let settings = SuccessSettings {
            trainer,
            cv_score: training.cv_score,
        };
        Ok((model, training, settings))
    }

    /// The success model fitted on `shots` with `settings` from an earlier
    /// [`ShotModel::search_success`], without searching again: how a team retraining
    /// during play keeps each retrain short.
    pub fn refit_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        settings: &SuccessSettings,
    ) -> Result<Self> {
        let data = success_data(shots, physics)?;
        let network = settings
            .trainer
            .fit(&data)
            .map_err(|e| ShotModelError(format!("rbf-success: {e}")))?;
        Ok(Self {
            kind: ModelKind::RbfSuccess,
            network,
            physics: Some(physics.clone()),
            variant: PaperVariant::Paper,
            cv_score: settings.cv_score,
        })
    }

    fn search(
        kind: ModelKind,
        grid: &GridSearchParams,
        data: &Dataset,
        trials: usize,
    ) -> Result<(Self, Training, GridBase)> {
        let model_error =
            |error: hymas_rbf::RbfError| ShotModelError(format!("{}: {error}", kind.name()));
        if trials < 20 {
            return Err(ShotModelError(format!(
                "{} needs at least 20 training trials, the collection has {trials}",
                kind.name()
            )));
        }
        let report = grid
            .check()
            .map_err(model_error)?
            .run(data, &mut |_, _| {})
            .map_err(model_error)?;
        let cv_score = report.points[report.best].cv.objective();
        let network = report.best_trainer.fit(data).map_err(model_error)?;
        let training = Training {
            trials,
            centres: network.n_centres(),
            cv_score,
        };
        Ok((
            Self {
                kind,
                network,
                physics: None,
                variant: PaperVariant::Paper,
                cv_score,
            },
            training,
            report.best_trainer,
        ))
    }

    /// Which policy this model drives.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// How rbf-paper was trained and is queried.
    pub fn variant(&self) -> PaperVariant {
        self.variant
    }

    /// The model as JSON.
    pub fn to_json(&self) -> Result<String> {
        let file = ModelFile {
            format_version: MODEL_FORMAT_VERSION,
            policy: self.kind,
            cv_score: self.cv_score,
            physics: self.physics.clone(),
            paper_variant: self.variant,
            network: self.network.to_file(),
        };
        serde_json::to_string_pretty(&file).map_err(|e| ShotModelError(e.to_string()))
    }

    /// Reads a model written by [`ShotModel::to_json`].
    pub fn from_json(json: &str) -> Result<Self> {
        let file: ModelFile = serde_json::from_str(json)
            .map_err(|e| ShotModelError(format!("not a hymas shooting model: {e}")))?;
        let readable = file.format_version == MODEL_FORMAT_VERSION
            || (file.format_version == 1 && file.policy == ModelKind::RbfPaper);
        if !readable {
            return Err(ShotModelError(format!(
                "format version {} of a {} model is not the {MODEL_FORMAT_VERSION} this hymas \
                 reads: train it again with `hymas shoot train`",
                file.format_version,
                file.policy.name()
            )));
        }
        if file.policy == ModelKind::RbfSuccess && file.physics.is_none() {
            return Err(ShotModelError(
                "an rbf-success model needs its `physics`, and this file has none".into(),
            ));
        }
        let network =
            RbfNetwork::from_file(file.network).map_err(|e| ShotModelError(e.to_string()))?;
        if file.policy == ModelKind::RbfSuccess && file.paper_variant != PaperVariant::Paper {
            return Err(ShotModelError(
                "`paper_variant` is for rbf-paper models, and this one is rbf-success".into(),
            ));
        }
        let expected = match file.policy {
            ModelKind::RbfPaper => (file.paper_variant.inputs(), 1),
            ModelKind::RbfSuccess => (5, 1),
        };
        if (network.n_inputs(), network.n_outputs()) != expected {
            return Err(ShotModelError(format!(
                "a {} model needs {} inputs and {} output, this network has {} and {}",
                file.policy.name(),
                expected.0,
                expected.1,
                network.n_inputs(),
                network.n_outputs()
            )));
        }
        Ok(Self {
            kind: file.policy,
            network,
            physics: file.physics,
            variant: file.paper_variant,
            cv_score: file.cv_score,
        })
    }

    /// rbf-success's probability of scoring at `theta_s` in `view`; 0 for rbf-paper.
    pub fn success_probability(&self, view: &ShotView, theta_s: f64) -> f64 {
        let Some(physics) = &self.physics else {
            return 0.0;
        };
        self.network
            .predict_one(&success_inputs(physics, view, theta_s))
            .map(|p| p[0])
            .unwrap_or(0.0)
    }

    /// rbf-success's angle for `view` when the attacker is lining up `held`: the best
    /// candidate only when its probability beats `held`'s by [`ShotModel::HOLD_MARGIN`].
    /// rbf-paper: its angle, as it does not score angles.
    pub fn held_angle_for(&self, view: &ShotView, held: f64) -> f64 {
        if self.kind == ModelKind::RbfPaper {
            return self.angle_for(view);
        }
        let (best, p_best) = self.best_candidate(view);
        let held = held.clamp(view.mouth.0, view.mouth.1);
        let gain = p_best - self.success_probability(view, held);
        if gain > Self::HOLD_MARGIN { best } else { held }
    }

    /// The shot angle for `view`. rbf-paper: the network's angle, kept inside the goal
    /// mouth (a regression can aim past a post; the attacker never shoots at the wall on
    /// purpose) unless its variant says otherwise. rbf-success: the candidate with the
    /// highest predicted probability.
    pub fn angle_for(&self, view: &ShotView) -> f64 {
        let (low, high) = view.mouth;
        match self.kind {
            ModelKind::RbfPaper => {
                let (inputs, _) = self.variant.network_inputs(view, None, false);
                let angle = self.network.predict_one(&inputs).map_or(0.0, |y| y[0]);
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
    /// probability of scoring.
    fn best_candidate(&self, view: &ShotView) -> (f64, f64) {
        let (low, high) = view.mouth;
        let n = Self::CANDIDATES;
        (0..n)
            .map(|k| low + (high - low) * k as f64 / (n - 1) as f64)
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

    fn shot_angle(&self, situation: &ShotView) -> f64 {
        self.angle_for(situation)
    }

    fn held_shot_angle(&self, situation: &ShotView, held: f64) -> f64 {
        self.held_angle_for(situation, held)
    }
}

fn is_paper(variant: &PaperVariant) -> bool {
    *variant == PaperVariant::Paper
}

/// Latenesses (s) beyond these tell nothing more: covered, or far too late.
const LATENESS_RANGE: (f64, f64) = (-1.0, 2.0);

/// rbf-success's inputs for the shot at `theta_s`: for each defender, the earlier (by its
/// mean over the three Step 3 turns) first, how late it is at best over the turns
/// ([`ShotPhysics::turned_lateness`]) and its distance from the shot line; then the shot's
/// angular margin to the nearer post. The kinematics carry what the defenders' headings
/// mean for the shot, which 1000 trials are too few to learn from positions alone.
fn success_inputs(physics: &ShotPhysics, view: &ShotView, theta_s: f64) -> [f64; 5] {
    let f = view.features;
    let defender = |pose, d: f64, theta: f64| {
        let lates = physics
            .turned_lateness(view.ball, theta_s, pose)
            .map(|late| late.clamp(LATENESS_RANGE.0, LATENESS_RANGE.1));
        let earliest = lates.iter().copied().fold(f64::INFINITY, f64::min);
        let mean = lates.iter().sum::<f64>() / lates.len() as f64;
        let off_line = (d * (theta - theta_s).sin()).abs();
        (mean, earliest, off_line)
    };
    let mut first = defender(view.defenders[0], f.d1, f.theta_d1);
    let mut second = defender(view.defenders[1], f.d2, f.theta_d2);
    if second.0 < first.0 {
        std::mem::swap(&mut first, &mut second);
    }
    let post_margin = (theta_s - view.mouth.0).min(view.mouth.1 - theta_s);
    [first.1, first.2, second.1, second.2, post_margin]
}

/// The success model's rows: its inputs for each shot, and 1 for a goal.
fn success_data(shots: &[ShotSample], physics: &ShotPhysics) -> Result<Dataset> {
    let mut rows = Vec::new();
    let mut targets = Vec::new();
    for shot in shots {
        rows.push(success_inputs(physics, &shot.situation, shot.theta_s).to_vec());
        targets.push(vec![f64::from(u8::from(shot.success))]);
    }
    dataset(&rows, &targets)
}

fn dataset(rows: &[Vec<f64>], targets: &[Vec<f64>]) -> Result<Dataset> {
    Dataset::from_rows(rows, targets).map_err(|e| ShotModelError(e.to_string()))
}
