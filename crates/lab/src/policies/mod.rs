//! The shooting policies: how the attacker picks theta_s at Step 1. The rules
//! ([`RandomPolicy`], [`CenterPolicy`], [`GapPolicy`]), the learned models fitted on a
//! collection's trials ([`fit_paper`], [`fit_success`]), and the one name each has
//! ([`PolicyKind`]) in the store, the reports and the command line.

mod kind;
mod models;
mod rules;

pub use kind::{PolicyKind, UnknownPolicy};
pub use models::{fit_paper, fit_success};
pub use rules::{CenterPolicy, GapPolicy, RandomPolicy, ShotPolicy};
