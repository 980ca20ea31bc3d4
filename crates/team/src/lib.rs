//! The hymas robot-soccer team: the paper's architecture playing FIRA MiroSot on the
//! simulator. A [`WorldModel`] fuses noisy, sometimes missing camera frames with the
//! commanded wheel speeds (Sec. 4.1); the master agent's soccer knowledge ([`ROLES`] with
//! stage requirement matrices, [`SOCCER_RULES`] choosing attack, defend or balanced,
//! [`SoccerBenefit`] for f(rewd) and f(cost)) assigns roles; each robot's reasoning agent
//! plays its role's skill ([`SoccerPolicy`], [`FieldPlanner`]) and its actuator drives the
//! wheels ([`SoccerController`] over [`DriveLimits`]). A [`Match`] plays two teams against
//! each other, `hymas` or `simple`.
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
mod drive;
mod error;
mod intercept;
mod knowledge;
mod match_play;
mod series;
mod shot;
mod skills;
mod view;
mod world_model;

pub use ball_track::{BallPath, BallTracker};
pub use drive::{DriveLimits, angle_between, heading_to};
pub use error::{Result, TeamError};
pub use intercept::{Interception, intercept_point, time_to_reach};
pub use knowledge::{
    ABILITIES, ROLES, RoleSpec, SOCCER_RULES, SoccerBenefit, SoccerFacts, ability_matrices,
    ability_rows, robot_abilities, role_cost, role_spec, soccer_abilities, soccer_rules,
    soccer_tasks,
};
pub use match_play::{
    Failure, Join, Match, MatchReport, MatchSetup, SideReport, TeamConfig, TeamKind, parse_duration,
};
pub use series::MeanInterval;
pub use shot::{GeometricShot, ShotDecision, ShotFeatures, goal_mouth, shot_heading};
pub use skills::{
    FieldPlanner, SkillTarget, SoccerController, SoccerPolicy, attack, block, drive_to, go_to_pose,
    keep_goal, plan_path, role_point, role_skill, shoot_through, shot_direction, to_agents, to_sim,
};
pub use view::{GameView, Mate, SharedView};
pub use world_model::{FilterConfig, RobotEstimate, WorldModel};
