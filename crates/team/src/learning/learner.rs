//! The team learning to shoot while it plays (Sec. 2 (3)): the master's knowledge base keeps
//! every shot its attackers report, retrains the success model (rbf-success's logistic RBF)
//! on them at half time and every K new shots on a background thread, and shares each model
//! with every reasoning agent, which shoots with it from then on.
//!
//! In the lockstep runtime a retrain started at cycle c takes effect at cycle c + D; a
//! retrain not ready by then holds that cycle until it is, and the wait is counted, so a
//! learning match gives the same result for its seed however fast the machine is. A retrain
//! refits the network with the settings a grid search chose, which keeps it short; the
//! search itself runs again each time the experience has grown by half, on the first shots
//! only, so that the settings a retrain uses depend on nothing but the experience. In a
//! series, the next match's first search runs beside this match's play
//! ([`SearchesAhead`]).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

use hymas_agents::{Experience, Learning, ModelUpdate, RobotId};
use serde::{Deserialize, Serialize};

use crate::check::in_range;
use crate::error::{TeamError, parameter};
use crate::learning::ahead::usable_prefix;
use crate::learning::{Exploration, SearchesAhead, ShotOutcome, ShotRecord};
use crate::shooting::{
    ShotDecision, ShotEnd, ShotModel, ShotModelError, ShotPhysics, ShotSample, ShotSituation,
    SuccessSettings,
};

/// Minutes of attack the attack learner tries a robot type for before it judges it, unless
/// `[team.learning] trial_minutes` says otherwise.
pub const TRIAL_MINUTES: f64 = 5.0;

/// How the team learns during play (the `[team.learning]` section of the config).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearningConfig {
    /// New shots between two retrains (K).
    pub retrain_every: usize,
    /// Control cycles from a retrain's start until its model takes effect (D).
    pub delay_cycles: u64,
    /// Shots the team needs before its first model; it shoots by its starting rule before.
    pub first_model_after: usize,
    /// How often a shot explores a random angle, over the team's shots.
    pub exploration: Exploration,
    /// The ball's speed just after a shot in a match (m/s), for the model's kinematic
    /// inputs: about the top speed of a robot pushing it.
    pub shot_speed: f64,
    /// Whether the team learns to shoot (the shot model); on unless set.
    #[serde(skip_serializing_if = "is_true")]
    pub shots: bool,
    /// Whether the master learns which robot types attack well from what their attacks
    /// achieved ([`AttackLearner`](crate::learning::AttackLearner)); off unless set.
    #[serde(skip_serializing_if = "is_false")]
    pub attackers: bool,
    /// Minutes of attack a robot type is tried for before the attack learner judges it.
    #[serde(skip_serializing_if = "is_default_trial")]
    pub trial_minutes: f64,
}

fn is_default_trial(minutes: &f64) -> bool {
    *minutes == TRIAL_MINUTES
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde's skip_serializing_if passes a reference
fn is_true(value: &bool) -> bool {
    *value
}

#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_false(value: &bool) -> bool {
    !*value
}

impl Default for LearningConfig {
    fn default() -> Self {
        Self {
            retrain_every: 50,
            delay_cycles: 60,
            first_model_after: 100,
            exploration: Exploration {
                start: 0.5,
                half_life: 500.0,
                floor: 0.05,
            },
            shot_speed: 1.2,
            shots: true,
            attackers: false,
            trial_minutes: TRIAL_MINUTES,
        }
    }
}

impl LearningConfig {
    /// Checks the ranges; a refusal names the key under `team.learning`.
    pub(crate) fn check(&self) -> crate::Result<()> {
        if self.retrain_every == 0 {
            return Err(parameter(
                "team.learning.retrain_every",
                "must be at least 1 shot",
            ));
        }
        if self.first_model_after < 40 {
            return Err(parameter(
                "team.learning.first_model_after",
                "must be at least 40 shots: five folds of them must outnumber the 25 centres of the smallest network",
            ));
        }
        if self.delay_cycles > 100_000 {
            return Err(parameter(
                "team.learning.delay_cycles",
                "must be at most 100000 cycles",
            ));
        }
        self.exploration.check().map_err(|error| match error {
            TeamError::Parameter { field, message } => {
                parameter(&format!("team.learning.{field}"), message)
            }
            other => other,
        })?;
        if !self.shots && !self.attackers {
            return Err(parameter(
                "team.learning.shots",
                "the team must learn something: shots, attackers or both",
            ));
        }
        if !in_range(self.trial_minutes, 0.1..=1000.0) {
            return Err(parameter(
                "team.learning.trial_minutes",
                "must be 0.1 to 1000 minutes",
            ));
        }
        if !in_range(self.shot_speed, 0.1..=10.0) {
            return Err(parameter(
                "team.learning.shot_speed",
                "must be 0.1 to 10 m/s",
            ));
        }
        Ok(())
    }
}

