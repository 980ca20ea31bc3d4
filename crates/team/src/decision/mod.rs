//! The decision level of Fig. 2, in each robot's reasoning agent: the [`SoccerPolicy`] picks
//! its role's [`Skill`] from the shared game view, and the [`skills`] turn that view into
//! a [`SkillTarget`] for the planning level.

mod policy;
mod skill;
pub mod skills;

pub use policy::{SoccerPolicy, role_skill};
pub use skill::{Skill, SkillTarget};
