//! What a shooting decision sees (Sec. 4.3): the ball-to-defender features the paper's
//! network reads and the goal mouth seen from the ball. Angles are measured toward the
//! right-hand goal; a team attacking the left goal turns the field by half a turn first.

use hymas_geom::{angle_between, distance, heading_to};
use hymas_sim::{FieldGeometry, Pose, Side, wrap_angle};
use serde::{Deserialize, Serialize};

/// What a shooting decision sees, in the frame where the attacked goal is on the right.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShotSituation {
    /// The ball as seen (m).
    pub ball: [f64; 2],
    /// The two defenders as seen; defender 1, the more clockwise from the ball, first.
    pub defenders: [Pose; 2],
    /// <d1, theta_d1, d2, theta_d2> from the seen positions.
    pub features: ShotFeatures,
    /// The shot angles toward each post, inset by the ball's radius (clockwise end first).
    pub mouth: (f64, f64),
}

impl ShotSituation {
    /// The situation of a ball at `ball` with `defenders` (defender 1 first) on `field`.
    pub fn seen(
        field: &FieldGeometry,
        ball: [f64; 2],
        defenders: [Pose; 2],
        ball_radius: f64,
    ) -> Self {
        Self {
            ball,
            defenders,
            features: ShotFeatures::measure(
                field,
                ball,
                [defenders[0].position(), defenders[1].position()],
            ),
            mouth: goal_mouth(field, ball, ball_radius),
        }
    }
}

/// The ball-to-defender distances and angles <d1, theta_d1, d2, theta_d2> of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShotFeatures {
    /// Ball to defender 1 (m).
    pub d1: f64,
    /// Angle of defender 1 from the ball-to-goal direction (rad).
    pub theta_d1: f64,
    /// Ball to defender 2 (m).
    pub d2: f64,
    /// Angle of defender 2 (rad).
    pub theta_d2: f64,
}

impl ShotFeatures {
    /// The features of defenders at `defenders` seen from a ball at `ball`.
    pub fn measure(field: &FieldGeometry, ball: [f64; 2], defenders: [[f64; 2]; 2]) -> Self {
        let axis = heading_to(ball, field.goal_center(Side::Right));
        let polar = |p: [f64; 2]| {
            let d = distance(p, ball);
            (d, angle_between(axis, heading_to(ball, p)))
        };
        let (d1, theta_d1) = polar(defenders[0]);
        let (d2, theta_d2) = polar(defenders[1]);
        Self {
            d1,
            theta_d1,
            d2,
            theta_d2,
        }
    }

    /// As an input vector, in the paper's order.
    pub fn to_array(self) -> [f64; 4] {
        [self.d1, self.theta_d1, self.d2, self.theta_d2]
    }
}

/// The goal mouth as seen from `ball`: the shot angles (rad, from the ball-to-goal-centre
/// direction) toward each post, inset by the ball's radius so a shot inside it passes
/// between the posts. Returns (clockwise end, counter-clockwise end).
pub fn goal_mouth(field: &FieldGeometry, ball: [f64; 2], ball_radius: f64) -> (f64, f64) {
    let [gx, gy] = field.goal_center(Side::Right);
    let axis = heading_to(ball, [gx, gy]);
    let inset = field.goal_width / 2.0 - ball_radius;
    let low = angle_between(axis, heading_to(ball, [gx, gy - inset]));
    let high = angle_between(axis, heading_to(ball, [gx, gy + inset]));
    (low, high)
}

/// The shot direction in the field frame for shot angle `theta_s` from `ball`.
pub fn shot_heading(field: &FieldGeometry, ball: [f64; 2], theta_s: f64) -> f64 {
    wrap_angle(heading_to(ball, field.goal_center(Side::Right)) + theta_s)
}

/// `theta_s` kept inside `mouth` (low, high); 0, the goal's centre, when it is not a
/// number.
pub fn within_mouth(theta_s: f64, mouth: (f64, f64)) -> f64 {
    if theta_s.is_finite() {
        theta_s.clamp(mouth.0, mouth.1)
    } else {
        0.0
    }
}
