//! The shots a model learns from: what the shooter saw, the angle, and how the shot ended.

use crate::shooting::{ShotFeatures, ShotSituation};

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
    pub situation: ShotSituation,
    /// The Step 3 record (true positions as the ball crossed the trigger distance), which
    /// only [`PaperVariant::Step3`](crate::shooting::PaperVariant::Step3) reads.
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