/// What a side's learning counted in a match.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LearningTally {
    /// Models trained and shared.
    pub model_versions: u32,
    /// Shot reports the master received.
    pub reports: usize,
    /// Reports it could not read.
    pub unreadable_reports: usize,
    /// Retrains that failed (too few goals to fit, say), their data kept for the next.
    pub failed_retrains: u32,
    /// Why the last of them failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_failure: Option<String>,
    /// Cycles that waited for a retrain not ready when due: the one count that depends on
    /// the machine's speed (the play does not).
    pub waits: u64,
    /// What the attack learner counted, when the master learns which types attack.
    #[serde(flatten)]
    pub attack: AttackTally,
}

/// What the attack learner ([`AttackLearner`](crate::learning::AttackLearner)) counted in
/// a match, in its side's tally and in each match of a series' learning report; nothing is
/// written of it when the master does not learn which types attack.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct AttackTally {
    /// Minutes of attack its robots reported.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub attack_minutes: f64,
    /// Times a type's ball control in attack was revised.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub ability_revisions: u32,
    /// The ball control in attack the master assigned with at the end, by type.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub attacker_ball_control: BTreeMap<String, f64>,
}

fn is_zero<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// A model trained during play, with its version.
struct LearnedShot {
    model: ShotModel,
    version: u32,
}

impl ShotDecision for LearnedShot {
    fn name(&self) -> &str {
        self.model.kind().name()
    }

    fn shot_angle(&self, situation: &ShotSituation) -> f64 {
        self.model.angle_for(situation)
    }

    fn held_shot_angle(&self, situation: &ShotSituation, held: f64) -> f64 {
        self.model.held_angle_for(situation, held)
    }

    fn version(&self) -> u32 {
        self.version
    }
}

/// The decision a shared model stands for, or why it cannot be read.
///
/// # Errors
///
/// Content that is not a model [`ShotModel::to_json`] wrote.
pub fn shared_decision(update: &ModelUpdate) -> Result<Arc<dyn ShotDecision>, ShotModelError> {
    let model = ShotModel::from_json(&update.content)?;
    Ok(Arc::new(LearnedShot {
        model,
        version: update.version,
    }))
}

/// A shot record as a reasoning agent reports it.
pub fn experience_of(record: &ShotRecord) -> Experience {
    Experience {
        model_version: record.model_version,
        content: serde_json::to_string(record).unwrap_or_default(),
    }
}

/// The samples the success model learns from: every shot but those played on (a
/// teammate's touch or a restart ended them, which says nothing of the angle).
pub fn training_samples(records: &[ShotRecord]) -> Vec<ShotSample> {
    records
        .iter()
        .filter(|r| r.outcome != ShotOutcome::PlayedOn)
        .map(|r| ShotSample {
            situation: r.situation(),
            step3: None,
            theta_s: r.theta_s,
            end: match r.outcome {
                ShotOutcome::Goal => ShotEnd::Goal,
                // The record does not say which opponent touched the ball.
                ShotOutcome::Touched => ShotEnd::Intercepted(None),
                ShotOutcome::Missed => ShotEnd::Missed,
                ShotOutcome::TimedOut | ShotOutcome::PlayedOn => ShotEnd::Failed,
            },
        })
        .collect()
}

/// The grid searches' sizes: the first model's, then half as many again each time.
fn search_size(first: usize, samples: usize) -> usize {
    let mut size = first;
    while size + size / 2 <= samples {
        size += size / 2;
    }
    size
}

type Trained = Result<(ShotModel, Option<(usize, SuccessSettings)>), ShotModelError>;

/// A retrain under way.
struct Pending {
    due: u64,
    job: JoinHandle<Trained>,
}

