//! The shooting decision of Sec. 4.3: what a decision sees ([`ShotSituation`], with the
//! paper's features <d1, theta_d1, d2, theta_d2>), the [`ShotDecision`] trait with the
//! [`GeometricShot`] rule, the protocol's kinematics ([`ShotPhysics`]), the paper's
//! regression with one open choice changed at a time ([`PaperVariant`]), and the learned
//! [`ShotModel`]s trained on [`ShotSample`]s.

mod decision;
mod model;
mod paper_variant;
mod physics;
mod situation;

pub use decision::{GeometricShot, ShotDecision};
pub use model::{
    MODEL_FORMAT_VERSION, ModelKind, ShotEnd, ShotModel, ShotModelError, ShotSample,
    SuccessSettings, Training,
};
pub use paper_variant::{PaperVariant, UnknownVariant};
pub use physics::ShotPhysics;
pub use situation::{ShotFeatures, ShotSituation, goal_mouth, shot_heading, within_mouth};
