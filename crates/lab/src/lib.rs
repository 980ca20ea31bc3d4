//! Experiments on the hymas team: the shooting experiment of Section 4.3 of the paper, its
//! policies, calibration and statistics, and the SQLite store that keeps every trial.
//!
//! [`ShootArena`] plays one trial (Steps 1 to 5) on the simulator; [`Scenario`] draws a
//! trial's placements from seeded streams ([`stream`]) so splits never share a scenario and
//! policies are compared on identical ones. Every policy has a [`PolicyKind`], the one name
//! the store, the reports and the command line share. What `hymas shoot` runs is here, one
//! function a mode: [`collect`], [`train`], [`evaluate`], [`reproduce`], [`paper_variants`],
//! [`learn`], [`calibrate`] and [`replay_trial`]; each plays its trials through an [`ExperimentPlan`]
//! and stores them.
//!
//! ```
//! use hymas_lab::{ShootArena, ShootConfig, Split};
//! use hymas_sim::SimConfig;
//!
//! let arena = ShootArena::new(&SimConfig::default(), &ShootConfig::default())?;
//! let trial = arena.run(1, Split::Evaluation, 0, |_view| 0.0, false)?;
//! assert_eq!(trial.theta_s, 0.0);
//! # Ok::<(), hymas_lab::LabError>(())
//! ```
#![deny(missing_docs)]

mod bench;
mod calibrate;
mod error;
mod eval;
mod experiment;
mod figures;
mod files;
mod learn;
mod models;
mod policy;
mod policy_kind;
mod reproduce;
mod run;
mod scenario;
mod stats;
mod store;
mod streams;
mod train;
mod trial;
mod variants;
mod watch;

pub use bench::{time_collection, time_reproduction};
pub use calibrate::{Calibration, CalibrationStep, CalibrationTarget, calibrate};
pub use error::{LabError, Result};
pub use eval::{EvalRequest, evaluate, policy_for};
pub use experiment::{
    ExperimentConfig, ExperimentPlan, Outcome, PROGRAM_VERSION, check_replay, collect,
    replay_trial, run_experiment,
};
pub use figures::{
    FIGURE_FILES, conversion_figure, goal_difference_figure, learning_figure, write_figures,
};
pub use files::write_whole;
pub use hymas_team::shooting::{
    MODEL_FORMAT_VERSION, ModelKind, PaperVariant, ShotModel, ShotPhysics, Training, UnknownVariant,
};
pub use learn::{CurvePoint, Exploration, LearnOptions, LearnReport, learn};
pub use models::{fit_paper, fit_success};
pub use policy::{CenterPolicy, GapPolicy, RandomPolicy, ShotPolicy};
pub use policy_kind::{PolicyKind, UnknownPolicy};
pub use reproduce::{
    PolicyReport, Progress, ReproduceOptions, ReproduceReport, Reproduction, oracle, reproduce,
};
pub use run::{run_trials, success_count};
pub use scenario::{Scenario, ShootConfig, ShotFeatures, goal_mouth, shot_heading};
pub use stats::{PairedDifference, Rate, mcnemar_exact, mcnemar_paired, median, paired_difference};
pub use store::{Experiment, ExperimentMeta, Store, StoredShot};
pub use streams::{Purpose, Split, stream};
pub use train::{TrainRequest, Trained, train};
pub use trial::{
    DefenderPhase, Reason, SeenAtStep1, ShootArena, ShotView, TraceFrame, TrialRecord,
};
pub use variants::{VariantReport, VariantsOptions, VariantsReport, paper_variants};
pub use watch::Watch;