/// The master's learner: the team's shots, and the models trained on them.
pub struct ShotLearner {
    config: LearningConfig,
    physics: ShotPhysics,
    seed: u64,
    experience: Vec<ShotRecord>,
    /// How many of them the model learns from ([`training_samples`]).
    usable: usize,
    /// How many usable shots the last retrain started with, if one has.
    trained_on: Option<usize>,
    /// The settings each grid search chose, by the number of samples it searched.
    searches: BTreeMap<usize, SuccessSettings>,
    /// In a series with a match after this one: the searches its learners share, and the
    /// next match's seed, whose first search is started as soon as its shots are known.
    next_search: Option<(SearchesAhead, u64)>,
    version: u32,
    /// A model ready before the first cycle, from the experience it started with.
    ready: Option<ShotModel>,
    pending: Option<Pending>,
    half_time: Arc<AtomicBool>,
    tally: Arc<Mutex<LearningTally>>,
}

impl ShotLearner {
    /// A learner starting from `experience` (the team's shots of earlier matches): when
    /// there are enough of them, its first model is trained now and shared at the first
    /// cycle.
    pub fn new(
        config: LearningConfig,
        physics: ShotPhysics,
        seed: u64,
        experience: Vec<ShotRecord>,
    ) -> Self {
        Self::starting(config, physics, seed, experience, None)
    }

    /// [`ShotLearner::new`] for a match of a series whose learners share `ahead`: the
    /// first model's search is taken from there when the match before started it, and the
    /// search of the next match, seeded `next_seed`, is started there to run beside this
    /// one's play. The match plays the same as with [`ShotLearner::new`].
    pub fn in_series(
        config: LearningConfig,
        physics: ShotPhysics,
        (seed, next_seed): (u64, Option<u64>),
        experience: Vec<ShotRecord>,
        ahead: &SearchesAhead,
    ) -> Self {
        Self::starting(config, physics, seed, experience, Some((ahead, next_seed)))
    }

    fn starting(
        config: LearningConfig,
        physics: ShotPhysics,
        seed: u64,
        experience: Vec<ShotRecord>,
        series: Option<(&SearchesAhead, Option<u64>)>,
    ) -> Self {
        let mut learner = Self {
            config,
            physics,
            seed,
            usable: training_samples(&experience).len(),
            trained_on: None,
            experience,
            searches: BTreeMap::new(),
            next_search: series.and_then(|(ahead, next)| next.map(|seed| (ahead.clone(), seed))),
            version: 0,
            ready: None,
            pending: None,
            half_time: Arc::new(AtomicBool::new(false)),
            tally: Arc::new(Mutex::new(LearningTally::default())),
        };
        if learner.usable >= config.first_model_after {
            let size = search_size(config.first_model_after, learner.usable);
            if let Some((ahead, _)) = series {
                let found = ahead.take(seed, size, &learner.experience);
                learner.keep_search(found.map(|settings| (size, settings)));
            }
            learner.search_ahead();
            match learner.job()() {
                Ok((model, search)) => {
                    learner.keep_search(search);
                    learner.ready = Some(model);
                }
                result => learner.failed(Ok(result)),
            }
        }
        learner
    }

    /// The model this learner shares at its first cycle, trained on the experience it
    /// started with; `None` when too few of its shots teach; why, when training failed.
    pub fn starting_model(self) -> Result<Option<ShotModel>, String> {
        if let Some(model) = self.ready {
            return Ok(Some(model));
        }
        let tally = self.tally.lock().unwrap_or_else(PoisonError::into_inner);
        match &tally.last_failure {
            Some(why) => Err(why.clone()),
            None => Ok(None),
        }
    }

    /// Starts the next match's first search, of the size its experience needs if this
    /// match brings no shot that reaches the next size (a search grows by half, so few
    /// matches do; restarting on such a shot left the abandoned search running and
    /// measured slower).
    fn search_ahead(&self) {
        let first = self.config.first_model_after;
        if let Some((ahead, next_seed)) = &self.next_search
            && self.usable >= first
        {
            let size = search_size(first, self.usable);
            if let Some(records) = usable_prefix(&self.experience, size) {
                let samples = training_samples(records);
                ahead.start(&self.physics, (*next_seed, size), records, samples);
            }
        }
    }

    /// Set to ask for a retrain at the next cycle (the match sets it at half time).
    pub fn half_time_flag(&self) -> Arc<AtomicBool> {
        self.half_time.clone()
    }

