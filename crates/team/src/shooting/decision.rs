//! The shooting decision (Sec. 4.3): the trait a rule or a learned model implements so the
//! attacker can ask it for a shot angle, and the geometric rule used when no model is given.

use crate::shooting::ShotSituation;

/// Chooses the shot angle theta_s (rad, from the ball-to-goal-centre direction) for a
/// situation; `hymas-lab`'s trained `ShotModel` implements it.
pub trait ShotDecision: Send + Sync {
    /// The policy's name, for reports.
    fn name(&self) -> &str;
    /// The angle to shoot at, inside `situation.mouth`.
    fn shot_angle(&self, situation: &ShotSituation) -> f64;
    /// Which version of the decision this is: 0 for a fixed rule or a model trained once;
    /// a model retrained during play counts up.
    fn version(&self) -> u32 {
        0
    }
    /// The angle to shoot at when the robot is already lining up the shot at `held`: a
    /// decision that scores angles keeps `held` unless another is clearly better, so that
    /// the attacker does not swing between two near-equal angles from cycle to cycle.
    fn held_shot_angle(&self, situation: &ShotSituation, held: f64) -> f64 {
        let _ = held;
        self.shot_angle(situation)
    }
}

/// The geometric rule used when no model is given: aim at the middle of the widest gap
/// between the posts and the two defenders, as seen from the ball.
#[derive(Debug, Clone, Copy, Default)]
pub struct GeometricShot;

impl ShotDecision for GeometricShot {
    fn name(&self) -> &str {
        "geometric"
    }

    fn shot_angle(&self, situation: &ShotSituation) -> f64 {
        let (features, mouth) = (situation.features, situation.mouth);
        let mut edges = vec![mouth.0, mouth.1];
        for theta in [features.theta_d1, features.theta_d2] {
            if theta > mouth.0 && theta < mouth.1 {
                edges.push(theta);
            }
        }
        edges.sort_by(f64::total_cmp);
        let (mut best, mut width) = ((mouth.0 + mouth.1) / 2.0, f64::NEG_INFINITY);
        for pair in edges.windows(2) {
            if pair[1] - pair[0] > width {
                width = pair[1] - pair[0];
                best = (pair[0] + pair[1]) / 2.0;
            }
        }
        best
    }
}
