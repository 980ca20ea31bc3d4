//! What `hymas shoot` runs, one function a mode: [`collect`], [`train`], [`evaluate`],
//! [`reproduce`], [`paper_variants`], [`learn`], [`calibrate`] and [`replay_trial`]; each
//! plays its trials through an [`ExperimentPlan`] and stores them whole. And the wall-clock
//! timings of `hymas bench shoot`.

mod bench;
mod calibrate;
mod eval;
mod experiment;
mod learn;
mod reproduce;
mod train;
mod variants;

pub use bench::{time_collection, time_reproduction};
pub use calibrate::{Calibration, CalibrationStep, CalibrationTarget, calibrate};
pub use eval::{EvalRequest, evaluate, policy_for};
pub use experiment::{
    ExperimentConfig, ExperimentPlan, Outcome, check_replay, collect, replay_trial, run_experiment,
};
pub use learn::{CurvePoint, LearnOptions, LearnReport, learn};
pub use reproduce::{
    PolicyReport, Progress, ReproduceOptions, ReproduceReport, Reproduction, oracle, reproduce,
};
pub use train::{TrainRequest, Trained, train};
pub use variants::{VariantReport, VariantsOptions, VariantsReport, paper_variants};

pub(crate) use reproduce::{Scoring, collect_step, policy_report, step};