    /// What it has counted, read by its side.
    pub fn tally(&self) -> Arc<Mutex<LearningTally>> {
        self.tally.clone()
    }

    fn count(&self, change: impl FnOnce(&mut LearningTally)) {
        change(&mut self.tally.lock().unwrap_or_else(PoisonError::into_inner));
    }

    /// Counts a retrain that failed, or whose thread panicked, and why.
    fn failed(&self, result: std::thread::Result<Trained>) {
        let why = match result {
            Ok(Err(e)) => e.to_string(),
            Ok(Ok(_)) => return,
            Err(_) => "the training thread panicked".to_owned(),
        };
        self.count(|t| {
            t.failed_retrains += 1;
            t.last_failure = Some(why);
        });
    }

    fn keep_search(&mut self, search: Option<(usize, SuccessSettings)>) {
        if let Some((size, settings)) = search {
            self.searches.insert(size, settings);
        }
    }

    /// A retrain on the experience so far, to run on a thread of its own or at once.
    fn job(&mut self) -> impl FnOnce() -> Trained + Send + 'static {
        let samples = training_samples(&self.experience);
        self.trained_on = Some(samples.len());
        let size = search_size(self.config.first_model_after, samples.len());
        let settings = self.searches.get(&size).cloned();
        let physics = self.physics.clone();
        let seed = self.seed;
        move || {
            let (settings, search) = match settings {
                Some(settings) => (settings, None),
                None => {
                    let (searched, _, settings) = ShotModel::search_success(
                        &samples[..size.min(samples.len())],
                        &physics,
                        seed,
                    )?;
                    if size == samples.len() {
                        // The search's own fit is the refit of all the samples.
                        return Ok((searched, Some((size, settings))));
                    }
                    (settings.clone(), Some((size, settings)))
                }
            };
            let model = ShotModel::refit_success(&samples, &physics, &settings)?;
            Ok((model, search))
        }
    }

    /// Whether a retrain is due once there are enough shots to learn from: the first, then
    /// at half time and after every K new ones.
    fn retrain_due(&self) -> bool {
        if self.usable < self.config.first_model_after {
            return false;
        }
        match self.trained_on {
            None => true,
            Some(trained_on) => {
                self.usable - trained_on >= self.config.retrain_every
                    || self.half_time.load(Ordering::Relaxed)
            }
        }
    }

    /// The model as the message to share, counted.
    fn share(&mut self, model: &ShotModel) -> Option<ModelUpdate> {
        let content = model.to_json().ok()?;
        self.version += 1;
        self.count(|t| t.model_versions += 1);
        Some(ModelUpdate {
            version: self.version,
            content,
        })
    }
}

impl Learning for ShotLearner {
    fn observe(&mut self, _robot: RobotId, experience: &Experience) {
        match serde_json::from_str::<ShotRecord>(&experience.content) {
            Ok(record) => {
                self.usable += usize::from(record.outcome != ShotOutcome::PlayedOn);
                self.experience.push(record);
                self.count(|t| t.reports += 1);
            }
            Err(_) => self.count(|t| t.unreadable_reports += 1),
        }
    }

