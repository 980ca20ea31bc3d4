//! The hymas robot-soccer team: the paper's architecture playing FIRA MiroSot on the
//! simulator. A [`WorldModel`] fuses noisy, sometimes missing camera frames with the
//! commanded wheel speeds (Sec. 4.1); the master agent's soccer knowledge ([`ROLES`] with
//! stage requirement matrices, [`SOCCER_RULES`] choosing attack, defend or balanced,
//! [`SoccerBenefit`] for f(rewd) and f(cost)) assigns [`Role`]s; each robot's reasoning
//! agent plays its role's [`Skill`] through the levels of Fig. 2 ([`SoccerPolicy`] decides,
//! [`FieldPlanner`] plans) and its actuator drives the wheels ([`SoccerController`] over
//! [`DriveLimits`]). A [`Match`] plays two [`MatchSide`]s against each other: the
//! architecture ([`HymasSide`]) or the nearest-robot baseline ([`SimpleSide`]). Its
//! attacker shoots by a [`ShotDecision`]: the [`GeometricShot`] rule or a learned
//! [`ShotModel`] (the paper's RBF regression or a success model over [`ShotPhysics`]),
//! trained on [`ShotSample`]s.
//!
//! ```
//! use std::sync::Arc;
//! use hymas_sim::{League, SimConfig};
//! use hymas_team::{GeometricShot, Match, MatchSetup, TeamConfig};
//!
//! let mut setup = MatchSetup::new(League::Small, 3, 1);
//! setup.minutes = 0.05; // three seconds
//! let report = Match::new(&SimConfig::default(), &TeamConfig::default(), &setup, Arc::new(GeometricShot))?
//!     .play()?;
//! assert!((report.seconds - 3.0).abs() < 1e-9);
//! # Ok::<(), hymas_team::TeamError>(())
//! ```
#![deny(missing_docs)]

mod ball_track;
mod controller;
mod convert;
mod drive;
mod error;
mod exploration;
mod intercept;
mod knowledge;
mod learning;
mod r#match;
mod names;
mod paper_variant;
mod planner;
mod policy;
mod role;
mod roster;
mod shot;
mod shot_model;
mod shot_physics;
mod skill;
mod skills;
mod view;
mod world_model;

pub use ball_track::{BallPath, BallTracker};
pub use controller::{SoccerController, drive_to};
pub use convert::{agent_id, player_id};
pub use drive::{DriveLimits, angle_between, heading_to};
pub use error::{MatchField, Result, TeamError};
pub use exploration::Exploration;
pub use intercept::{Interception, intercept_point, time_to_reach};
pub use knowledge::{
    ABILITIES, ROLES, RoleSpec, SOCCER_RULES, SoccerBenefit, SoccerFacts, ability_matrices,
    ability_rows, robot_abilities, role_cost, role_spec, soccer_abilities, soccer_rules,
    soccer_tasks,
};
pub use learning::{
    LearningConfig, LearningTally, ShotLearner, experience_of, shared_decision, training_samples,
};
pub use r#match::{
    DecidedShot, Explore, Failure, FrameFeed, HymasSide, Join, LearningStart, LearningSummary,
    LearningWatch, Match, MatchReport, MatchSetup, MatchSide, MeanInterval, RemoteTeam, RobotShots,
    SeriesReport, SeriesWatch, ShotLog, ShotOutcome, ShotRecord, ShotTally, SideContext, SideInput,
    SideOutput, SideReport, SideTally, SimpleSide, SpecError, TeamConfig, TeamKind, parse_duration,
    play_learning_series, play_series, play_series_watched,
};
pub use paper_variant::{PaperVariant, UnknownVariant};
pub use planner::{FieldPlanner, plan_path};
pub use policy::{SoccerPolicy, role_skill};
pub use role::Role;
pub use roster::{master_agent, robot_agents, robot_agents_with, team_percepts};
pub use shot::{
    GeometricShot, ShotDecision, ShotFeatures, ShotSituation, goal_mouth, shot_heading,
    within_mouth,
};
pub use shot_model::{
    MODEL_FORMAT_VERSION, ModelKind, ShotEnd, ShotModel, ShotModelError, ShotSample,
    SuccessSettings, Training,
};
pub use shot_physics::ShotPhysics;
pub use skill::{Skill, SkillTarget};
pub use skills::{attack, block, go_to_pose, keep_goal, role_point, shoot_through, shot_direction};
pub use view::{GameView, Mate, SharedView};
pub use world_model::{FilterConfig, RobotEstimate, WorldModel};
