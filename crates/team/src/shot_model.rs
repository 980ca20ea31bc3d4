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

use hymas_rbf::{
    Dataset, Fit, GridBase, GridSearchParams, HybridParams, LogisticParams, NetworkFile,
    ParamGuard, RbfNetwork,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::paper_variant::PaperVariant;
use crate::shot::{ShotDecision, ShotFeatures, ShotSituation as ShotView};
use crate::shot_physics::ShotPhysics;

/// A model that cannot be trained, read or written, in words.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ShotModelError(pub String);

type Result<T> = std::result::Result<T, ShotModelError>;

/// How a shot ended, as far as the success model needs to know.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShotEnd {
    /// It scored.
    Goal,
    /// A defender touched the ball: the index (0 or 1) of the situation's defender that did,
    /// when the record says which.
    Intercepted(Option<usize>),
    /// It went wide of the posts, or a post turned it back.
    Missed,
    /// It stopped short, or time ran out.
    Failed,
}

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
    /// How it ended.
    pub end: ShotEnd,
}

impl ShotSample {
    /// Whether it scored.
    pub fn success(&self) -> bool {
        self.end == ShotEnd::Goal
    }
}

/// The model file's format. Version 2 gave rbf-success its kinematic inputs and the
/// physics they are computed with; version 3 the factored success model (`miss_network`)
/// and the defenders facing the ball (`physics.faces_ball`). Version 2 files, and version
/// 1 rbf-paper files, are still read, and decide as they did.
pub const MODEL_FORMAT_VERSION: u32 = 3;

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

    /// Rows each network of the factored model needs, in each fold's training shots.
    pub const MIN_FACTOR_ROWS: usize = 20;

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
        let successes: Vec<&ShotSample> = shots.iter().filter(|t| t.success()).collect();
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

    /// Trains the success model on every shot of `shots`, played with `physics`: factored
    /// when every intercepted shot says which defender touched the ball and each network
    /// has [`ShotModel::MIN_FACTOR_ROWS`] rows to learn from in each fold, the joint network
    /// ([`ShotModel::search_success`]) otherwise.
    pub fn train_success(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training)> {
        if !factorable(shots) {
            return Self::search_success(shots, physics, seed)
                .map(|(model, training, _)| (model, training));
        }
        Self::train_factored(shots, physics, seed)
    }

    /// The factored success model: each network's settings chosen by its own grid search;
    /// the reported score is the product's log-loss on held-out shots, five folds.
    fn train_factored(
        shots: &[ShotSample],
        physics: &ShotPhysics,
        seed: u64,
    ) -> Result<(Self, Training)> {
        let name = ModelKind::RbfSuccess.name();
        check_trials(ModelKind::RbfSuccess, shots.len())?;
        let parts: Vec<SuccessParts> = shots
            .iter()
            .map(|shot| SuccessParts::of(physics, &shot.situation, shot.theta_s))
            .collect();
        let all: Vec<usize> = (0..shots.len()).collect();
        let (defender_data, miss_data) = factor_data(shots, &parts, &all)?;
        let grid = factor_grid(seed);
        // The two searches, and the folds below, are independent: each core takes one.
        let (defender_trainer, miss_trainer) = rayon::join(
            || best_trainer(&grid, &defender_data, "its defender network"),
            || best_trainer(&grid, &miss_data, "its miss network"),
        );
        let (defender_trainer, miss_trainer) = (defender_trainer?, miss_trainer?);
        let fit = |trainer: &GridBase, data: &Dataset| {
            trainer
                .fit(data)
                .map_err(|e| ShotModelError(format!("{name}: {e}")))
        };
        let folds = (0..FACTOR_FOLDS)
            .into_par_iter()
            .map(|fold| {
                let (train, test): (Vec<usize>, Vec<usize>) =
                    all.iter().partition(|&&k| k % FACTOR_FOLDS != fold);
                let (defender_rows, miss_rows) = factor_data(shots, &parts, &train)?;
                let defender = fit(&defender_trainer, &defender_rows)?;
                let miss = fit(&miss_trainer, &miss_rows)?;
                Ok(test
                    .into_iter()
                    .map(|k| {
                        let p = factored_probability(&defender, &miss, &parts[k]);
                        (p, f64::from(u8::from(shots[k].success())))
                    })
                    .collect::<Vec<_>>())
            })
            .collect::<Result<Vec<_>>>()?;
        let (held_out, targets): (Vec<f64>, Vec<f64>) = folds.into_iter().flatten().unzip();
        let cv_score = hymas_rbf::log_loss(&held_out, &targets);
        let (defender, miss) = rayon::join(
            || fit(&defender_trainer, &defender_data),
            || fit(&miss_trainer, &miss_data),
        );
        let defender = defender?;
        let training = Training {
            trials: shots.len(),
            centres: defender.n_centres(),
            cv_score,
        };
        let model = Self {
            kind: ModelKind::RbfSuccess,
            networks: Networks::Factored {
                defender,
                miss: Box::new(miss?),
            },
            physics: Some(physics.clone()),
            variant: PaperVariant::Paper,
            cv_score,
        };
        Ok((model, training))
    }

    /// The joint success model, one network of all five inputs, and the settings its search
    /// chose, for [`ShotModel::refit_success`].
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
            networks: Networks::One(network),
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
        check_trials(kind, trials)?;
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
                networks: Networks::One(network),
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

    /// Whether rbf-success is the factored model.
    pub fn is_factored(&self) -> bool {
        matches!(self.networks, Networks::Factored { .. })
    }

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
        serde_json::to_string_pretty(&file).map_err(|e| ShotModelError(e.to_string()))
    }

    /// Reads a model written by [`ShotModel::to_json`].
    pub fn from_json(json: &str) -> Result<Self> {
        let file: ModelFile = serde_json::from_str(json)
            .map_err(|e| ShotModelError(format!("not a hymas shooting model: {e}")))?;
        let readable = matches!(file.format_version, 2 | MODEL_FORMAT_VERSION)
            || (file.format_version == 1 && file.policy == ModelKind::RbfPaper);
        if !readable {
            return Err(ShotModelError(format!(
                "format version {} of a {} model is not one this hymas reads (2 or \
                 {MODEL_FORMAT_VERSION}): train it again with `hymas shoot train`",
                file.format_version,
                file.policy.name()
            )));
        }
        if file.policy == ModelKind::RbfSuccess && file.physics.is_none() {
            return Err(ShotModelError(
                "an rbf-success model needs its `physics`, and this file has none".into(),
            ));
        }
        if file.policy == ModelKind::RbfSuccess && file.paper_variant != PaperVariant::Paper {
            return Err(ShotModelError(
                "`paper_variant` is for rbf-paper models, and this one is rbf-success".into(),
            ));
        }
        let network = read_network(file.network, "network")?;
        let networks = match (file.policy, file.miss_network) {
            (ModelKind::RbfPaper, Some(_)) => {
                return Err(ShotModelError(
                    "`miss_network` is for rbf-success models, and this one is rbf-paper".into(),
                ));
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

    /// rbf-success's probability of scoring at `theta_s` in `view`; 0 for rbf-paper.
    pub fn success_probability(&self, view: &ShotView, theta_s: f64) -> f64 {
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

/// The joint network's inputs: both defenders' and the post margin.
const JOINT_INPUTS: usize = 2 * DefenderInputs::COUNT + 1;

/// Folds of the factored model's held-out score.
const FACTOR_FOLDS: usize = 5;

/// What the kinematics say about one defender for a candidate shot.
#[derive(Debug, Clone, Copy)]
struct DefenderInputs {
    /// Its lateness over the three Step 3 turns, on average: which defender is the earlier.
    mean_lateness: f64,
    /// How late it is at best over the turns ([`ShotPhysics::turned_lateness`]).
    earliest: f64,
    /// Its distance from the shot line (m).
    off_line: f64,
}

impl DefenderInputs {
    /// A defender network's inputs.
    const COUNT: usize = 2;

    /// The inputs from the defender's [`ShotPhysics::turned_lateness`], `lates`, and the
    /// ball-to-defender distance `d` and angle `theta` of the features.
    fn of(lates: [f64; 3], d: f64, theta: f64, theta_s: f64) -> Self {
        let lates = lates.map(|late| late.clamp(LATENESS_RANGE.0, LATENESS_RANGE.1));
        Self {
            mean_lateness: lates.iter().sum::<f64>() / lates.len() as f64,
            earliest: lates.iter().copied().fold(f64::INFINITY, f64::min),
            off_line: (d * (theta - theta_s).sin()).abs(),
        }
    }

    fn inputs(&self) -> [f64; Self::COUNT] {
        [self.earliest, self.off_line]
    }
}

/// rbf-success's view of the shot at `theta_s`: each defender as the kinematics see it, in
/// the situation's order, and the shot's angular margin to the nearer post. The kinematics
/// carry what the defenders' headings mean for the shot, which 1000 trials are too few to
/// learn from positions alone.
#[derive(Debug, Clone, Copy)]
struct SuccessParts {
    defenders: [DefenderInputs; 2],
    post_margin: f64,
}

impl SuccessParts {
    fn of(physics: &ShotPhysics, view: &ShotView, theta_s: f64) -> Self {
        let f = view.features;
        let [first, second] = physics.turned_lateness(view.ball, theta_s, view.defenders);
        Self {
            defenders: [
                DefenderInputs::of(first, f.d1, f.theta_d1, theta_s),
                DefenderInputs::of(second, f.d2, f.theta_d2, theta_s),
            ],
            post_margin: (theta_s - view.mouth.0).min(view.mouth.1 - theta_s),
        }
    }

    /// The joint network's inputs: the earlier defender's, the other's, the post margin.
    fn joint_inputs(&self) -> [f64; JOINT_INPUTS] {
        let [mut first, mut second] = self.defenders;
        if second.mean_lateness < first.mean_lateness {
            std::mem::swap(&mut first, &mut second);
        }
        let ([a, b], [c, d]) = (first.inputs(), second.inputs());
        [a, b, c, d, self.post_margin]
    }
}

/// The first output of `network` at `inputs`, kept within [0, 1].
fn probability(network: &RbfNetwork, inputs: &[f64]) -> Option<f64> {
    network
        .predict_one(inputs)
        .ok()
        .map(|p| p[0].clamp(0.0, 1.0))
}

/// The factored model's probability of scoring: neither defender intercepts, and the shot
/// does not miss.
fn factored_probability(defender: &RbfNetwork, miss: &RbfNetwork, parts: &SuccessParts) -> f64 {
    let through =
        |inputs: &DefenderInputs| probability(defender, &inputs.inputs()).map(|p| 1.0 - p);
    let on_target = probability(miss, &[parts.post_margin]).map(|q| 1.0 - q);
    match (
        through(&parts.defenders[0]),
        through(&parts.defenders[1]),
        on_target,
    ) {
        (Some(a), Some(b), Some(c)) => a * b * c,
        _ => 0.0,
    }
}

/// The factored model's rows from the shots `which`. Defender network: each defender of
/// each shot the other defender did not intercept, 1 when it did. Miss network: each shot
/// both defenders let through that scored or missed, 1 when it missed.
fn factor_data(
    shots: &[ShotSample],
    parts: &[SuccessParts],
    which: &[usize],
) -> Result<(Dataset, Dataset)> {
    let (mut defender_rows, mut defender_targets) = (Vec::new(), Vec::new());
    let (mut miss_rows, mut miss_targets) = (Vec::new(), Vec::new());
    for &k in which {
        let end = shots[k].end;
        for (index, inputs) in parts[k].defenders.iter().enumerate() {
            let other = ShotEnd::Intercepted(Some(1 - index));
            if end != other {
                defender_rows.push(inputs.inputs().to_vec());
                let intercepted = end == ShotEnd::Intercepted(Some(index));
                defender_targets.push(vec![f64::from(u8::from(intercepted))]);
            }
        }
        if matches!(end, ShotEnd::Goal | ShotEnd::Missed) {
            miss_rows.push(vec![parts[k].post_margin]);
            miss_targets.push(vec![f64::from(u8::from(end == ShotEnd::Missed))]);
        }
    }
    Ok((
        dataset(&defender_rows, &defender_targets)?,
        dataset(&miss_rows, &miss_targets)?,
    ))
}

/// Whether the factored model can learn from `shots`: each says which defender, if any,
/// touched the ball, and in every fold's training shots both networks have
/// [`ShotModel::MIN_FACTOR_ROWS`] rows (a defender row needs a shot the other defender did
/// not stop, a miss row a shot that scored or missed).
fn factorable(shots: &[ShotSample]) -> bool {
    if shots.iter().any(|s| s.end == ShotEnd::Intercepted(None)) {
        return false;
    }
    (0..FACTOR_FOLDS).all(|fold| {
        let train = shots
            .iter()
            .enumerate()
            .filter(|(k, _)| k % FACTOR_FOLDS != fold)
            .map(|(_, s)| s.end);
        let (mut defender, mut miss) = (0, 0);
        for end in train {
            defender += match end {
                ShotEnd::Intercepted(_) => 1,
                _ => 2,
            };
            miss += usize::from(matches!(end, ShotEnd::Goal | ShotEnd::Missed));
        }
        defender >= ShotModel::MIN_FACTOR_ROWS && miss >= ShotModel::MIN_FACTOR_ROWS
    })
}

/// The grid each factor's settings are chosen on.
fn factor_grid(seed: u64) -> GridSearchParams {
    GridSearchParams {
        centres: vec![10, 25, 50, 100],
        width_scales: vec![1.0, 2.0, 4.0],
        ridges: vec![1e-3, 1e-2, 1e-1],
        folds: FACTOR_FOLDS,
        seed,
        base: GridBase::Logistic(LogisticParams::new(HybridParams::new(25).seed(seed))),
    }
}

/// The settings `grid` finds best on `data`, for rbf-success's network `which`.
fn best_trainer(grid: &GridSearchParams, data: &Dataset, which: &str) -> Result<GridBase> {
    let error = |e: hymas_rbf::RbfError| ShotModelError(format!("rbf-success, {which}: {e}"));
    let report = grid
        .check()
        .map_err(error)?
        .run(data, &mut |_, _| {})
        .map_err(error)?;
    Ok(report.best_trainer)
}

fn check_trials(kind: ModelKind, trials: usize) -> Result<()> {
    if trials < 20 {
        return Err(ShotModelError(format!(
            "{} needs at least 20 training trials, the collection has {trials}",
            kind.name()
        )));
    }
    Ok(())
}

fn read_network(file: NetworkFile, field: &str) -> Result<RbfNetwork> {
    RbfNetwork::from_file(file).map_err(|e| ShotModelError(format!("`{field}`: {e}")))
}

/// Checks that the network in `field` has `inputs` inputs and one output.
fn check_shape(network: &RbfNetwork, field: &str, inputs: usize) -> Result<()> {
    if (network.n_inputs(), network.n_outputs()) == (inputs, 1) {
        return Ok(());
    }
    Err(ShotModelError(format!(
        "`{field}` needs {inputs} inputs and 1 output, this network has {} and {}",
        network.n_inputs(),
        network.n_outputs()
    )))
}

/// The joint model's rows: its inputs for each shot, and 1 for a goal.
fn success_data(shots: &[ShotSample], physics: &ShotPhysics) -> Result<Dataset> {
    let mut rows = Vec::new();
    let mut targets = Vec::new();
    for shot in shots {
        let parts = SuccessParts::of(physics, &shot.situation, shot.theta_s);
        rows.push(parts.joint_inputs().to_vec());
        targets.push(vec![f64::from(u8::from(shot.success()))]);
    }
    dataset(&rows, &targets)
}

fn dataset(rows: &[Vec<f64>], targets: &[Vec<f64>]) -> Result<Dataset> {
    Dataset::from_rows(rows, targets).map_err(|e| ShotModelError(e.to_string()))
}

#[cfg(test)]
mod tests {
    use hymas_sim::{FieldGeometry, Pose};

    use super::*;

    fn physics() -> ShotPhysics {
        crate::shot_physics::tests::physics(true)
    }

    /// Shot `k` of a made-up protocol: the first defender within 8 cm of the shot line
    /// intercepts it, a shot the defenders let through near a post misses, the rest score.
    fn shot(k: usize) -> ShotSample {
        let field = FieldGeometry::middle_league();
        let y = 0.3 * ((k * 7 % 11) as f64 / 10.0 - 0.5);
        let defenders = [Pose::new(0.7, y - 0.1, 0.0), Pose::new(0.75, y + 0.12, 1.0)];
        let situation = ShotView::seen(&field, [0.3, y], defenders, 0.02);
        let (low, high) = situation.mouth;
        let theta_s = low + (high - low) * ((k * 13 % 17) as f64 / 16.0);
        let parts = SuccessParts::of(&physics(), &situation, theta_s);
        let end = match parts.defenders.iter().position(|d| d.off_line < 0.08) {
            Some(index) => ShotEnd::Intercepted(Some(index)),
            None if parts.post_margin < 0.02 => ShotEnd::Missed,
            None => ShotEnd::Goal,
        };
        ShotSample {
            situation,
            step3: None,
            theta_s,
            end,
        }
    }

    #[test]
    fn each_factor_learns_from_the_shots_that_tell_of_it() {
        let physics = physics();
        let mut shots: Vec<ShotSample> = (0..4).map(shot).collect();
        shots[0].end = ShotEnd::Intercepted(Some(1));
        shots[1].end = ShotEnd::Missed;
        shots[2].end = ShotEnd::Failed;
        shots[3].end = ShotEnd::Goal;
        let parts: Vec<SuccessParts> = shots
            .iter()
            .map(|s| SuccessParts::of(&physics, &s.situation, s.theta_s))
            .collect();
        let (defender, miss) = factor_data(&shots, &parts, &[0, 1, 2, 3]).unwrap();
        // Shot 0 teaches only the defender that intercepted it; the others teach both.
        assert_eq!(defender.len(), 7);
        let intercepted: Vec<f64> = (0..defender.len()).map(|r| defender.target(r)[0]).collect();
        assert_eq!(intercepted, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(defender.input(0), parts[0].defenders[1].inputs());
        // Only a goal or a miss says whether a shot the defenders let through was on target.
        assert_eq!(miss.len(), 2);
        assert_eq!((miss.target(0)[0], miss.target(1)[0]), (1.0, 0.0));
        assert_eq!(miss.input(0), [parts[1].post_margin]);

        let made_up: Vec<ShotSample> = (0..120).map(shot).collect();
        assert!(factorable(&made_up));
        // A collection the defenders stopped every shot of cannot teach the miss network.
        let stopped: Vec<ShotSample> = made_up
            .iter()
            .map(|s| ShotSample {
                end: ShotEnd::Intercepted(Some(0)),
                ..*s
            })
            .collect();
        assert!(!factorable(&stopped));
    }

    #[test]
    fn known_interceptors_give_the_factored_model_and_it_survives_its_file() {
        let physics = physics();
        let shots: Vec<ShotSample> = (0..120).map(shot).collect();
        let (model, training) = ShotModel::train_success(&shots, &physics, 1).unwrap();
        assert!(model.is_factored());
        assert!(training.cv_score.is_finite() && training.cv_score > 0.0);
        let json = model.to_json().unwrap();
        assert!(json.contains("\"miss_network\""), "{json}");
        let again = ShotModel::from_json(&json).unwrap();
        assert_eq!(again, model);
        // It has learned which shots the defenders stop.
        let mean = |goal: bool| {
            let (sum, n) = shots
                .iter()
                .filter(|s| s.success() == goal)
                .map(|s| model.success_probability(&s.situation, s.theta_s))
                .fold((0.0, 0), |(sum, n), p| (sum + p, n + 1));
            assert!(n >= 10, "{n} shots with goal = {goal}");
            sum / f64::from(n)
        };
        let (scored, stopped) = (mean(true), mean(false));
        assert!(scored > stopped + 0.3, "scored {scored}, stopped {stopped}");

        let mut wrong: serde_json::Value = serde_json::from_str(&json).unwrap();
        wrong["miss_network"] = wrong["network"].clone();
        let error = ShotModel::from_json(&wrong.to_string()).unwrap_err();
        assert!(
            error.to_string().contains("`miss_network` needs 1 inputs"),
            "{error}"
        );
    }

    #[test]
    fn unknown_interceptors_give_the_joint_network_and_a_format_2_file_still_decides() {
        let mut physics = physics();
        physics.faces_ball = false;
        let mut shots: Vec<ShotSample> = (0..120).map(shot).collect();
        for s in &mut shots {
            if let ShotEnd::Intercepted(_) = s.end {
                s.end = ShotEnd::Intercepted(None);
            }
        }
        let (model, _) = ShotModel::train_success(&shots, &physics, 1).unwrap();
        assert!(!model.is_factored());
        let json = model.to_json().unwrap();
        assert!(!json.contains("miss_network"));
        let mut old: serde_json::Value = serde_json::from_str(&json).unwrap();
        old["format_version"] = 2.into();
        old["physics"].as_object_mut().unwrap().remove("faces_ball");
        let read = ShotModel::from_json(&old.to_string()).unwrap();
        let view = shots[3].situation;
        assert_eq!(read.angle_for(&view), model.angle_for(&view));
        assert_eq!(read, model);
    }
}