    fn poll(&mut self, cycle: u64, _time: f64) -> Option<ModelUpdate> {
        if let Some(model) = self.ready.take() {
            return self.share(&model);
        }
        if self.pending.as_ref().is_some_and(|p| cycle >= p.due) {
            let pending = self.pending.take()?;
            if !pending.job.is_finished() {
                self.count(|t| t.waits += 1);
            }
            return match pending.job.join() {
                Ok(Ok((model, search))) => {
                    self.keep_search(search);
                    self.share(&model)
                }
                result => {
                    self.failed(result);
                    None
                }
            };
        }
        if self.pending.is_none() && self.retrain_due() {
            self.half_time.store(false, Ordering::Relaxed);
            let job = std::thread::spawn(self.job());
            self.pending = Some(Pending {
                due: cycle + self.config.delay_cycles,
                job,
            });
        }
        None
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use hymas_sim::{FieldGeometry, Pose, RobotType, SimConfig};

    use super::*;

    /// Shot `k` of a made-up team: it scores when it aims left of the goal's centre.
    pub(crate) fn record(k: usize) -> ShotRecord {
        let field = FieldGeometry::middle_league();
        let y = 0.3 * ((k * 7 % 11) as f64 / 10.0 - 0.5);
        let defenders = [Pose::new(0.7, y - 0.1, 0.0), Pose::new(0.75, y + 0.12, 1.0)];
        let s = ShotSituation::seen(&field, [0.3, y], defenders, 0.02);
        let theta_s = s.mouth.0 + (s.mouth.1 - s.mouth.0) * ((k * 13 % 17) as f64 / 16.0);
        let outcome = if theta_s > 0.02 {
            ShotOutcome::Goal
        } else {
            ShotOutcome::Touched
        };
        ShotRecord {
            shooter: (k % 3) as u8,
            time: k as f64,
            ball: s.ball,
            defenders: s.defenders,
            features: s.features,
            mouth: s.mouth,
            theta_s,
            model: "geometric".into(),
            model_version: 0,
            explored: true,
            outcome,
            ended: k as f64 + 1.0,
        }
    }

    /// A match's shots against the middle league's robots.
    pub(crate) fn physics() -> ShotPhysics {
        let sim = SimConfig::default();
        ShotPhysics::for_match(
            &FieldGeometry::middle_league(),
            &sim.ball,
            &RobotType::default(),
            1.2,
        )
    }

    fn learner(config: LearningConfig, shots: usize) -> ShotLearner {
        ShotLearner::new(config, physics(), 3, (0..shots).map(record).collect())
    }

    fn report(learner: &mut ShotLearner, k: usize) {
        let experience = experience_of(&record(k));
        learner.observe(RobotId(0), &experience);
    }

    #[test]
    fn a_retrain_takes_effect_d_cycles_after_it_starts_and_half_time_starts_one() {
        let config = LearningConfig {
            first_model_after: 40,
            retrain_every: 10,
            delay_cycles: 5,
            ..LearningConfig::default()
        };
        let mut learner = learner(config, 39);
        assert_eq!(learner.poll(0, 0.0), None, "39 shots are too few");
        report(&mut learner, 39);
        // The 40th shot starts the first retrain at cycle 1; it is shared at cycle 6.
        for cycle in 1..6 {
            assert_eq!(learner.poll(cycle, 0.0), None, "cycle {cycle}");
        }
        let first = learner.poll(6, 0.0).expect("model 1 at cycle 6");
        assert_eq!(first.version, 1);
        let model = shared_decision(&first).unwrap();
        assert_eq!((model.name(), model.version()), ("rbf-success", 1));
        // Fewer than K new shots: nothing, until half time asks.
        report(&mut learner, 40);
        assert_eq!(learner.poll(7, 0.0), None);
        assert_eq!(learner.poll(20, 0.0), None);
        learner.half_time_flag().store(true, Ordering::Relaxed);
        assert_eq!(learner.poll(21, 0.0), None);
        assert_eq!(learner.poll(25, 0.0), None);
        assert_eq!(learner.poll(26, 0.0).map(|m| m.version), Some(2));
        let tally = learner.tally().lock().unwrap().clone();
        assert_eq!((tally.model_versions, tally.reports), (2, 2));
        assert_eq!(tally.failed_retrains, 0, "{:?}", tally.last_failure);
    }

    #[test]
    fn a_learner_with_enough_experience_shares_its_first_model_at_once_and_keeps_unreadable_reports_out()
     {
        let mut learner = learner(LearningConfig::default(), 120);
        let model = learner.poll(0, 0.0).expect("a model at the first cycle");
        assert_eq!(model.version, 1);
        learner.observe(
            RobotId(1),
            &Experience {
                model_version: 1,
                content: "{not a shot".into(),
            },
        );
        assert_eq!(learner.experience.len(), 120);
        assert_eq!(learner.tally().lock().unwrap().unreadable_reports, 1);
    }

    #[test]
    fn searches_come_at_the_first_size_and_each_half_again() {
        assert_eq!(search_size(100, 100), 100);
        assert_eq!(search_size(100, 149), 100);
        assert_eq!(search_size(100, 150), 150);
        assert_eq!(search_size(100, 224), 150);
        assert_eq!(search_size(100, 225), 225);
    }

    #[test]
    fn a_bad_section_names_its_key() {
        let config = LearningConfig {
            retrain_every: 0,
            ..LearningConfig::default()
        };
        assert!(matches!(
            config.check().unwrap_err(),
            TeamError::Parameter { field, .. } if field == "team.learning.retrain_every"
        ));
        assert!(LearningConfig::default().check().is_ok());
    }
}
